// SPDX-License-Identifier: BSD-3-Clause
// tv::CPURayCaster's per-mesh data: the compact topology, the float points, the boundary-face
// BVH, the tets' BVH (camera inside) and the scalars.
#include "tvCPUWalk.h"

#include "vtkTetraMesh.h"

#include <algorithm>
#include <cmath>

namespace tv
{
namespace
{
// The box of n vertices of tet t (relative to the mesh centre), for a BVH.
void VertexBox(const CPURayCaster::Impl& I, int64_t t, const int* which, int n, double* bx)
{
  bx[0] = bx[1] = bx[2] = 1e300;
  bx[3] = bx[4] = bx[5] = -1e300;
  for (int k = 0; k < n; ++k)
  {
    const float* p = I.Pt(I.Tets[t].V[which[k]]);
    for (int a = 0; a < 3; ++a)
    {
      bx[a] = std::min(bx[a], static_cast<double>(p[a]));
      bx[a + 3] = std::max(bx[a + 3], static_cast<double>(p[a]));
    }
  }
}

// Same topology and points as the last mesh? (O(n), far cheaper than the trees.)
bool SameTopology(const CPURayCaster::Impl& I, vtkTetraMesh* mesh, const double center[3])
{
  const vtkIdType nt = mesh->GetNumberOfTets(), np = mesh->GetNumberOfPoints();
  const int32_t* T = mesh->GetTets();
  const int32_t* N = mesh->GetNeighbors();
  const double* P = mesh->GetPoints();
  bool same = static_cast<vtkIdType>(I.Tets.size()) == nt &&
    static_cast<vtkIdType>(I.P.size()) == 3 * np + 1 && std::equal(center, center + 3, I.Center);
  for (vtkIdType t = 0; same && t < nt; ++t)
  {
    for (int k = 0; k < 4; ++k)
    {
      const int32_t n = CPURayCaster::Impl::NAny(I.Tets[t].N[k]);
      same = same && I.Tets[t].V[k] == T[4 * t + k] && (n < 0 ? -1 : n >> 2) == N[4 * t + k];
    }
  }
  for (vtkIdType i = 0; same && i < 3 * np; ++i)
  {
    same = I.P[i] == static_cast<float>(P[i] - center[i % 3]);
  }
  return same;
}

// The records: vertex ids, neighbours packed with their face back.
void BuildRecords(CPURayCaster::Impl& I, vtkTetraMesh* mesh)
{
  const vtkIdType nt = mesh->GetNumberOfTets();
  const int32_t* T = mesh->GetTets();
  const int32_t* N = mesh->GetNeighbors();
  I.Tets.resize(nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    CPURayCaster::TetRecord& r = I.Tets[t];
    for (int k = 0; k < 4; ++k)
    {
      r.V[k] = T[4 * t + k];
      const int32_t nb = N[4 * t + k];
      r.N[k] = -1;
      for (int j = 0; nb >= 0 && j < 4; ++j)
      {
        if (N[4 * static_cast<vtkIdType>(nb) + j] == t)
        {
          r.N[k] = nb * 4 + j;
          break;
        }
      }
    }
  }
}

void BuildTopology(
  CPURayCaster::Impl& I, vtkTetraMesh* mesh, const double center[3], const double b[6])
{
  const vtkIdType np = mesh->GetNumberOfPoints();
  const double* P = mesh->GetPoints();
  std::copy(center, center + 3, I.Center);
  // One float past the last point: the walk loads a point as a vector of four (tvCPUWalk.h).
  I.P.assign(3 * static_cast<size_t>(np) + 1, 0.0f);
  for (vtkIdType i = 0; i < 3 * np; ++i)
  {
    I.P[i] = static_cast<float>(P[i] - center[i % 3]);
  }
  BuildRecords(I, mesh);
  double dg = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    I.Bounds[2 * k] = b[2 * k] - center[k];
    I.Bounds[2 * k + 1] = b[2 * k + 1] - center[k];
    dg += (b[2 * k + 1] - b[2 * k]) * (b[2 * k + 1] - b[2 * k]);
  }
  I.Diag = dg > 0.0 ? std::sqrt(dg) : 1.0;
  I.Boundary = mesh->GetBoundaryFaces();
  I.BuildFaceTree(I.Boundary, I.BoundaryTree);
  std::lock_guard<std::mutex> guard(I.TreeLock);
  I.TetTree = tv::BVH();
  I.HaveTetTree = false;
}
} // namespace

void CPURayCaster::Impl::BuildFaceTree(const std::vector<int64_t>& faces, tv::BVH& tree) const
{
  std::vector<double> boxes(6 * faces.size());
  for (size_t i = 0; i < faces.size(); ++i)
  {
    const int f = static_cast<int>(faces[i] & 3);
    VertexBox(*this, faces[i] >> 2, vtkTetraMesh::FaceVertex[f], 3, &boxes[6 * i]);
  }
  tree = tv::BVH();
  tree.Build(boxes, 1e-6 * this->Diag, true); // SAH: the entry and re-entry queries
  tree.Nodes.shrink_to_fit();                 // Build reserves a node per item; about 2/3 are used
}

bool CPURayCaster::SetMesh(vtkTetraMesh* mesh, std::string& error)
{
  Impl& I = *this->I;
  if (!mesh || mesh->GetNumberOfTets() == 0)
  {
    error = "no mesh, or a mesh without tetrahedra";
    return false;
  }
  const vtkIdType nt = mesh->GetNumberOfTets();
  const vtkIdType np = mesh->GetNumberOfPoints();
  if (nt >= (vtkIdType(1) << 29))
  {
    error = "the mesh has " + std::to_string(nt) + " tets, more than the CPU ray caster's limit " +
      std::to_string(vtkIdType(1) << 29);
    return false;
  }
  double b[6], center[3];
  mesh->GetBounds(b);
  for (int k = 0; k < 3; ++k)
  {
    center[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
  }
  if (!SameTopology(I, mesh, center))
  {
    ++this->TopologyBuilds;
    BuildTopology(I, mesh, center, b);
  }
  I.Mesh = mesh; // the tets' gradients (shaded isosurfaces)
  I.Overlaps = mesh->HasOverlaps();
  I.MaxSteps = 4 * nt + 1000;
  I.PointScalars = mesh->HasPointScalars();
  const vtkIdType ns = I.PointScalars ? np : nt;
  const double* S = mesh->GetScalars();
  I.S.resize(ns);
  for (vtkIdType i = 0; i < ns; ++i)
  {
    I.S[i] = static_cast<float>(S[i]);
  }
  I.SkipDirty = true;
  return true;
}

void CPURayCaster::PrepareInside()
{
  Impl& I = *this->I;
  std::lock_guard<std::mutex> guard(I.TreeLock);
  if (I.HaveTetTree.load())
  {
    return;
  }
  static const int all[4] = { 0, 1, 2, 3 };
  const size_t nt = I.Tets.size();
  std::vector<double> boxes(6 * nt);
  for (size_t t = 0; t < nt; ++t)
  {
    VertexBox(I, static_cast<int64_t>(t), all, 4, &boxes[6 * t]);
  }
  I.TetTree.Build(boxes, 1e-6 * I.Diag);
  I.TetTree.Nodes.shrink_to_fit();
  I.HaveTetTree = true;
}

bool CPURayCaster::GetLastScreenEntries() const
{
  return this->I->Screen.Active;
}

size_t CPURayCaster::GetHostBytes() const
{
  const Impl& I = *this->I;
  return I.Tets.capacity() * sizeof(TetRecord) + I.P.capacity() * sizeof(float) +
    I.S.capacity() * sizeof(float) + I.Boundary.capacity() * sizeof(int64_t) +
    I.BoundaryTree.GetBytes() + I.Skipped.capacity() * sizeof(uint64_t) + I.VisibleTree.GetBytes() +
    (I.HaveTetTree.load() ? I.TetTree.GetBytes() : 0) + I.Screen.GetBytes();
}
} // namespace tv
