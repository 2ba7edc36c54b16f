// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMPVOVisibilitySort.h"

#include "tvScreenGeometry.h"
#include "tvSortGraph.h"

#include "vtkAbstractMapper.h"
#include "vtkCamera.h"
#include "vtkCell.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <utility>

vtkStandardNewMacro(vtkMPVOVisibilitySort);

namespace
{
// Passes over fewer items than this run in one thread: the threads would cost more.
constexpr vtkIdType MinParallel = 20001;
} // namespace

vtkMPVOVisibilitySort::vtkMPVOVisibilitySort()
  : Mesh(this->OwnMesh)
{
}
vtkMPVOVisibilitySort::~vtkMPVOVisibilitySort() = default;

vtkTetraMesh* vtkMPVOVisibilitySort::GetMesh()
{
  return this->Mesh;
}

void vtkMPVOVisibilitySort::SetMesh(vtkTetraMesh* mesh)
{
  if (mesh != this->ExternalMesh)
  {
    this->ExternalMesh = mesh;
    this->LastInput = nullptr;
    this->ExternalTopologyTime = 0;
    this->Modified();
  }
}

bool vtkMPVOVisibilitySort::UpdateMesh()
{
  if (vtkTetraMesh* ext = this->ExternalMesh)
  {
    if (this->Mesh == ext && this->ExternalTopologyTime == ext->GetTopologyTime())
    {
      return this->MeshValid;
    }
    this->Mesh = ext;
    this->ExternalTopologyTime = ext->GetTopologyTime();
    this->MeshValid = false;
    this->HaveView = false;
    this->WarnedCycles = false;
    this->InputId.clear();
    if (ext->GetNumberOfTets() == 0)
    {
      vtkErrorMacro(
        "The mesh given to SetMesh has no tetrahedra (call vtkTetraMesh::Build first).");
      return false;
    }
    this->BuildFaceData();
    return true;
  }
  this->Mesh = this->OwnMesh;
  vtkDataSet* in = this->Input;
  if (!in)
  {
    vtkErrorMacro("No input to sort.");
    return false;
  }
  if (in == this->LastInput && in->GetMTime() == this->LastInputMTime)
  {
    return this->MeshValid;
  }
  this->LastInput = in;
  this->LastInputMTime = in->GetMTime();
  this->MeshValid = false;
  this->HaveView = false;
  this->WarnedCycles = false;
  this->InputId.clear();
  if (!this->BuildOwnMesh())
  {
    return false;
  }
  this->BuildFaceData();
  return true;
}

bool vtkMPVOVisibilitySort::BuildOwnMesh()
{
  vtkDataSet* in = this->Input;

  vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(in);
  if (!ug)
  {
    vtkErrorMacro("Input is a " << in->GetClassName()
                                << "; the sort needs a vtkUnstructuredGrid of tetrahedra.");
    return false;
  }
  const vtkIdType nc = ug->GetNumberOfCells();
  bool skipped = false;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    if (ug->GetCellType(c) == VTK_TETRA)
    {
      continue;
    }
    if (ug->GetCellType(c) != VTK_EMPTY_CELL && ug->GetCell(c)->GetCellDimension() == 3)
    {
      vtkErrorMacro("Cell " << c << " is not a tetrahedron (type " << ug->GetCellType(c)
                            << "); the sort orders tetrahedral grids only, as VTK's projected "
                               "tetrahedra mapper renders them: tetrahedralize the input first.");
      return false;
    }
    skipped = true;
  }
  if (skipped)
  {
    for (vtkIdType c = 0; c < nc; ++c)
    {
      if (ug->GetCellType(c) == VTK_TETRA)
      {
        this->InputId.push_back(c);
      }
    }
  }

  // The sort needs no scalars, but vtkTetraMesh reads one array: name one that exists.
  vtkSmartPointer<vtkDataSet> src = in;
  vtkPointData* pd = in->GetPointData();
  vtkCellData* cd = in->GetCellData();
  auto firstArray = [](vtkFieldData* fd)
  {
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    {
      if (fd->GetArray(i))
      {
        return i;
      }
    }
    return -1;
  };
  this->Mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_ID);
  if (pd->GetScalars())
  {
    this->Mesh->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_DATA);
  }
  else if (cd->GetScalars())
  {
    this->Mesh->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_DATA);
  }
  else if (firstArray(pd) >= 0)
  {
    this->Mesh->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    this->Mesh->SetArrayId(firstArray(pd));
  }
  else if (firstArray(cd) >= 0)
  {
    this->Mesh->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_FIELD_DATA);
    this->Mesh->SetArrayId(firstArray(cd));
  }
  else
  {
    auto copy = vtkSmartPointer<vtkUnstructuredGrid>::New();
    copy->ShallowCopy(ug);
    vtkNew<vtkUnsignedCharArray> zero;
    zero->SetName("vtkMPVOVisibilitySortZero");
    zero->SetNumberOfTuples(nc);
    zero->FillValue(0);
    copy->GetCellData()->SetScalars(zero);
    this->Mesh->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_DATA);
    src = copy;
  }
  if (!this->Mesh->Build(src))
  {
    vtkErrorMacro("Cannot build the tetrahedral mesh: " << this->Mesh->GetReport().Summary());
    return false;
  }
  return true;
}

void vtkMPVOVisibilitySort::BuildFaceData()
{
  // Interior faces: plane of the lower-numbered tet's face, both sides' index.
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  const int32_t* nbr = this->Mesh->GetNeighbors();
  this->TetFace.assign(4 * nt, -1);
  this->FacePlane.clear();
  this->FacePlane.reserve(8 * nt);
  int32_t nf = 0;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      const int32_t u = nbr[4 * t + f];
      if (u < 0 || u < t || this->TetFace[4 * t + f] >= 0)
      {
        continue;
      }
      int g = 0;
      while (g < 4 && !(nbr[4 * u + g] == t && this->TetFace[4 * u + g] < 0))
      {
        ++g;
      }
      if (g == 4 || u == t)
      {
        continue; // inconsistent pairing: treat as boundary
      }
      double n[3], d;
      this->Mesh->GetFacePlane(t, f, n, d);
      this->FacePlane.insert(this->FacePlane.end(), { n[0], n[1], n[2], d });
      this->TetFace[4 * t + f] = nf << 1;
      this->TetFace[4 * u + g] = (nf << 1) | 1;
      ++nf;
    }
  }
  this->ComputeConvexity();
  this->MeshValid = true;
}

void vtkMPVOVisibilitySort::ComputeConvexity()
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  // One component through faces.
  std::vector<int32_t> parent(nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    parent[t] = static_cast<int32_t>(t);
  }
  auto find = [&parent](int32_t x)
  {
    while (parent[x] != x)
    {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  const int32_t* nbr = this->Mesh->GetNeighbors();
  for (vtkIdType i = 0; i < 4 * nt; ++i)
  {
    if (this->TetFace[i] >= 0)
    {
      parent[find(static_cast<int32_t>(i / 4))] = find(nbr[i]);
    }
  }
  vtkIdType roots = 0;
  for (vtkIdType t = 0; t < nt && roots < 2; ++t)
  {
    roots += find(static_cast<int32_t>(t)) == t ? 1 : 0;
  }
  this->MeshConvex = roots == 1 && tv::BoundaryIsLocallyConvex(this->Mesh, this->TetFace);
}

bool vtkMPVOVisibilitySort::ComputeViewKey(double key[3], bool& parallel)
{
  vtkCamera* cam = this->Camera;
  if (!cam)
  {
    vtkErrorMacro("No camera: call SetCamera before InitTraversal.");
    return false;
  }
  parallel = cam->GetParallelProjection() != 0;
  double eye[4] = { 0, 0, 0, 1 }, dop[4] = { 0, 0, 0, 0 };
  cam->GetPosition(eye);
  cam->GetDirectionOfProjection(dop);
  if (this->InverseModelTransform)
  {
    this->InverseModelTransform->MultiplyPoint(eye, eye);
    this->InverseModelTransform->MultiplyPoint(dop, dop);
    if (eye[3] != 0.0)
    {
      eye[0] /= eye[3];
      eye[1] /= eye[3];
      eye[2] /= eye[3];
    }
  }
  const double len = std::sqrt(dop[0] * dop[0] + dop[1] * dop[1] + dop[2] * dop[2]);
  if (!(len > 0.0))
  {
    vtkErrorMacro("The camera has no direction of projection.");
    return false;
  }
  for (int i = 0; i < 3; ++i)
  {
    this->ViewForward[i] = dop[i] / len;
    this->ViewEye[i] = eye[i];
    key[i] = parallel ? this->ViewForward[i] : eye[i];
  }
  return true;
}

void vtkMPVOVisibilitySort::InitTraversal()
{
  this->Cursor = 0;
  this->LeadDone = false;
  double key[3];
  bool parallel = false;
  if (!this->UpdateMesh() || !this->ComputeViewKey(key, parallel))
  {
    this->Order.clear();
    this->HaveView = false;
    return;
  }
  const bool same = this->HaveView && parallel == this->ViewParallel &&
    key[0] == this->ViewKey[0] && key[1] == this->ViewKey[1] && key[2] == this->ViewKey[2] &&
    this->NonConvex == this->LastNonConvex;
  if (same)
  {
    return;
  }
  this->ViewParallel = parallel;
  std::copy(key, key + 3, this->ViewKey);
  this->LastNonConvex = this->NonConvex;
  this->Sort();
  this->HaveView = true;
}

vtkIdTypeArray* vtkMPVOVisibilitySort::GetNextCells()
{
  const vtkIdType n = static_cast<vtkIdType>(this->Order.size());
  if (this->Cursor >= n)
  {
    return nullptr;
  }
  const bool ftb = this->Direction == vtkVisibilitySort::FRONT_TO_BACK;
  // One cell per batch until a surely drawn one is out (VTK's mapper does not draw the first
  // batch with triangles of its first frame; see the class notes).
  if (!this->LeadDone && this->Cursor < GetNumberOfLeadBatches())
  {
    const vtkIdType pos = ftb ? n - 1 - this->Cursor : this->Cursor;
    const vtkIdType t = this->TetOrder.size() == static_cast<size_t>(n) ? this->TetOrder[pos] : -1;
    this->LeadDone = t >= 0 && this->SurelyDrawn(static_cast<int32_t>(t));
    this->Cells->SetNumberOfTuples(1);
    this->Cells->SetValue(0, this->Order[pos]);
    ++this->Cursor;
    return this->Cells;
  }
  const vtkIdType k = std::min<vtkIdType>(std::max(this->MaxCellsReturned, 1), n - this->Cursor);
  this->Cells->SetNumberOfTuples(k);
  vtkIdType* out = this->Cells->GetPointer(0);
  if (ftb)
  {
    for (vtkIdType i = 0; i < k; ++i)
    {
      out[i] = this->Order[n - 1 - this->Cursor - i];
    }
  }
  else
  {
    std::copy(this->Order.begin() + this->Cursor, this->Order.begin() + this->Cursor + k, out);
  }
  this->Cursor += k;
  return this->Cells;
}

bool vtkMPVOVisibilitySort::SurelyDrawn(int32_t tet) const
{
  vtkCamera* cam = this->Camera;
  if (!cam)
  {
    return false;
  }
  double eye[3], dop[3], up[3], range[2];
  cam->GetPosition(eye);
  cam->GetDirectionOfProjection(dop);
  cam->GetViewUp(up);
  cam->GetClippingRange(range);
  tv::ViewFrame frame;
  const bool parallel = cam->GetParallelProjection() != 0;
  frame.Set(eye, dop, up, parallel);
  const double margin = 1e-6 * (range[1] - range[0]);
  // Central part of the view: half the half-angle's tangent (or of the parallel scale), so
  // that windows down to an aspect of 1:2 keep it inside.
  const double half = parallel
    ? 0.5 * cam->GetParallelScale()
    : 0.5 * std::tan(0.5 * vtkMath::RadiansFromDegrees(cam->GetViewAngle()));
  double s[8];
  bool central = false;
  for (int v = 0; v < 4; ++v)
  {
    double x[4] = { 0, 0, 0, 1 };
    this->Mesh->GetTetPoint(tet, v, x);
    if (this->ModelTransform)
    {
      this->ModelTransform->MultiplyPoint(x, x);
      if (x[3] == 0.0)
      {
        return false;
      }
      x[0] /= x[3];
      x[1] /= x[3];
      x[2] /= x[3];
    }
    double w[3];
    frame.ToView(x, w);
    if (!(w[2] > range[0] + margin && w[2] < range[1] - margin) ||
      !frame.Project(x, s + 2 * v, 0.0))
    {
      return false;
    }
    central = central || (std::fabs(s[2 * v]) < half && std::fabs(s[2 * v + 1]) < half);
  }
  double hull[8];
  const int nh = tv::ConvexHull2D(s, 4, hull);
  return central && nh >= 3 && std::fabs(tv::PolygonArea2(hull, nh)) > 1e-8 * half * half;
}

double vtkMPVOVisibilitySort::Depth(const double x[3]) const
{
  if (this->ViewParallel)
  {
    return x[0] * this->ViewKey[0] + x[1] * this->ViewKey[1] + x[2] * this->ViewKey[2];
  }
  const double d[3] = { x[0] - this->ViewKey[0], x[1] - this->ViewKey[1], x[2] - this->ViewKey[2] };
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

double vtkMPVOVisibilitySort::CentroidDepth(int32_t tet) const
{
  double c[3] = { 0, 0, 0 };
  for (int v = 0; v < 4; ++v)
  {
    double x[3];
    this->Mesh->GetTetPoint(tet, v, x);
    c[0] += 0.25 * x[0];
    c[1] += 0.25 * x[1];
    c[2] += 0.25 * x[2];
  }
  return this->Depth(c);
}

template <typename F>
void vtkMPVOVisibilitySort::ForEachSuccessor(int32_t t, F&& f) const
{
  const int32_t* nbr = this->Mesh->GetNeighbors();
  for (int k = 0; k < 4; ++k)
  {
    const int32_t x = this->TetFace[4 * t + k];
    if (x >= 0)
    {
      const int s = (x & 1) ? -this->FaceSign[x >> 1] : this->FaceSign[x >> 1];
      if (s > 0)
      {
        f(nbr[4 * t + k]);
      }
    }
  }
  if (!this->ExtraOffsets.empty())
  {
    for (int64_t i = this->ExtraOffsets[t]; i < this->ExtraOffsets[t + 1]; ++i)
    {
      f(this->ExtraTargets[i]);
    }
  }
}

void vtkMPVOVisibilitySort::Sort()
{
  ++this->SortCount;
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  const vtkIdType nf = static_cast<vtkIdType>(this->FacePlane.size() / 4);
  const bool par = this->ViewParallel;
  const double k0 = this->ViewKey[0], k1 = this->ViewKey[1], k2 = this->ViewKey[2];

  // Pass 1: the side of each interior face's plane the viewpoint lies on.
  this->FaceSign.resize(nf);
  tv::ParallelFor(this->UseThreads, nf, MinParallel,
    [this, par, k0, k1, k2](vtkIdType b, vtkIdType e)
    {
      const double* p = this->FacePlane.data();
      int8_t* sign = this->FaceSign.data();
      for (vtkIdType f = b; f < e; ++f)
      {
        const double* q = p + 4 * f;
        const double s =
          par ? -(q[0] * k0 + q[1] * k1 + q[2] * k2) : q[0] * k0 + q[1] * k1 + q[2] * k2 - q[3];
        sign[f] = static_cast<int8_t>((s > 0.0) - (s < 0.0));
      }
    });

  // Pass 2: in-degree (back to front: neighbours behind the tet).
  this->InDegree.resize(nt);
  tv::ParallelFor(this->UseThreads, nt, MinParallel,
    [this](vtkIdType b, vtkIdType e)
    {
      const int32_t* tf = this->TetFace.data();
      const int8_t* sign = this->FaceSign.data();
      for (vtkIdType t = b; t < e; ++t)
      {
        int32_t c = 0;
        for (int k = 0; k < 4; ++k)
        {
          const int32_t x = tf[4 * t + k];
          if (x >= 0)
          {
            const int s = (x & 1) ? -sign[x >> 1] : sign[x >> 1];
            c += s < 0 ? 1 : 0;
          }
        }
        this->InDegree[t] = c;
      }
    });

  this->ExtraOffsets.clear();
  this->ExtraTargets.clear();
  this->AddViewConstraints();
  for (int32_t u : this->ExtraTargets)
  {
    ++this->InDegree[u];
  }

  // Sources, seeded by depth for MPVONC.
  std::vector<int32_t> seeds;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (this->InDegree[t] == 0)
    {
      seeds.push_back(static_cast<int32_t>(t));
    }
  }
  this->UsedSeeding = this->NonConvex == 1 || (this->NonConvex == -1 && !this->MeshConvex);
  if (this->UsedSeeding)
  {
    this->SeedSources(seeds);
  }

  // Kahn's algorithm; released cells on a stack, a new source when it is empty.
  this->Done.assign(nt, 0);
  this->TetOrder.resize(nt);
  this->CycleCandidates.clear();
  this->NextCandidate = 0;
  this->CyclesFound = this->CellsInCycles = this->CycleBreaks = 0;
  this->CycleCells.clear();
  std::vector<int32_t> stack;
  stack.reserve(1024);
  size_t nextSeed = 0;
  vtkIdType emitted = 0;
  while (emitted < nt)
  {
    if (stack.empty())
    {
      while (nextSeed < seeds.size() && this->Done[seeds[nextSeed]])
      {
        ++nextSeed;
      }
      if (nextSeed < seeds.size())
      {
        stack.push_back(seeds[nextSeed++]);
      }
      else
      {
        stack.push_back(this->BreakCycle());
        ++this->CycleBreaks;
      }
    }
    const int32_t t = stack.back();
    stack.pop_back();
    if (this->Done[t])
    {
      continue;
    }
    this->Done[t] = 1;
    this->TetOrder[emitted++] = t;
    this->ForEachSuccessor(t,
      [this, &stack](int32_t u)
      {
        if (!this->Done[u] && --this->InDegree[u] == 0)
        {
          stack.push_back(u);
        }
      });
  }
  if (this->CyclesFound > 0 && !this->WarnedCycles)
  {
    this->WarnedCycles = true;
    vtkWarningMacro("Visibility cycles: " << this->CyclesFound << " cyclic group(s) of cells, "
                                          << this->CellsInCycles
                                          << " tetrahedra in them; each is broken by emitting "
                                             "its farthest cell first (reported once).");
  }

  this->Order.resize(nt);
  for (vtkIdType i = 0; i < nt; ++i)
  {
    const int32_t t = this->TetOrder[i];
    this->Order[i] = this->InputId.empty() ? t : this->InputId[t];
  }
}

void vtkMPVOVisibilitySort::SeedSources(std::vector<int32_t>& seeds)
{
  const int32_t* nbr = this->Mesh->GetNeighbors();
  const bool par = this->ViewParallel;
  std::vector<std::pair<double, int32_t>> keyed(seeds.size());
  tv::ParallelFor(this->UseThreads, static_cast<vtkIdType>(seeds.size()), MinParallel,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        const int32_t t = seeds[i];
        double best = -VTK_DOUBLE_MAX;
        for (int f = 0; f < 4; ++f)
        {
          if (nbr[4 * t + f] >= 0)
          {
            continue;
          }
          double n[3], d;
          this->Mesh->GetFacePlane(t, f, n, d);
          const double s = par
            ? -(n[0] * this->ViewKey[0] + n[1] * this->ViewKey[1] + n[2] * this->ViewKey[2])
            : n[0] * this->ViewKey[0] + n[1] * this->ViewKey[1] + n[2] * this->ViewKey[2] - d;
          if (s >= 0.0)
          {
            continue; // front-facing or edge-on
          }
          double c[3] = { 0, 0, 0 };
          for (int v = 0; v < 3; ++v)
          {
            double x[3];
            this->Mesh->GetTetPoint(t, vtkTetraMesh::FaceVertex[f][v], x);
            c[0] += x[0] / 3.0;
            c[1] += x[1] / 3.0;
            c[2] += x[2] / 3.0;
          }
          best = std::max(best, this->Depth(c));
        }
        keyed[i] = { best > -VTK_DOUBLE_MAX ? best : this->CentroidDepth(t), t };
      }
    });
  std::sort(keyed.begin(), keyed.end(),
    [](const std::pair<double, int32_t>& a, const std::pair<double, int32_t>& b)
    { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  for (size_t i = 0; i < seeds.size(); ++i)
  {
    seeds[i] = keyed[i].second;
  }
}

int32_t vtkMPVOVisibilitySort::BreakCycle()
{
  while (this->NextCandidate < this->CycleCandidates.size() &&
    this->Done[this->CycleCandidates[this->NextCandidate]])
  {
    ++this->NextCandidate;
  }
  if (this->NextCandidate < this->CycleCandidates.size())
  {
    return this->CycleCandidates[this->NextCandidate++];
  }
  // Strongly connected components of the cells left (Tarjan).
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  tv::SortGraph g;
  g.Build(nt, this->Done,
    [this](int32_t t, std::vector<int32_t>& out)
    { this->ForEachSuccessor(t, [&out](int32_t u) { out.push_back(u); }); });
  g.StronglyConnectedComponents();
  if (this->CycleBreaks == 0)
  {
    this->CyclesFound = g.NontrivialComponents;
    this->CellsInCycles = g.CellsInNontrivialComponents;
    this->CycleCells.clear();
    for (size_t i = 0; i < g.Cells.size(); ++i)
    {
      if (g.ComponentSize[g.Component[i]] > 1)
      {
        const int32_t t = g.Cells[i];
        this->CycleCells.push_back(this->InputId.empty() ? t : this->InputId[t]);
      }
    }
  }
  std::vector<std::pair<double, int32_t>> cand;
  for (int32_t t : g.SourceComponentCells())
  {
    cand.emplace_back(this->CentroidDepth(t), t);
  }
  std::sort(cand.begin(), cand.end(),
    [](const std::pair<double, int32_t>& a, const std::pair<double, int32_t>& b)
    { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  this->CycleCandidates.clear();
  for (const auto& c : cand)
  {
    this->CycleCandidates.push_back(c.second);
  }
  this->NextCandidate = 0;
  if (this->CycleCandidates.empty())
  {
    // Cannot happen when the graph is consistent; emit any cell left rather than stall.
    for (vtkIdType t = 0; t < nt; ++t)
    {
      if (!this->Done[t])
      {
        return static_cast<int32_t>(t);
      }
    }
  }
  return this->CycleCandidates[this->NextCandidate++];
}

void vtkMPVOVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NonConvex: " << this->NonConvex << "\n";
  os << indent << "UseThreads: " << this->UseThreads << "\n";
  os << indent << "Mesh: " << (this->ExternalMesh ? "given (SetMesh)" : "built from the input")
     << "\n";
  os << indent << "MeshIsConvex: " << this->MeshConvex << "\n";
  os << indent << "CyclesFound: " << this->CyclesFound << "\n";
  os << indent << "CellsInCycles: " << this->CellsInCycles << "\n";
  os << indent << "Sorts: " << this->SortCount << "\n";
}
