// SPDX-License-Identifier: BSD-3-Clause
// tv::SplitByAxisPlanes on a tetrahedralized unit cube with jittered inner points, cut by
// planes that pass through some of its points and between others: the volume and the
// surface area are preserved, every new tet lies on one side of every plane, the split
// conforms (every inner face is shared by exactly two tets, every other face is on the
// cube's surface), a ray walked from tet to tet through shared faces covers the whole chord,
// linear point fields stay exact, and two halves of the mesh split separately (with their
// own point numbering, as on two processes) conform with each other.
#include "tvPlaneSplit.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace
{
using P3 = std::array<double, 3>;

constexpr double Tolerance = 1e-9; // of the split (absolute; the cube has side 1)
constexpr double Exact = 1e-12;    // rounding on sums and linear fields of order 1

double F(const P3& p)
{
  return 1.0 + 2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2];
}

P3 G(const P3& p)
{
  return { p[1] - p[2], 4.0 * p[0], -p[0] + p[1] + 2.0 * p[2] };
}

/// The unit cube as n^3 cubes of 6 tets each (Kuhn's split, conforming), the points inside
/// jittered by up to 0.08 of a cube; point arrays f (scalar) and g (vector), both linear,
/// and the cell array "cell" (the cell's id).
vtkSmartPointer<vtkUnstructuredGrid> Cube(int n)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.08 / n, 0.08 / n);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto id = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        P3 p = { double(i) / n, double(j) / n, double(k) / n };
        if (i > 0 && i < n && j > 0 && j < n && k > 0 && k < n)
        {
          for (double& x : p)
          {
            x += jitter(rng);
          }
        }
        points->InsertNextPoint(p.data());
      }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& perm : perms)
        {
          int c[3] = { i, j, k };
          vtkIdType tet[4];
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[perm[s]];
            tet[s + 1] = id(c[0], c[1], c[2]);
          }
          grid->InsertNextCell(VTK_TETRA, 4, tet);
        }
  vtkNew<vtkDoubleArray> f, g;
  f->SetName("f");
  g->SetName("g");
  g->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    P3 p;
    grid->GetPoint(i, p.data());
    f->InsertNextValue(F(p));
    g->InsertNextTuple(G(p).data());
  }
  grid->GetPointData()->AddArray(f);
  grid->GetPointData()->AddArray(g);
  vtkNew<vtkIntArray> cell;
  cell->SetName("cell");
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    cell->InsertNextValue(static_cast<int>(c));
  }
  grid->GetCellData()->AddArray(cell);
  return grid;
}

/// Through 0, 2 and 3 points of the 3x3x3 cube's grid (1/3 passes through boundary points,
/// which are not jittered), and between them.
std::vector<tv::AxisPlane> Planes()
{
  return { { 0, 1.0 / 3.0 }, { 1, 0.52 }, { 2, 0.61 }, { 0, 0.7 } };
}

std::array<P3, 4> TetPoints(vtkUnstructuredGrid* g, vtkIdType c)
{
  vtkNew<vtkIdList> ids;
  g->GetCellPoints(c, ids);
  std::array<P3, 4> x;
  for (int i = 0; i < 4; ++i)
  {
    g->GetPoint(ids->GetId(i), x[i].data());
  }
  return x;
}

P3 Sub(const P3& a, const P3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
P3 Cross(const P3& a, const P3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double Dot(const P3& a, const P3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double Volume(const std::array<P3, 4>& x)
{
  return Dot(Cross(Sub(x[1], x[0]), Sub(x[2], x[0])), Sub(x[3], x[0])) / 6.0;
}

vtkSmartPointer<vtkUnstructuredGrid> Split(vtkUnstructuredGrid* in)
{
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  std::string why;
  EXPECT_TRUE(tv::SplitByAxisPlanes(in, Planes(), Tolerance, out, why)) << why;
  return out;
}

/// The faces of a tet mesh, keyed by their sorted point positions (so that separately split
/// meshes can be compared), with the tets (and the local face: opposite vertex) using them.
using FaceKey = std::array<P3, 3>;
using FaceMap = std::map<FaceKey, std::vector<std::pair<vtkIdType, int>>>;
void AddFaces(vtkUnstructuredGrid* g, FaceMap& faces, vtkIdType offset = 0)
{
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    const auto x = TetPoints(g, c);
    for (int k = 0; k < 4; ++k)
    {
      FaceKey key = { x[(k + 1) % 4], x[(k + 2) % 4], x[(k + 3) % 4] };
      std::sort(key.begin(), key.end());
      faces[key].emplace_back(c + offset, k);
    }
  }
}

bool OnCubeSurface(const FaceKey& f)
{
  for (int axis = 0; axis < 3; ++axis)
  {
    for (double side : { 0.0, 1.0 })
    {
      bool all = true;
      for (const P3& p : f)
      {
        all = all && std::abs(p[axis] - side) <= Exact;
      }
      if (all)
      {
        return true;
      }
    }
  }
  return false;
}

/// Checks that every face is used once (then on the cube's surface) or twice; returns the
/// number of shared faces and the surface's area.
void CheckConforming(const FaceMap& faces, size_t& shared, double& area)
{
  shared = 0;
  area = 0.0;
  size_t bad = 0;
  for (const auto& f : faces)
  {
    if (f.second.size() == 2)
    {
      ++shared;
    }
    else if (f.second.size() == 1 && OnCubeSurface(f.first))
    {
      area += 0.5 *
        std::sqrt(Dot(Cross(Sub(f.first[1], f.first[0]), Sub(f.first[2], f.first[0])),
          Cross(Sub(f.first[1], f.first[0]), Sub(f.first[2], f.first[0]))));
    }
    else
    {
      ++bad;
    }
  }
  EXPECT_EQ(bad, 0u) << "faces used by neither one tet on the surface nor two tets";
}
}

TEST(PlaneSplit, InnerPlanesOfKdTreeLeaves)
{
  // Root cut at x = 0.5, the halves cut at y = 0.3 and y = 0.6.
  const std::vector<vtkBoundingBox> boxes = { vtkBoundingBox(0, 0.5, 0, 0.3, 0, 1),
    vtkBoundingBox(0, 0.5, 0.3, 1, 0, 1), vtkBoundingBox(0.5, 1, 0, 0.6, 0, 1),
    vtkBoundingBox(0.5, 1, 0.6, 1, 0, 1) };
  const auto planes = tv::InnerPlanes(boxes);
  ASSERT_EQ(planes.size(), 3u);
  EXPECT_EQ(planes[0].Axis, 0);
  EXPECT_EQ(planes[0].Value, 0.5);
  EXPECT_EQ(planes[1].Axis, 1);
  EXPECT_EQ(planes[1].Value, 0.3);
  EXPECT_EQ(planes[2].Axis, 1);
  EXPECT_EQ(planes[2].Value, 0.6);
  EXPECT_TRUE(tv::InnerPlanes({ vtkBoundingBox(0, 1, 0, 1, 0, 1) }).empty());
}

TEST(PlaneSplit, VolumeSidesAndFields)
{
  auto in = Cube(3);
  auto out = Split(in);
  ASSERT_GT(out->GetNumberOfCells(), in->GetNumberOfCells());
  std::cout << "cells " << in->GetNumberOfCells() << " -> " << out->GetNumberOfCells() << "\n";
  double volume = 0.0;
  auto* source = vtkIntArray::SafeDownCast(out->GetCellData()->GetArray("cell"));
  ASSERT_NE(source, nullptr);
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    const auto x = TetPoints(out, c);
    const auto s = TetPoints(in, source->GetValue(c));
    const double v = Volume(x);
    EXPECT_GT(v * Volume(s), 0.0) << "tet " << c << " lost its source cell's orientation";
    volume += std::abs(v);
    for (const auto& plane : Planes())
    {
      double lo = 1e300, hi = -1e300;
      for (const P3& p : x)
      {
        lo = std::min(lo, p[plane.Axis] - plane.Value);
        hi = std::max(hi, p[plane.Axis] - plane.Value);
      }
      EXPECT_TRUE(lo >= -Tolerance || hi <= Tolerance)
        << "tet " << c << " crosses plane " << plane.Axis << " = " << plane.Value;
    }
    // Its source cell contains it: the centroid's barycentric coordinates there.
    P3 m = { 0.0, 0.0, 0.0 };
    for (const P3& p : x)
      for (int i = 0; i < 3; ++i)
        m[i] += 0.25 * p[i];
    for (int k = 0; k < 4; ++k)
    {
      auto y = s;
      y[k] = m;
      EXPECT_GE(Volume(y) / Volume(s), -Exact) << "tet " << c << " outside its source cell";
    }
  }
  EXPECT_NEAR(volume, 1.0, Exact);
  auto* f = out->GetPointData()->GetArray("f");
  auto* g = out->GetPointData()->GetArray("g");
  ASSERT_TRUE(f && g && g->GetNumberOfComponents() == 3);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    P3 p;
    out->GetPoint(i, p.data());
    EXPECT_NEAR(f->GetComponent(i, 0), F(p), Exact) << "point " << i;
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_NEAR(g->GetComponent(i, j), G(p)[j], Exact) << "point " << i;
    }
  }
}

TEST(PlaneSplit, Conforming)
{
  auto out = Split(Cube(3));
  FaceMap faces;
  AddFaces(out, faces);
  size_t shared = 0;
  double area = 0.0;
  CheckConforming(faces, shared, area);
  EXPECT_GT(shared, 0u);
  EXPECT_NEAR(area, 6.0, Exact);
}

namespace
{
/// Parameter of the ray o + t d leaving tet x, and the face (opposite vertex) it leaves by.
double Exit(const std::array<P3, 4>& x, const P3& o, const P3& d, int& face)
{
  double best = 1e300;
  face = -1;
  for (int k = 0; k < 4; ++k)
  {
    const P3& a = x[(k + 1) % 4];
    P3 n = Cross(Sub(x[(k + 2) % 4], a), Sub(x[(k + 3) % 4], a));
    if (Dot(n, Sub(x[k], a)) > 0.0)
    {
      n = { -n[0], -n[1], -n[2] }; // outward
    }
    const double den = Dot(n, d);
    if (den > 0.0)
    {
      const double t = Dot(n, Sub(a, o)) / den;
      if (t < best)
      {
        best = t;
        face = k;
      }
    }
  }
  return best;
}

double Entry(const std::array<P3, 4>& x, const P3& o, const P3& d)
{
  double best = -1e300;
  for (int k = 0; k < 4; ++k)
  {
    const P3& a = x[(k + 1) % 4];
    P3 n = Cross(Sub(x[(k + 2) % 4], a), Sub(x[(k + 3) % 4], a));
    if (Dot(n, Sub(x[k], a)) > 0.0)
    {
      n = { -n[0], -n[1], -n[2] };
    }
    const double den = Dot(n, d);
    if (den < 0.0)
    {
      best = std::max(best, Dot(n, Sub(a, o)) / den);
    }
  }
  return best;
}
}

TEST(PlaneSplit, RayWalkCoversTheChord)
{
  auto out = Split(Cube(3));
  FaceMap faces;
  AddFaces(out, faces);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int ray = 0; ray < 60; ++ray)
  {
    // From a point outside towards a point inside the cube.
    const P3 target = { 0.1 + 0.8 * u(rng), 0.1 + 0.8 * u(rng), 0.1 + 0.8 * u(rng) };
    P3 d = { u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5 };
    const double len = std::sqrt(Dot(d, d));
    d = { d[0] / len, d[1] / len, d[2] / len };
    const P3 o = { target[0] - 3 * d[0], target[1] - 3 * d[1], target[2] - 3 * d[2] };
    double t0 = -1e300, t1 = 1e300; // the chord, by slabs
    for (int i = 0; i < 3; ++i)
    {
      const double a = (0.0 - o[i]) / d[i], b = (1.0 - o[i]) / d[i];
      t0 = std::max(t0, std::min(a, b));
      t1 = std::min(t1, std::max(a, b));
    }
    // The first tet along the ray.
    vtkIdType cell = -1;
    double first = 1e300;
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      const auto x = TetPoints(out, c);
      int face;
      const double a = Entry(x, o, d), b = Exit(x, o, d, face);
      if (b > a + Exact && a < first)
      {
        first = a;
        cell = c;
      }
    }
    ASSERT_GE(cell, 0);
    EXPECT_NEAR(first, t0, Exact);
    double t = first, walked = 0.0;
    for (int steps = 0; cell >= 0 && steps < 10000; ++steps)
    {
      const auto x = TetPoints(out, cell);
      int face;
      const double exit = Exit(x, o, d, face);
      walked += exit - t;
      t = exit;
      FaceKey key = { x[(face + 1) % 4], x[(face + 2) % 4], x[(face + 3) % 4] };
      std::sort(key.begin(), key.end());
      const auto& users = faces.at(key);
      vtkIdType next = -1;
      for (const auto& user : users)
      {
        next = user.first != cell ? user.first : next;
      }
      cell = next;
    }
    EXPECT_NEAR(walked, t1 - t0, 1e-9) << "ray " << ray << " stopped inside the cube";
  }
}

TEST(PlaneSplit, SeparatePiecesConform)
{
  // The cells dealt into two pieces in runs of 7, each piece with its own points numbered
  // backwards, split separately as two processes would.
  auto whole = Cube(3);
  FaceMap faces;
  vtkIdType offset = 0;
  for (int piece = 0; piece < 2; ++piece)
  {
    auto part = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkPoints> points;
    const vtkIdType n = whole->GetNumberOfPoints();
    for (vtkIdType i = n - 1; i >= 0; --i)
    {
      points->InsertNextPoint(whole->GetPoint(i));
    }
    part->SetPoints(points);
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < whole->GetNumberOfCells(); ++c)
    {
      if ((c / 7) % 2 == piece)
      {
        whole->GetCellPoints(c, ids);
        vtkIdType tet[4];
        for (int k = 0; k < 4; ++k)
        {
          tet[k] = n - 1 - ids->GetId(k);
        }
        part->InsertNextCell(VTK_TETRA, 4, tet);
      }
    }
    auto out = Split(part);
    AddFaces(out, faces, offset);
    offset += out->GetNumberOfCells();
  }
  size_t shared = 0;
  double area = 0.0;
  CheckConforming(faces, shared, area);
  EXPECT_GT(shared, 0u);
  EXPECT_NEAR(area, 6.0, Exact);
}

TEST(PlaneSplit, EmptyAndOtherCells)
{
  vtkNew<vtkUnstructuredGrid> empty, out;
  std::string why;
  EXPECT_TRUE(tv::SplitByAxisPlanes(empty, Planes(), Tolerance, out, why));
  EXPECT_EQ(out->GetNumberOfCells(), 0);

  auto grid = Cube(1);
  const vtkIdType hex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
  grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  EXPECT_FALSE(tv::SplitByAxisPlanes(grid, Planes(), Tolerance, out, why));
  EXPECT_NE(why.find("cell 6 "), std::string::npos) << why;
  EXPECT_EQ(out->GetNumberOfCells(), 0);
}
