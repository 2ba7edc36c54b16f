// SPDX-License-Identifier: BSD-3-Clause
#include "tvVisibilityOrderChecker.h"

#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkIdList.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tv
{

ViewFrame ViewFrameFromCamera(vtkCamera* camera)
{
  ViewFrame f;
  double eye[3], dop[3], up[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(dop);
  camera->GetViewUp(up);
  f.Set(eye, dop, up, camera->GetParallelProjection() != 0);
  return f;
}

void VisibilityOrderChecker::SetGrid(vtkUnstructuredGrid* grid, vtkMatrix4x4* model)
{
  this->Tets.clear();
  this->World.clear();
  this->Degenerate = 0;
  this->PairsValid = false;
  this->InputCells = grid ? grid->GetNumberOfCells() : 0;
  if (!grid)
  {
    return;
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < this->InputCells; ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      continue;
    }
    grid->GetCellPoints(c, ids);
    double w[4][3];
    for (int v = 0; v < 4; ++v)
    {
      double x[4] = { 0, 0, 0, 1 };
      grid->GetPoint(ids->GetId(v), x);
      if (model)
      {
        model->MultiplyPoint(x, x);
        x[0] /= x[3];
        x[1] /= x[3];
        x[2] /= x[3];
      }
      std::copy(x, x + 3, w[v]);
    }
    // Flat tets have no volume to order (vtkTetraMesh's degenerate criterion).
    double e[3][3], longest = 0.0;
    for (int v = 1; v < 4; ++v)
    {
      for (int k = 0; k < 3; ++k)
      {
        e[v - 1][k] = w[v][k] - w[0][k];
      }
    }
    for (int a = 0; a < 4; ++a)
    {
      for (int b = a + 1; b < 4; ++b)
      {
        const double dx = w[a][0] - w[b][0], dy = w[a][1] - w[b][1], dz = w[a][2] - w[b][2];
        longest = std::max(longest, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
    double n[3];
    ViewFrame::Cross(e[0], e[1], n);
    const double vol6 = std::fabs(n[0] * e[2][0] + n[1] * e[2][1] + n[2] * e[2][2]);
    if (!(vol6 > this->DegenerateTolerance * longest * longest * longest))
    {
      ++this->Degenerate;
      continue;
    }
    Tet t{};
    t.Id = c;
    this->Tets.push_back(t);
    for (int v = 0; v < 4; ++v)
    {
      this->World.insert(this->World.end(), { w[v][0], w[v][1], w[v][2] });
    }
  }
  // Outward face planes.
  static const int face[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  for (size_t i = 0; i < this->Tets.size(); ++i)
  {
    const double* p = &this->World[12 * i];
    for (int f = 0; f < 4; ++f)
    {
      const double* a = p + 3 * face[f][0];
      const double* b = p + 3 * face[f][1];
      const double* c = p + 3 * face[f][2];
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      double n[3];
      ViewFrame::Cross(u, w, n);
      ViewFrame::Normalize(n);
      double d = n[0] * a[0] + n[1] * a[1] + n[2] * a[2];
      const double* o = p + 3 * f; // the opposite vertex must be inside
      if (n[0] * o[0] + n[1] * o[1] + n[2] * o[2] - d > 0.0)
      {
        n[0] = -n[0];
        n[1] = -n[1];
        n[2] = -n[2];
        d = -d;
      }
      double* q = this->Tets[i].Plane[f];
      q[0] = n[0];
      q[1] = n[1];
      q[2] = n[2];
      q[3] = d;
    }
  }
}

void VisibilityOrderChecker::SetCamera(vtkCamera* camera)
{
  this->HaveCamera = camera != nullptr;
  if (camera)
  {
    this->Frame = ViewFrameFromCamera(camera);
  }
  this->PairsValid = false;
}

namespace
{
// Parameter interval of the ray inside a tet; false when it misses.
bool RayInterval(const double planes[4][4], const double o[3], const double d[3], bool clampZero,
  double& t0, double& t1)
{
  t0 = clampZero ? 0.0 : -std::numeric_limits<double>::max();
  t1 = std::numeric_limits<double>::max();
  for (int f = 0; f < 4; ++f)
  {
    const double* q = planes[f];
    const double nd = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
    const double no = q[0] * o[0] + q[1] * o[1] + q[2] * o[2] - q[3];
    if (nd == 0.0)
    {
      if (no > 0.0)
      {
        return false;
      }
      continue;
    }
    const double t = -no / nd;
    if (nd > 0.0)
    {
      t1 = std::min(t1, t);
    }
    else
    {
      t0 = std::max(t0, t);
    }
  }
  return t1 > t0;
}
} // namespace

void VisibilityOrderChecker::ProjectTets(double box[4])
{
  const int64_t n = static_cast<int64_t>(this->Tets.size());
  box[0] = box[2] = std::numeric_limits<double>::max();
  box[1] = box[3] = -std::numeric_limits<double>::max();
  double scale = 0.0;
  for (int64_t i = 0; i < n; ++i)
  {
    const double* p = &this->World[12 * i];
    for (int v = 0; v < 4; ++v)
    {
      for (int k = 0; k < 3; ++k)
      {
        scale = std::max(scale, std::fabs(p[3 * v + k] - this->Frame.Eye[k]));
      }
    }
  }
  for (int64_t i = 0; i < n; ++i)
  {
    Tet& t = this->Tets[i];
    double s[8];
    t.Skip = false;
    for (int v = 0; v < 4 && !t.Skip; ++v)
    {
      t.Skip = !this->Frame.Project(&this->World[12 * i + 3 * v], s + 2 * v, 1e-9 * scale);
    }
    if (t.Skip)
    {
      ++this->Skipped;
      continue;
    }
    t.HullSize = ConvexHull2D(s, 4, t.Hull);
    t.Area2 = t.HullSize >= 3 ? PolygonArea2(t.Hull, t.HullSize) : 0.0;
    t.Box[0] = std::min({ s[0], s[2], s[4], s[6] });
    t.Box[1] = std::max({ s[0], s[2], s[4], s[6] });
    t.Box[2] = std::min({ s[1], s[3], s[5], s[7] });
    t.Box[3] = std::max({ s[1], s[3], s[5], s[7] });
    box[0] = std::min(box[0], t.Box[0]);
    box[1] = std::max(box[1], t.Box[1]);
    box[2] = std::min(box[2], t.Box[2]);
    box[3] = std::max(box[3], t.Box[3]);
  }
}

void VisibilityOrderChecker::FindPairs()
{
  this->FrontBack.clear();
  this->Skipped = 0;
  this->UnresolvedPairs = 0;
  const int64_t n = static_cast<int64_t>(this->Tets.size());
  double box[4];
  this->ProjectTets(box);
  if (!(box[1] >= box[0]) || !(box[3] >= box[2]))
  {
    return;
  }
  // Screen grid of the bounding boxes.
  const int g = std::max(1, std::min(512, static_cast<int>(std::sqrt(static_cast<double>(n)))));
  const double wx = (box[1] - box[0]) / g + 1e-300, wy = (box[3] - box[2]) / g + 1e-300;
  auto cellX = [&](double x)
  { return std::min(g - 1, std::max(0, static_cast<int>((x - box[0]) / wx))); };
  auto cellY = [&](double y)
  { return std::min(g - 1, std::max(0, static_cast<int>((y - box[2]) / wy))); };
  std::vector<int64_t> start(static_cast<size_t>(g) * g + 1, 0);
  for (int pass = 0; pass < 2; ++pass)
  {
    std::vector<int64_t> fill;
    if (pass == 1)
    {
      for (size_t b = 1; b < start.size(); ++b)
      {
        start[b] += start[b - 1];
      }
      fill.assign(start.begin(), start.end() - 1);
    }
    for (int64_t i = 0; i < n; ++i)
    {
      const Tet& t = this->Tets[i];
      if (t.Skip || t.HullSize < 3)
      {
        continue;
      }
      for (int y = cellY(t.Box[2]); y <= cellY(t.Box[3]); ++y)
      {
        for (int x = cellX(t.Box[0]); x <= cellX(t.Box[1]); ++x)
        {
          if (pass == 0)
          {
            ++start[static_cast<size_t>(y) * g + x + 1];
          }
          else
          {
            this->BinItems[fill[static_cast<size_t>(y) * g + x]++] = static_cast<int32_t>(i);
          }
        }
      }
    }
    if (pass == 0)
    {
      int64_t total = 0;
      for (size_t b = 1; b < start.size(); ++b)
      {
        total += start[b];
      }
      this->BinItems.resize(total);
    }
  }
  // Pairs per bin; a pair is tested in the bin holding the low corner of the boxes' overlap.
  const int64_t nb = static_cast<int64_t>(g) * g;
  std::vector<std::vector<std::pair<int32_t, int32_t>>> found(nb);
  std::vector<int64_t> unresolved(nb, 0);
  vtkSMPTools::For(0, nb,
    [&](int64_t b0, int64_t b1)
    {
      double clip[2 * 16];
      for (int64_t b = b0; b < b1; ++b)
      {
        const int bx = static_cast<int>(b % g), by = static_cast<int>(b / g);
        for (int64_t i = start[b]; i < start[b + 1]; ++i)
        {
          const Tet& A = this->Tets[this->BinItems[i]];
          for (int64_t j = i + 1; j < start[b + 1]; ++j)
          {
            const Tet& B = this->Tets[this->BinItems[j]];
            const double lx = std::max(A.Box[0], B.Box[0]), ly = std::max(A.Box[2], B.Box[2]);
            if (lx > std::min(A.Box[1], B.Box[1]) || ly > std::min(A.Box[3], B.Box[3]) ||
              cellX(lx) != bx || cellY(ly) != by)
            {
              continue;
            }
            const int m = ClipConvex(A.Hull, A.HullSize, B.Hull, B.HullSize, clip);
            if (m < 3)
            {
              continue;
            }
            const double a2 = PolygonArea2(clip, m);
            if (!(a2 > 1e-6 * std::min(A.Area2, B.Area2)))
            {
              continue;
            }
            double c[2], o[3], d[3];
            PolygonCentroid(clip, m, c);
            this->Frame.Ray(c, o, d);
            double a0, a1, b0r, b1r;
            const bool persp = !this->Frame.Parallel;
            if (!RayInterval(A.Plane, o, d, persp, a0, a1) ||
              !RayInterval(B.Plane, o, d, persp, b0r, b1r))
            {
              ++unresolved[b];
              continue;
            }
            const int32_t ia = this->BinItems[i], ib = this->BinItems[j];
            if (a0 + a1 < b0r + b1r)
            {
              found[b].emplace_back(ia, ib);
            }
            else
            {
              found[b].emplace_back(ib, ia);
            }
          }
        }
      }
    });
  for (int64_t b = 0; b < nb; ++b)
  {
    this->FrontBack.insert(this->FrontBack.end(), found[b].begin(), found[b].end());
    this->UnresolvedPairs += unresolved[b];
  }
  this->PairsValid = true;
}

std::vector<std::pair<vtkIdType, vtkIdType>> VisibilityOrderChecker::GetFrontBackPairs()
{
  std::vector<std::pair<vtkIdType, vtkIdType>> out;
  if (!this->HaveCamera || this->Tets.empty() ||
    static_cast<int64_t>(this->Tets.size()) > this->MaxCells)
  {
    return out;
  }
  if (!this->PairsValid)
  {
    this->FindPairs();
  }
  for (const auto& fb : this->FrontBack)
  {
    out.emplace_back(this->Tets[fb.first].Id, this->Tets[fb.second].Id);
  }
  return out;
}

OrderCheck VisibilityOrderChecker::Check(const std::vector<vtkIdType>& order, bool backToFront)
{
  OrderCheck r;
  if (!this->HaveCamera || this->Tets.empty() ||
    static_cast<int64_t>(this->Tets.size()) > this->MaxCells)
  {
    return r;
  }
  if (!this->PairsValid)
  {
    this->FindPairs();
  }
  r.Checked = true;
  r.Cells = static_cast<int64_t>(this->Tets.size());
  r.SkippedCells = this->Skipped;
  r.DegenerateCells = this->Degenerate;
  r.Unresolved = this->UnresolvedPairs;
  r.OverlappingPairs = static_cast<int64_t>(this->FrontBack.size());
  // Position (back to front) of each input cell.
  std::vector<int64_t> pos(this->InputCells, -1);
  const int64_t n = static_cast<int64_t>(order.size());
  for (int64_t k = 0; k < n; ++k)
  {
    const vtkIdType id = order[k];
    if (id < 0 || id >= this->InputCells || pos[id] >= 0)
    {
      ++r.Duplicates;
      continue;
    }
    pos[id] = backToFront ? k : n - 1 - k;
  }
  for (const Tet& t : this->Tets)
  {
    r.Missing += pos[t.Id] < 0 ? 1 : 0;
  }
  for (const auto& fb : this->FrontBack)
  {
    const vtkIdType front = this->Tets[fb.first].Id, back = this->Tets[fb.second].Id;
    if (pos[front] >= 0 && pos[back] >= 0 && pos[front] < pos[back])
    {
      if (r.Violations++ < 10)
      {
        r.Examples.emplace_back(front, back);
      }
    }
  }
  return r;
}

} // namespace tv
