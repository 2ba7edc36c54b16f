// SPDX-License-Identifier: BSD-3-Clause
#include "tvPlaneSplit.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

namespace tv
{
namespace
{
using P3 = std::array<double, 3>;
using Tet = std::array<vtkIdType, 4>;
using Combo = std::vector<std::pair<vtkIdType, double>>; // input point id, weight

double SignedVolume(const P3& a, const P3& b, const P3& c, const P3& d)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0])) /
    6.0;
}

/// The mesh being split: its points (the input's, then the new ones with the input points
/// they interpolate), its tetrahedra and the input cell each comes from.
struct SplitMesh
{
  std::vector<P3> X;
  vtkIdType InputPoints = 0;
  std::vector<Combo> NewPointWeights; // of point InputPoints + i
  std::map<std::array<double, 6>, vtkIdType> EdgePoints;
  std::vector<Tet> Tets;
  std::vector<vtkIdType> Source;

  /// The global order of points: by position, then (coincident points) by id.
  bool Less(vtkIdType a, vtkIdType b) const
  {
    return this->X[a] < this->X[b] || (this->X[a] == this->X[b] && a < b);
  }

  double Volume(const Tet& t) const
  {
    return SignedVolume(this->X[t[0]], this->X[t[1]], this->X[t[2]], this->X[t[3]]);
  }

  Combo Weights(vtkIdType id) const
  {
    return id < this->InputPoints ? Combo{ { id, 1.0 } }
                                  : this->NewPointWeights[id - this->InputPoints];
  }

  vtkIdType EdgePoint(vtkIdType a, vtkIdType b, const AxisPlane& plane);
};

/// The point where the plane crosses edge (a, b): keyed by the end points' positions and
/// computed from the smaller one, so that every cell (on every process) gets the same one.
vtkIdType SplitMesh::EdgePoint(vtkIdType a, vtkIdType b, const AxisPlane& plane)
{
  if (this->Less(b, a))
  {
    std::swap(a, b);
  }
  const P3 A = this->X[a];
  const P3 B = this->X[b];
  const std::array<double, 6> key = { A[0], A[1], A[2], B[0], B[1], B[2] };
  const auto found = this->EdgePoints.find(key);
  if (found != this->EdgePoints.end())
  {
    return found->second;
  }
  const int ax = plane.Axis;
  const double t = (plane.Value - A[ax]) / (B[ax] - A[ax]);
  P3 p;
  for (int i = 0; i < 3; ++i)
  {
    p[i] = A[i] + t * (B[i] - A[i]);
  }
  p[ax] = plane.Value;
  Combo w;
  for (const auto& aw : this->Weights(a))
  {
    w.emplace_back(aw.first, (1.0 - t) * aw.second);
  }
  for (const auto& bw : this->Weights(b))
  {
    auto same = std::find_if(w.begin(), w.end(),
      [&bw](const std::pair<vtkIdType, double>& x) { return x.first == bw.first; });
    if (same != w.end())
    {
      same->second += t * bw.second;
    }
    else
    {
      w.emplace_back(bw.first, t * bw.second);
    }
  }
  const vtkIdType id = static_cast<vtkIdType>(this->X.size());
  this->X.push_back(p);
  this->NewPointWeights.push_back(std::move(w));
  this->EdgePoints.emplace(key, id);
  return id;
}

/// The points of a cut polygon (convex, on the plane) in cyclic order, by angle about
/// their mean in the plane's coordinates.
void OrderOnPlane(const SplitMesh& m, int axis, std::vector<vtkIdType>& poly)
{
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  double cu = 0.0, cv = 0.0;
  for (vtkIdType id : poly)
  {
    cu += m.X[id][u];
    cv += m.X[id][v];
  }
  cu /= static_cast<double>(poly.size());
  cv /= static_cast<double>(poly.size());
  std::vector<std::pair<double, vtkIdType>> byAngle;
  for (vtkIdType id : poly)
  {
    byAngle.emplace_back(std::atan2(m.X[id][v] - cv, m.X[id][u] - cu), id);
  }
  std::sort(byAngle.begin(), byAngle.end());
  for (size_t k = 0; k < poly.size(); ++k)
  {
    poly[k] = byAngle[k].second;
  }
}

/// Cone from `apex` over the faces not through it, each a fan from its smallest point;
/// the tets take the orientation `sign` of the cell they come from.
void ConePiece(const SplitMesh& m, const std::vector<std::vector<vtkIdType>>& faces, vtkIdType apex,
  double sign, std::vector<Tet>& tets)
{
  for (const auto& f : faces)
  {
    if (std::find(f.begin(), f.end(), apex) != f.end())
    {
      continue;
    }
    const size_t n = f.size();
    size_t first = 0;
    for (size_t k = 1; k < n; ++k)
    {
      first = m.Less(f[k], f[first]) ? k : first;
    }
    for (size_t k = 1; k + 1 < n; ++k)
    {
      Tet t = { apex, f[first], f[(first + k) % n], f[(first + k + 1) % n] };
      const double vol = m.Volume(t);
      if (vol == 0.0)
      {
        continue;
      }
      if ((vol > 0.0) != (sign > 0.0))
      {
        std::swap(t[2], t[3]);
      }
      tets.push_back(t);
    }
  }
}

/// Appends the tets of cell `v` cut by `plane` (the cell itself where the plane misses it).
void SplitTet(
  SplitMesh& m, const Tet& v, const AxisPlane& plane, double tolerance, std::vector<Tet>& tets)
{
  int s[4];
  bool below = false, above = false;
  for (int i = 0; i < 4; ++i)
  {
    const double d = m.X[v[i]][plane.Axis] - plane.Value;
    s[i] = d < -tolerance ? -1 : (d > tolerance ? 1 : 0);
    below = below || s[i] < 0;
    above = above || s[i] > 0;
  }
  const double volume = m.Volume(v);
  if (!below || !above || volume == 0.0)
  {
    tets.push_back(v);
    return;
  }
  vtkIdType e[4][4];
  std::vector<vtkIdType> cut;
  for (int i = 0; i < 4; ++i)
  {
    if (s[i] == 0)
    {
      cut.push_back(v[i]);
    }
    for (int j = 0; j < 4; ++j)
    {
      e[i][j] = -1;
      if (j < i && s[i] * s[j] < 0)
      {
        e[i][j] = e[j][i] = m.EdgePoint(v[j], v[i], plane);
        cut.push_back(e[i][j]);
      }
    }
  }
  OrderOnPlane(m, plane.Axis, cut);
  for (int side : { -1, 1 })
  {
    // The piece's faces: each cell face clipped to this side (Sutherland-Hodgman), and the
    // cut polygon; its smallest point is the apex.
    std::vector<std::vector<vtkIdType>> faces;
    vtkIdType apex = cut[0];
    for (int k = 0; k < 4; ++k)
    {
      const int f[3] = { (k + 1) % 4, (k + 2) % 4, (k + 3) % 4 };
      std::vector<vtkIdType> poly;
      for (int c = 0; c < 3; ++c)
      {
        const int p = f[c], q = f[(c + 1) % 3];
        if (s[p] * side >= 0)
        {
          poly.push_back(v[p]);
        }
        if (e[p][q] >= 0)
        {
          poly.push_back(e[p][q]);
        }
      }
      if (poly.size() >= 3)
      {
        for (vtkIdType id : poly)
        {
          apex = m.Less(id, apex) ? id : apex;
        }
        faces.push_back(std::move(poly));
      }
    }
    if (cut.size() >= 3)
    {
      faces.push_back(cut);
    }
    ConePiece(m, faces, apex, volume, tets);
  }
}
}

std::vector<AxisPlane> InnerPlanes(const std::vector<vtkBoundingBox>& boxes)
{
  vtkBoundingBox all;
  for (const auto& b : boxes)
  {
    all.AddBox(b);
  }
  std::vector<AxisPlane> planes;
  if (!all.IsValid())
  {
    return planes;
  }
  for (const auto& b : boxes)
  {
    if (!b.IsValid())
    {
      continue;
    }
    for (int axis = 0; axis < 3; ++axis)
    {
      for (double value : { b.GetMinPoint()[axis], b.GetMaxPoint()[axis] })
      {
        if (value > all.GetMinPoint()[axis] && value < all.GetMaxPoint()[axis])
        {
          planes.push_back(AxisPlane{ axis, value });
        }
      }
    }
  }
  auto key = [](const AxisPlane& p) { return std::make_pair(p.Axis, p.Value); };
  std::sort(planes.begin(), planes.end(),
    [&key](const AxisPlane& a, const AxisPlane& b) { return key(a) < key(b); });
  planes.erase(std::unique(planes.begin(), planes.end(),
                 [&key](const AxisPlane& a, const AxisPlane& b) { return key(a) == key(b); }),
    planes.end());
  return planes;
}

namespace
{
/// `out` from the split mesh: its points, tets, the input's point arrays interpolated and
/// its cell arrays copied from each tet's source cell.
void BuildOutput(const SplitMesh& m, vtkUnstructuredGrid* in, vtkUnstructuredGrid* out)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(m.X.size()));
  for (size_t i = 0; i < m.X.size(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), m.X[i].data());
  }
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(static_cast<vtkIdType>(m.Tets.size()), 4 * m.Tets.size());
  for (const Tet& t : m.Tets)
  {
    cells->InsertNextCell(4, t.data());
  }
  out->SetPoints(points);
  out->SetCells(VTK_TETRA, cells);

  vtkPointData* inPD = in->GetPointData();
  vtkPointData* outPD = out->GetPointData();
  outPD->InterpolateAllocate(inPD, static_cast<vtkIdType>(m.X.size()));
  for (vtkIdType i = 0; i < m.InputPoints; ++i)
  {
    outPD->CopyData(inPD, i, i);
  }
  vtkNew<vtkIdList> ids;
  std::vector<double> weights;
  for (size_t k = 0; k < m.NewPointWeights.size(); ++k)
  {
    const Combo& w = m.NewPointWeights[k];
    ids->SetNumberOfIds(static_cast<vtkIdType>(w.size()));
    weights.resize(w.size());
    for (size_t j = 0; j < w.size(); ++j)
    {
      ids->SetId(static_cast<vtkIdType>(j), w[j].first);
      weights[j] = w[j].second;
    }
    outPD->InterpolatePoint(inPD, m.InputPoints + static_cast<vtkIdType>(k), ids, weights.data());
  }
  vtkCellData* inCD = in->GetCellData();
  vtkCellData* outCD = out->GetCellData();
  outCD->CopyAllocate(inCD, static_cast<vtkIdType>(m.Tets.size()));
  for (size_t i = 0; i < m.Tets.size(); ++i)
  {
    outCD->CopyData(inCD, m.Source[i], static_cast<vtkIdType>(i));
  }
}
}

bool SplitByAxisPlanes(vtkUnstructuredGrid* in, const std::vector<AxisPlane>& planes,
  double tolerance, vtkUnstructuredGrid* out, std::string& why)
{
  out->Initialize();
  if (!in)
  {
    why = "no input grid";
    return false;
  }
  SplitMesh m;
  m.InputPoints = in->GetNumberOfPoints();
  m.X.resize(m.InputPoints);
  for (vtkIdType i = 0; i < m.InputPoints; ++i)
  {
    in->GetPoint(i, m.X[i].data());
  }
  const vtkIdType n = in->GetNumberOfCells();
  m.Tets.resize(n);
  m.Source.resize(n);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (in->GetCellType(c) != VTK_TETRA)
    {
      std::ostringstream s;
      s << "cell " << c << " is of type " << in->GetCellType(c)
        << ", not a tetrahedron (VTK_TETRA); tetrahedralize the mesh first";
      why = s.str();
      return false;
    }
    in->GetCellPoints(c, ids);
    m.Tets[c] = { ids->GetId(0), ids->GetId(1), ids->GetId(2), ids->GetId(3) };
    m.Source[c] = c;
  }
  for (const AxisPlane& plane : planes)
  {
    std::vector<Tet> tets;
    std::vector<vtkIdType> source;
    tets.reserve(m.Tets.size());
    source.reserve(m.Tets.size());
    for (size_t c = 0; c < m.Tets.size(); ++c)
    {
      SplitTet(m, m.Tets[c], plane, tolerance, tets);
      source.resize(tets.size(), m.Source[c]);
    }
    m.Tets.swap(tets);
    m.Source.swap(source);
  }
  BuildOutput(m, in, out);
  return true;
}
}
