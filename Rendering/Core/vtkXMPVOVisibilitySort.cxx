// SPDX-License-Identifier: BSD-3-Clause
#include "vtkXMPVOVisibilitySort.h"

#include "tvSortGraph.h"

#include "tvScreenGeometry.h"

#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <utility>

vtkStandardNewMacro(vtkXMPVOVisibilitySort);

vtkXMPVOVisibilitySort::vtkXMPVOVisibilitySort()
{
  this->NonConvex = 1; // depth-seeded sources; only ties depend on it
}

vtkXMPVOVisibilitySort::~vtkXMPVOVisibilitySort() = default;

namespace
{
// Boundary-face passes over fewer faces than this run in one thread.
constexpr vtkIdType MinParallelFaces = 2001;
struct ProjectedFace
{
  int32_t Tet;
  double Plane[4];
  double X[9];   // the triangle (object space)
  double Side;   // sign of the eye's side of the plane (+1 entry, -1 exit)
  double Tri[6]; // counter-clockwise screen triangle
  double Area2;
  double Box[4];
};
// Which side of p's plane the triangle x lies: +1 all on the eye's side, -1 all
// on the far side, 0 on the plane (within tol), 2 across it.
int SideOf(const ProjectedFace& p, const double* x, double tol)
{
  bool nearSide = false, farSide = false;
  for (int v = 0; v < 3; ++v)
  {
    const double* y = x + 3 * v;
    const double h =
      p.Side * (p.Plane[0] * y[0] + p.Plane[1] * y[1] + p.Plane[2] * y[2] - p.Plane[3]);
    nearSide = nearSide || h > tol;
    farSide = farSide || h < -tol;
  }
  return nearSide && farSide ? 2 : nearSide ? 1 : farSide ? -1 : 0;
}

/**
 * Whether the entry face F is behind the exit face B (their projections overlap):
 * decided by the planes where one separates them (Newell's tests, robust for the
 * thin, nearly edge-on faces of boundary layers), by the ray through the centroid
 * of the overlap otherwise. Coplanar faces (a crack) count as F behind B.
 */
bool FaceIsBehind(
  const ProjectedFace& B, const ProjectedFace& F, double eps, const tv::ViewFrame& frame)
{
  const int fb = SideOf(B, F.X, eps);
  if (fb <= 0)
  {
    return true; // F on the far side of B's plane
  }
  if (fb == 1)
  {
    return false;
  }
  const int bf = SideOf(F, B.X, eps);
  if (bf == 1 || bf == 0)
  {
    return true; // B on the eye's side of F's plane
  }
  if (bf == -1)
  {
    return false;
  }
  double clip[2 * 16];
  const int m = tv::ClipConvex(B.Tri, 3, F.Tri, 3, clip);
  double c[2], o[3], d[3];
  tv::PolygonCentroid(clip, m, c);
  frame.Ray(c, o, d);
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double tb = tv::RayPlane(o, d, B.Plane, B.Plane[3]);
  const double tf = tv::RayPlane(o, d, F.Plane, F.Plane[3]);
  return std::isfinite(tb) && std::isfinite(tf) && (tf - tb) * len >= -eps;
}
// What ProjectBoundaryFaces makes of a boundary face.
enum FaceKind : uint8_t
{
  SkippedFace = 0, // edge-on or of no screen area
  EntryFace = 1,
  ExitFace = 2,
  UnprojectedFace = 3 // a corner at or behind the eye (counted as skipped)
};

// Classify and project the boundary faces (FaceKind per face), in parallel.
void ProjectBoundaryFaces(vtkTetraMesh* mesh, const tv::ViewFrame& frame, const double key[3],
  bool par, double scale, bool threads, std::vector<ProjectedFace>& faces,
  std::vector<uint8_t>& kind)
{
  const std::vector<int64_t>& boundary = mesh->GetBoundaryFaces();
  const vtkIdType nb = static_cast<vtkIdType>(boundary.size());
  faces.assign(nb, ProjectedFace());
  kind.assign(nb, SkippedFace);
  tv::ParallelFor(threads, nb, MinParallelFaces,
    [&](vtkIdType b0, vtkIdType b1)
    {
      for (vtkIdType i = b0; i < b1; ++i)
      {
        const int32_t t = static_cast<int32_t>(boundary[i] / 4);
        const int f = static_cast<int>(boundary[i] % 4);
        ProjectedFace& pf = faces[i];
        pf.Tet = t;
        double n[3], d;
        mesh->GetFacePlane(t, f, n, d);
        pf.Plane[0] = n[0];
        pf.Plane[1] = n[1];
        pf.Plane[2] = n[2];
        pf.Plane[3] = d;
        const double* k = key;
        const double s = par ? -(n[0] * k[0] + n[1] * k[1] + n[2] * k[2])
                             : n[0] * k[0] + n[1] * k[1] + n[2] * k[2] - d;
        if (s == 0.0)
        {
          continue;
        }
        bool ok = true;
        for (int v = 0; v < 3 && ok; ++v)
        {
          double x[3];
          mesh->GetTetPoint(t, vtkTetraMesh::FaceVertex[f][v], x);
          std::copy(x, x + 3, pf.X + 3 * v);
          ok = frame.Project(x, pf.Tri + 2 * v, 1e-9 * scale);
        }
        if (!ok)
        {
          kind[i] = UnprojectedFace;
          continue;
        }
        tv::MakeCounterClockwise(pf.Tri, 3);
        pf.Area2 = tv::PolygonArea2(pf.Tri, 3);
        if (!(pf.Area2 > 0.0))
        {
          continue;
        }
        pf.Box[0] = std::min({ pf.Tri[0], pf.Tri[2], pf.Tri[4] });
        pf.Box[1] = std::max({ pf.Tri[0], pf.Tri[2], pf.Tri[4] });
        pf.Box[2] = std::min({ pf.Tri[1], pf.Tri[3], pf.Tri[5] });
        pf.Box[3] = std::max({ pf.Tri[1], pf.Tri[3], pf.Tri[5] });
        kind[i] = s > 0.0 ? EntryFace : ExitFace;
        pf.Side = s > 0.0 ? 1.0 : -1.0;
      }
    });
}

// A screen grid of the entry faces' boxes (CSR: the faces of bin b are Items[Start[b] ..
// Start[b + 1])), over Box, the entry faces' bounding box.
struct EntryGrid
{
  int G = 1;
  double Box[4] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  double WX = 1.0, WY = 1.0;
  std::vector<int64_t> Start;
  std::vector<int32_t> Items;

  int CellX(double x) const
  {
    return std::min(this->G - 1, std::max(0, static_cast<int>((x - this->Box[0]) / this->WX)));
  }
  int CellY(double y) const
  {
    return std::min(this->G - 1, std::max(0, static_cast<int>((y - this->Box[2]) / this->WY)));
  }

  // Calls f(bin) for every bin the box b covers.
  template <typename F>
  void ForBins(const double b[4], const F& f) const
  {
    for (int y = this->CellY(b[2]); y <= this->CellY(b[3]); ++y)
    {
      for (int x = this->CellX(b[0]); x <= this->CellX(b[1]); ++x)
      {
        f(x, y, static_cast<size_t>(y) * this->G + x);
      }
    }
  }

  void Build(const std::vector<ProjectedFace>& faces, const std::vector<int32_t>& entry)
  {
    this->G =
      std::max(1, std::min(1024, static_cast<int>(std::sqrt(static_cast<double>(entry.size())))));
    this->WX = std::max((this->Box[1] - this->Box[0]) / this->G, 1e-300);
    this->WY = std::max((this->Box[3] - this->Box[2]) / this->G, 1e-300);
    this->Start.assign(static_cast<size_t>(this->G) * this->G + 1, 0);
    for (int32_t e : entry)
    {
      this->ForBins(faces[e].Box, [&](int, int, size_t bin) { ++this->Start[bin + 1]; });
    }
    for (size_t b = 1; b < this->Start.size(); ++b)
    {
      this->Start[b] += this->Start[b - 1];
    }
    this->Items.resize(this->Start.back());
    std::vector<int64_t> fill(this->Start.begin(), this->Start.end() - 1);
    for (int32_t e : entry)
    {
      this->ForBins(faces[e].Box, [&](int, int, size_t bin) { this->Items[fill[bin]++] = e; });
    }
  }
};

using EdgeList = std::vector<std::pair<int32_t, int32_t>>;

// Exit face B against the entry faces it overlaps on screen: (F's tet, B's tet) for each F
// behind B. A pair is tested in the bin of its overlap's lower corner only.
void ConstrainExitFace(const std::vector<ProjectedFace>& faces, const EntryGrid& grid,
  const ProjectedFace& B, double eps, const tv::ViewFrame& frame, EdgeList& edges)
{
  const double* box = grid.Box;
  if (B.Box[1] < box[0] || B.Box[0] > box[1] || B.Box[3] < box[2] || B.Box[2] > box[3])
  {
    return;
  }
  double clip[2 * 16];
  grid.ForBins(B.Box,
    [&](int x, int y, size_t bin)
    {
      for (int64_t k = grid.Start[bin]; k < grid.Start[bin + 1]; ++k)
      {
        const ProjectedFace& F = faces[grid.Items[k]];
        if (F.Tet == B.Tet)
        {
          continue;
        }
        const double lx = std::max(B.Box[0], F.Box[0]), ly = std::max(B.Box[2], F.Box[2]);
        if (lx > std::min(B.Box[1], F.Box[1]) || ly > std::min(B.Box[3], F.Box[3]) ||
          grid.CellX(lx) != x || grid.CellY(ly) != y)
        {
          continue;
        }
        const int m = tv::ClipConvex(B.Tri, 3, F.Tri, 3, clip);
        if (m < 3 || !(tv::PolygonArea2(clip, m) > 1e-9 * std::min(B.Area2, F.Area2)))
        {
          continue;
        }
        if (FaceIsBehind(B, F, eps, frame))
        {
          edges.emplace_back(F.Tet, B.Tet); // F's tet is behind B's
        }
      }
    });
}
} // namespace

void vtkXMPVOVisibilitySort::AddViewConstraints()
{
  this->BoundaryConstraints = 0;
  this->SkippedFaces = 0;
  if (this->MeshConvex)
  {
    return;
  }
  tv::ViewFrame frame;
  frame.Set(this->ViewEye, this->ViewForward, nullptr, this->ViewParallel);
  double bounds[6];
  this->Mesh->GetBounds(bounds);
  double scale = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    scale = std::max({ scale, std::fabs(bounds[2 * k] - this->ViewEye[k]),
      std::fabs(bounds[2 * k + 1] - this->ViewEye[k]), bounds[2 * k + 1] - bounds[2 * k] });
  }

  std::vector<ProjectedFace> faces;
  std::vector<uint8_t> kind;
  ProjectBoundaryFaces(
    this->Mesh, frame, this->ViewKey, this->ViewParallel, scale, this->UseThreads, faces, kind);
  std::vector<int32_t> entry, exits;
  EntryGrid grid;
  double* box = grid.Box;
  for (size_t i = 0; i < kind.size(); ++i)
  {
    if (kind[i] == UnprojectedFace)
    {
      ++this->SkippedFaces;
    }
    else if (kind[i] == EntryFace)
    {
      entry.push_back(static_cast<int32_t>(i));
      box[0] = std::min(box[0], faces[i].Box[0]);
      box[1] = std::max(box[1], faces[i].Box[1]);
      box[2] = std::min(box[2], faces[i].Box[2]);
      box[3] = std::max(box[3], faces[i].Box[3]);
    }
    else if (kind[i] == ExitFace)
    {
      exits.push_back(static_cast<int32_t>(i));
    }
  }
  if (entry.empty() || exits.empty())
  {
    return;
  }
  grid.Build(faces, entry);

  // Exit faces against the entry faces they overlap on screen.
  const double eps = 1e-9 * scale;
  vtkSMPThreadLocal<EdgeList> local;
  tv::ParallelFor(this->UseThreads, static_cast<vtkIdType>(exits.size()), MinParallelFaces,
    [&](vtkIdType i0, vtkIdType i1)
    {
      EdgeList& edges = local.Local();
      for (vtkIdType i = i0; i < i1; ++i)
      {
        ConstrainExitFace(faces, grid, faces[exits[i]], eps, frame, edges);
      }
    });

  // CSR by source tet.
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  this->ExtraOffsets.assign(nt + 1, 0);
  for (auto& edges : local)
  {
    for (const auto& e : edges)
    {
      ++this->ExtraOffsets[e.first + 1];
    }
    this->BoundaryConstraints += static_cast<vtkIdType>(edges.size());
  }
  for (vtkIdType t = 0; t < nt; ++t)
  {
    this->ExtraOffsets[t + 1] += this->ExtraOffsets[t];
  }
  this->ExtraTargets.resize(this->ExtraOffsets[nt]);
  std::vector<int64_t> fill(this->ExtraOffsets.begin(), this->ExtraOffsets.end() - 1);
  for (auto& edges : local)
  {
    for (const auto& e : edges)
    {
      this->ExtraTargets[fill[e.first]++] = e.second;
    }
  }
}

void vtkXMPVOVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BoundaryConstraints: " << this->BoundaryConstraints << "\n";
  os << indent << "SkippedBoundaryFaces: " << this->SkippedFaces << "\n";
}
