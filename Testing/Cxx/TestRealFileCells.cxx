// SPDX-License-Identifier: BSD-3-Clause
// The cells real files contain, through vtkTetraMesh::Build: VTK_POLYHEDRON cells (OpenFOAM's
// undecomposed cells), quadratic and Lagrange cells (FEA codes), 2D cells mixed into a 3D mesh,
// and bad face streams. For each kind: the report and the warning name what was converted or
// dropped, the tets' volume is the cells' volume, the reference image and vtkTetraVolumeMapper's
// image are not empty, and the reference image equals that of the same geometry given as plain
// linear cells (the scalar is affine, so any tetrahedralization of it is the same field).
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"
#include "tvMeshTestUtils.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace
{
using P3 = std::array<double, 3>;
using Faces = std::vector<std::vector<vtkIdType>>;

// Reference against reference of another tetrahedralization of the same affine field: the
// exact integral differs only by rounding (measured rmse up to about 1e-7).
constexpr double SameFieldRMSE = 1e-5;
constexpr double SameFieldMaxAbs = 1e-4;
// vtkTetraVolumeMapper (ray casting, exact integration) against the reference; the mapper's
// own tests measure 2e-7 to 6e-7 on llvmpipe.
constexpr double MapperRMSE = 2e-5;

std::string Text(const std::vector<std::string>& messages)
{
  std::string s;
  for (const auto& m : messages)
  {
    s += m + "\n";
  }
  return s;
}

/// An affine map of the reference cell (not axis-aligned, det 1.5), so no face is in a view's
/// plane by accident.
P3 Map(const P3& r)
{
  return { 1.2 * r[0] + 0.3 * r[1] + 0.1 * r[2] + 0.2, -0.2 * r[0] + 1.1 * r[1] + 0.2 * r[2] - 0.1,
    0.1 * r[0] - 0.1 * r[1] + 1.1 * r[2] + 0.05 };
}
double MapDet()
{
  const double a[3][3] = { { 1.2, 0.3, 0.1 }, { -0.2, 1.1, 0.2 }, { 0.1, -0.1, 1.1 } };
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
    a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
    a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

/// Points Map(ref) with the point scalar "s" affine in x, and a cell array "cell" added per cell.
vtkSmartPointer<vtkUnstructuredGrid> Grid(const std::vector<P3>& ref)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (const P3& r : ref)
  {
    const P3 x = Map(r);
    pts->InsertNextPoint(x.data());
    s->InsertNextValue(1.0 + 0.8 * x[0] + 0.5 * x[1] - 0.6 * x[2]);
  }
  g->SetPoints(pts);
  g->GetPointData()->SetScalars(s);
  vtkNew<vtkIntArray> cell;
  cell->SetName("cell");
  g->GetCellData()->AddArray(cell);
  return g;
}

vtkIdType Add(vtkUnstructuredGrid* g, int type, const std::vector<vtkIdType>& ids)
{
  const vtkIdType c = g->InsertNextCell(type, static_cast<vtkIdType>(ids.size()), ids.data());
  vtkIntArray::SafeDownCast(g->GetCellData()->GetArray("cell"))->InsertNextValue(int(7 + c));
  return c;
}

/// A VTK_POLYHEDRON from its faces; its point ids are those of the faces that are in range (so
/// that a face stream with a bad id can be stored at all).
vtkIdType AddPolyhedron(vtkUnstructuredGrid* g, const Faces& faces)
{
  std::vector<vtkIdType> stream, ids;
  for (const auto& f : faces)
  {
    stream.push_back(static_cast<vtkIdType>(f.size()));
    for (vtkIdType id : f)
    {
      stream.push_back(id);
      if (id >= 0 && id < g->GetNumberOfPoints() &&
        std::find(ids.begin(), ids.end(), id) == ids.end())
      {
        ids.push_back(id);
      }
    }
  }
  const vtkIdType c = g->InsertNextCell(VTK_POLYHEDRON, static_cast<vtkIdType>(ids.size()),
    ids.data(), static_cast<vtkIdType>(faces.size()), stream.data());
  vtkIntArray::SafeDownCast(g->GetCellData()->GetArray("cell"))->InsertNextValue(int(7 + c));
  return c;
}

// Reference cells: corners of the unit cube (VTK_HEXAHEDRON order), the unit tet, a wedge.
const std::vector<P3> Cube = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
  { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
const Faces CubeFaces = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
  { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
const std::vector<P3> Tet = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
// VTK_WEDGE: the base (0, 1, 2) wound with its normal away from (3, 4, 5).
const std::vector<P3> Wedge = { { 0, 0, 0 }, { 0, 1, 0 }, { 1, 0, 0 }, { 0, 0, 1 }, { 0, 1, 1 },
  { 1, 0, 1 } };
const Faces WedgeFaces = { { 0, 1, 2 }, { 3, 5, 4 }, { 0, 2, 5, 3 }, { 2, 1, 4, 5 },
  { 1, 0, 3, 4 } };

P3 Mid(const std::vector<P3>& p, std::initializer_list<int> ids)
{
  P3 m = { 0, 0, 0 };
  for (int i : ids)
  {
    for (int k = 0; k < 3; ++k)
    {
      m[k] += p[i][k] / ids.size();
    }
  }
  return m;
}

/// The corners plus the mid-edge points (and, for Lagrange cells, face and body centres) in
/// VTK's order for each higher-order type; straight-sided, so the cell is its linear one.
std::vector<P3> HigherOrderPoints(int type)
{
  static const int tetEdges[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
  static const int wedgeEdges[9][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 3, 4 }, { 4, 5 }, { 5, 3 },
    { 0, 3 }, { 1, 4 }, { 2, 5 } };
  std::vector<P3> p;
  switch (type)
  {
    case VTK_QUADRATIC_TETRA:
    case VTK_LAGRANGE_TETRAHEDRON:
      p = Tet;
      for (auto& e : tetEdges)
        p.push_back(Mid(Tet, { e[0], e[1] }));
      return p;
    case VTK_QUADRATIC_HEXAHEDRON:
    case VTK_TRIQUADRATIC_HEXAHEDRON:
    case VTK_LAGRANGE_HEXAHEDRON:
    {
      p = Cube;
      // Edges (0,1) (1,2) (2,3) (3,0) of the bottom, then the top, then the verticals (0,4)
      // (1,5) (2,6) (3,7), for the quadratic and the Lagrange hexahedra alike.
      static const int quadEdges[12][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 4, 5 },
        { 5, 6 }, { 6, 7 }, { 7, 4 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };
      for (int e = 0; e < 12; ++e)
      {
        p.push_back(Mid(Cube, { quadEdges[e][0], quadEdges[e][1] }));
      }
      if (type == VTK_QUADRATIC_HEXAHEDRON)
        return p;
      // Face centres x-, x+, y-, y+, z-, z+, then the body centre.
      for (auto f : { std::initializer_list<int>{ 0, 3, 7, 4 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 },
             { 3, 2, 6, 7 }, { 0, 1, 2, 3 }, { 4, 5, 6, 7 } })
        p.push_back(Mid(Cube, f));
      p.push_back({ 0.5, 0.5, 0.5 });
      return p;
    }
    case VTK_QUADRATIC_WEDGE:
    case VTK_LAGRANGE_WEDGE:
    {
      // vtkLagrangeWedge's base (0, 1, 2) is wound towards (3, 4, 5), the opposite of VTK_WEDGE.
      std::vector<P3> w = Wedge;
      if (type == VTK_LAGRANGE_WEDGE)
      {
        std::swap(w[1], w[2]);
        std::swap(w[4], w[5]);
      }
      p = w;
      for (auto& e : wedgeEdges)
        p.push_back(Mid(w, { e[0], e[1] }));
      if (type == VTK_LAGRANGE_WEDGE)
      {
        for (auto f : { std::initializer_list<int>{ 0, 1, 4, 3 }, { 1, 2, 5, 4 }, { 2, 0, 3, 5 } })
          p.push_back(Mid(w, f));
      }
      return p;
    }
  }
  return p;
}

/// Point ids 0 .. n-1.
std::vector<vtkIdType> Iota(size_t n)
{
  std::vector<vtkIdType> ids(n);
  for (size_t i = 0; i < n; ++i)
    ids[i] = static_cast<vtkIdType>(i);
  return ids;
}

vtkSmartPointer<vtkVolumeProperty> Property(double lo, double hi)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(lo, 0.1, 0.3, 1.0);
  ctf->AddRGBPoint(0.5 * (lo + hi), 0.2, 1.0, 0.3);
  ctf->AddRGBPoint(hi, 1.0, 0.4, 0.1);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(lo, 0.2);
  pwf->AddPoint(0.5 * (lo + hi), 0.9);
  pwf->AddPoint(hi, 0.4);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(0.8);
  return p;
}

/// A camera on the grid's bounds, off every axis.
void Frame(vtkUnstructuredGrid* g, vtkCamera* cam)
{
  double b[6];
  g->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double r = 0.5 *
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
  cam->SetFocalPoint(c);
  cam->SetPosition(c[0] + 2.1 * r, c[1] + 1.4 * r, c[2] + 2.6 * r);
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(30);
  cam->SetClippingRange(0.1 * r, 10 * r);
}

double LitFraction(const std::vector<float>& rgba)
{
  size_t lit = 0;
  for (size_t i = 0; i + 3 < rgba.size(); i += 4)
  {
    lit += (rgba[i] + rgba[i + 1] + rgba[i + 2]) > 0.01f ? 1 : 0;
  }
  return rgba.empty() ? 0.0 : double(lit) / (rgba.size() / 4);
}

using tvtest::MeshVolume;

struct Built
{
  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<tv::ErrorCapture> Messages;
  bool Ok = false;
  explicit Built(vtkUnstructuredGrid* g, const char* array = "s", bool cells = false)
  {
    this->Messages->Watch(this->Mesh);
    this->Mesh->SetScalarMode(
      cells ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    this->Mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
    this->Mesh->SetArrayName(array);
    this->Ok = this->Mesh->Build(g);
  }
  std::string Warnings() const { return Text(this->Messages->Warnings); }
  /// Whether a warning says `text` (a failure that shows the warnings when none does).
  ::testing::AssertionResult Warned(const std::string& text) const
  {
    if (this->Warnings().find(text) != std::string::npos)
    {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
      << "no warning says '" << text << "' in: " << this->Warnings();
  }
  std::string Errors() const { return Text(this->Messages->Errors); }
};

/// The reference image of `g` (whatever cells it has) from Frame(frameOf).
std::vector<float> ReferenceImage(
  vtkUnstructuredGrid* g, vtkUnstructuredGrid* frameOf, vtkVolumeProperty* p)
{
  vtkNew<vtkCamera> cam;
  Frame(frameOf, cam);
  return tvtest::Reference(g, "s", false, p, cam);
}

/// vtkTetraVolumeMapper's image of `g`, and the reference of the same camera.
void MapperImage(vtkUnstructuredGrid* g, vtkVolumeProperty* p, std::vector<float>& image,
  std::vector<float>& reference)
{
  vtkNew<vtkTetraVolumeMapper> m;
  m->SetInputData(g);
  m->SetScalarModeToUsePointFieldData();
  m->SelectScalarArray("s");
  m->CaptureFloatImageOn();
  tvtest::Viewer v(m, p);
  Frame(g, v.Renderer->GetActiveCamera());
  v.Window->Render();
  image = tvtest::Capture(m);
  reference = tvtest::Reference(g, "s", false, p, v.Renderer->GetActiveCamera());
  std::cout << "vtkTetraVolumeMapper drew with method " << m->GetLastMethod() << std::endl;
}

/// The whole check of one converted grid against the same geometry as linear cells.
void ExpectRenderedLike(
  vtkUnstructuredGrid* converted, vtkUnstructuredGrid* linear, const char* what)
{
  double range[2];
  converted->GetPointData()->GetScalars()->GetRange(range);
  auto p = Property(range[0], range[1]);
  std::vector<float> a = ReferenceImage(converted, linear, p);
  std::vector<float> b = ReferenceImage(linear, linear, p);
  ASSERT_EQ(a.size(), b.size());
  const double lit = LitFraction(a);
  EXPECT_GT(lit, 0.05) << what << ": the reference image of the converted cells is empty";
  auto r = vtkTetraImageMetrics::Compare(a.data(), b.data(), tvtest::Size * tvtest::Size);
  std::cout << what << ": lit " << lit << ", ";
  tvtest::Print("reference of converted vs linear cells", r);
  EXPECT_LT(r.RMSE, SameFieldRMSE) << what;
  EXPECT_LT(r.MaxAbs, SameFieldMaxAbs) << what;

  std::vector<float> img, ref;
  MapperImage(converted, p, img, ref);
  ASSERT_EQ(img.size(), ref.size()) << what << ": vtkTetraVolumeMapper gave no image";
  EXPECT_GT(LitFraction(img), 0.05) << what << ": vtkTetraVolumeMapper's image is empty";
  auto rm = vtkTetraImageMetrics::Compare(img.data(), ref.data(), tvtest::Size * tvtest::Size);
  tvtest::Print("  vtkTetraVolumeMapper vs reference", rm);
  EXPECT_LT(rm.RMSE, MapperRMSE) << what;
}

/// The same points with the given linear cells.
vtkSmartPointer<vtkUnstructuredGrid> Linear(
  const std::vector<P3>& ref, int type, const std::vector<std::vector<vtkIdType>>& cells)
{
  auto g = Grid(ref);
  for (const auto& c : cells)
  {
    Add(g, type, c);
  }
  return g;
}
} // namespace

TEST(RealFileCells, PolyhedraAreSplitFromTheirFaceStreams)
{
  struct Case
  {
    const char* Name;
    std::vector<P3> Points;
    Faces F;
    double RefVolume; // of the reference cell, before Map
    int LinearType;   // the same cell as a linear one (-1: none)
    std::vector<std::vector<vtkIdType>> LinearCells;
  };
  std::vector<Case> cases;
  cases.push_back({ "hexahedron", Cube, CubeFaces, 1.0, VTK_HEXAHEDRON, { Iota(8) } });
  cases.push_back({ "prism", Wedge, WedgeFaces, 0.5, VTK_WEDGE, { Iota(6) } });
  {
    // A pentagonal prism (7 faces, two of them pentagons).
    Case c{ "pentagonal prism", {}, {}, 0.0, -1, {} };
    for (int z = 0; z < 2; ++z)
      for (int k = 0; k < 5; ++k)
        c.Points.push_back({ 0.5 + 0.5 * std::cos(2 * M_PI * k / 5),
          0.5 + 0.5 * std::sin(2 * M_PI * k / 5), double(z) });
    c.F = { { 4, 3, 2, 1, 0 }, { 5, 6, 7, 8, 9 } };
    for (int k = 0; k < 5; ++k)
      c.F.push_back({ k, (k + 1) % 5, (k + 1) % 5 + 5, k + 5 });
    c.RefVolume = 2.5 * 0.25 * std::sin(2 * M_PI / 5);
    // As linear cells: three tets' worth of wedges fanned from point 0.
    c.LinearType = VTK_WEDGE;
    c.LinearCells = { { 0, 2, 1, 5, 7, 6 }, { 0, 3, 2, 5, 8, 7 }, { 0, 4, 3, 5, 9, 8 } };
    cases.push_back(c);
  }
  // Non-convex: an L-shaped prism (volume 3), which VTK 9.2's own split (the convex hull of the
  // points, 3.5) gets wrong. Its L faces are cut by ear clipping; the mean of its points is on
  // the reflex edge, so the apex is its centroid (a new point). Twice, numbered from two
  // corners, so the faces are cut differently.
  const std::vector<std::array<double, 2>> L = { { 0, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 }, { 1, 2 },
    { 0, 2 } };
  for (int start : { 0, 1 })
  {
    Case c{ start == 0 ? "L prism" : "L prism numbered from (2, 0)", {}, {}, 3.0, VTK_HEXAHEDRON,
      {} };
    for (int z = 0; z < 2; ++z)
      for (int k = 0; k < 6; ++k)
        c.Points.push_back({ L[(k + start) % 6][0], L[(k + start) % 6][1], double(z) });
    c.F = { { 5, 4, 3, 2, 1, 0 }, { 6, 7, 8, 9, 10, 11 } };
    for (int k = 0; k < 6; ++k)
      c.F.push_back({ k, (k + 1) % 6, (k + 1) % 6 + 6, k + 6 });
    // As linear cells: three hexahedra on a 3 x 3 x 2 grid of points (below).
    cases.push_back(c);
  }

  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    auto g = Grid(c.Points);
    AddPolyhedron(g, c.F);
    Built b(g);
    ASSERT_TRUE(b.Ok) << b.Errors();
    const auto& rep = b.Mesh->GetReport();
    EXPECT_EQ(rep.NonTetraCells, 1);
    EXPECT_EQ(rep.FirstNonTetraCell, 0);
    EXPECT_EQ(rep.BadPolyhedra, 0);
    EXPECT_EQ(rep.ConvertedCellKinds, "1 vtkPolyhedron");
    EXPECT_TRUE(b.Warned("1 non-tetrahedral 3D cells (first: cell 0) were split into "
                         "tetrahedra: 1 vtkPolyhedron."));
    EXPECT_EQ(rep.InvertedTets, 0);
    EXPECT_EQ(rep.NonManifoldFaces, 0);
    const double expected = c.RefVolume * MapDet();
    EXPECT_NEAR(MeshVolume(b.Mesh), expected, 1e-12 * expected);
    std::cout << c.Name << ": " << b.Mesh->GetNumberOfTets() << " tets, volume "
              << MeshVolume(b.Mesh) << " (expected " << expected << "), "
              << b.Mesh->GetNumberOfPoints() - g->GetNumberOfPoints() << " point added"
              << std::endl;
    // A convex cell is a fan from its first point; the L needs its centroid.
    EXPECT_EQ(b.Mesh->GetNumberOfPoints(), g->GetNumberOfPoints() + (c.RefVolume == 3.0 ? 1 : 0));

    // The cell's data on every tet; point data on an added apex interpolated (exactly, for
    // this affine field).
    Built cells(g, "cell", true);
    ASSERT_TRUE(cells.Ok) << cells.Errors();
    for (vtkIdType t = 0; t < cells.Mesh->GetNumberOfTets(); ++t)
    {
      EXPECT_EQ(cells.Mesh->GetScalars()[t], 7.0);
    }
    for (vtkIdType p = 0; p < b.Mesh->GetNumberOfPoints(); ++p)
    {
      const double* x = b.Mesh->GetPoints() + 3 * p;
      EXPECT_NEAR(b.Mesh->GetScalars()[p], 1.0 + 0.8 * x[0] + 0.5 * x[1] - 0.6 * x[2], 1e-12);
    }

    vtkSmartPointer<vtkUnstructuredGrid> linear;
    if (c.LinearType >= 0 && !c.LinearCells.empty())
    {
      linear = Linear(c.Points, c.LinearType, c.LinearCells);
    }
    else if (c.RefVolume == 3.0)
    {
      // The L as three unit cubes (points of the 3 x 3 grid that the L covers).
      std::vector<P3> pts;
      for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
          for (int x = 0; x < 3; ++x)
            pts.push_back({ double(x), double(y), double(z) });
      auto id = [](int x, int y, int z) { return vtkIdType(x + 3 * y + 9 * z); };
      std::vector<std::vector<vtkIdType>> hexes;
      for (auto q : { std::array<int, 2>{ 0, 0 }, { 1, 0 }, { 0, 1 } })
      {
        const int x = q[0], y = q[1];
        hexes.push_back({ id(x, y, 0), id(x + 1, y, 0), id(x + 1, y + 1, 0), id(x, y + 1, 0),
          id(x, y, 1), id(x + 1, y, 1), id(x + 1, y + 1, 1), id(x, y + 1, 1) });
      }
      linear = Linear(pts, VTK_HEXAHEDRON, hexes);
    }
    if (linear)
    {
      ExpectRenderedLike(g, linear, c.Name);
    }
    else
    {
      ADD_FAILURE() << "no linear counterpart";
    }
  }
}

TEST(RealFileCells, QuadraticAndLagrangeCellsAreSplit)
{
  struct Case
  {
    int Type;
    const char* Kind;
    double RefVolume;
    int LinearType;
  };
  const Case cases[] = { { VTK_QUADRATIC_TETRA, "vtkQuadraticTetra", 1.0 / 6.0, VTK_TETRA },
    { VTK_QUADRATIC_HEXAHEDRON, "vtkQuadraticHexahedron", 1.0, VTK_HEXAHEDRON },
    { VTK_TRIQUADRATIC_HEXAHEDRON, "vtkTriQuadraticHexahedron", 1.0, VTK_HEXAHEDRON },
    { VTK_QUADRATIC_WEDGE, "vtkQuadraticWedge", 0.5, VTK_WEDGE },
    { VTK_LAGRANGE_TETRAHEDRON, "vtkLagrangeTetra", 1.0 / 6.0, VTK_TETRA },
    { VTK_LAGRANGE_HEXAHEDRON, "vtkLagrangeHexahedron", 1.0, VTK_HEXAHEDRON },
    { VTK_LAGRANGE_WEDGE, "vtkLagrangeWedge", 0.5, VTK_WEDGE } };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Kind);
    const std::vector<P3> pts = HigherOrderPoints(c.Type);
    auto g = Grid(pts);
    Add(g, c.Type, Iota(pts.size()));
    Built b(g);
    ASSERT_TRUE(b.Ok) << b.Errors();
    const auto& rep = b.Mesh->GetReport();
    EXPECT_EQ(rep.NonTetraCells, 1);
    EXPECT_EQ(rep.ConvertedCellKinds, std::string("1 ") + c.Kind);
    EXPECT_TRUE(b.Warned(std::string("were split into tetrahedra: 1 ") + c.Kind));
    EXPECT_EQ(rep.InvertedTets, 0);
    EXPECT_EQ(rep.NonManifoldFaces, 0);
    // Straight-sided (mid-edge and face nodes at their linear places): the split tiles the
    // linear cell.
    const double expected = c.RefVolume * MapDet();
    EXPECT_NEAR(MeshVolume(b.Mesh), expected, 1e-12 * expected);
    std::cout << c.Kind << ": " << b.Mesh->GetNumberOfTets() << " tets, volume "
              << MeshVolume(b.Mesh) << " (expected " << expected << ")" << std::endl;
    const size_t corners = c.LinearType == VTK_TETRA ? 4 : c.LinearType == VTK_WEDGE ? 6 : 8;
    auto linear =
      Linear(std::vector<P3>(pts.begin(), pts.begin() + corners), c.LinearType, { Iota(corners) });
    ExpectRenderedLike(g, linear, c.Kind);
  }
}

TEST(RealFileCells, TwoDimensionalCellsInASolidAreDroppedByName)
{
  // Two hexahedra side by side, with triangles and quads on their faces (a boundary patch, as
  // exporters write), a line and a vertex.
  std::vector<P3> pts;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x)
        pts.push_back({ double(x), double(y), double(z) });
  auto id = [](int x, int y, int z) { return vtkIdType(x + 3 * y + 6 * z); };
  auto hex = [&](int x)
  {
    return std::vector<vtkIdType>{ id(x, 0, 0), id(x + 1, 0, 0), id(x + 1, 1, 0), id(x, 1, 0),
      id(x, 0, 1), id(x + 1, 0, 1), id(x + 1, 1, 1), id(x, 1, 1) };
  };
  auto g = Grid(pts);
  Add(g, VTK_QUAD, { id(0, 0, 0), id(1, 0, 0), id(1, 0, 1), id(0, 0, 1) });
  Add(g, VTK_HEXAHEDRON, hex(0));
  Add(g, VTK_TRIANGLE, { id(1, 0, 0), id(2, 0, 0), id(2, 0, 1) });
  Add(g, VTK_TRIANGLE, { id(1, 0, 0), id(2, 0, 1), id(1, 0, 1) });
  Add(g, VTK_HEXAHEDRON, hex(1));
  Add(g, VTK_QUAD, { id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1) });
  Add(g, VTK_LINE, { id(0, 0, 0), id(2, 1, 1) });
  Add(g, VTK_VERTEX, { id(2, 1, 1) });
  Built b(g);
  ASSERT_TRUE(b.Ok) << b.Errors();
  const auto& rep = b.Mesh->GetReport();
  EXPECT_EQ(rep.NonTetraCells, 2);
  EXPECT_EQ(rep.FirstNonTetraCell, 1);
  EXPECT_EQ(rep.DroppedLowerDimCells, 6);
  EXPECT_EQ(rep.FirstDroppedCell, 0);
  EXPECT_EQ(rep.DroppedCellKinds, "1 vtkVertex, 1 vtkLine, 2 vtkTriangle, 2 vtkQuad");
  EXPECT_TRUE(b.Warned("6 cells of dimension < 3 were dropped (first: cell 0); they have "
                       "no volume: 1 vtkVertex, 1 vtkLine, 2 vtkTriangle, 2 vtkQuad."));
  EXPECT_NEAR(MeshVolume(b.Mesh), 2.0 * MapDet(), 1e-12);
  auto linear = Linear(pts, VTK_HEXAHEDRON, { hex(0), hex(1) });
  ExpectRenderedLike(g, linear, "hexahedra with 2D cells");
}

TEST(RealFileCells, BadFaceStreamsAreDroppedNamingTheCell)
{
  // Cell 0: a good tet. Cell 1: a cube whose face stream refers to point 99. Cell 2: a cube
  // with a face missing (open). Cell 3: a cube with one face wound the wrong way. Cell 4: a
  // U-shaped prism, star-shaped from no point (its tets would overlap). Cell 5: a good cube.
  std::vector<P3> pts = Cube;
  const std::vector<std::array<double, 2>> U = { { 0, 0 }, { 3, 0 }, { 3, 2 }, { 2, 2 }, { 2, 1 },
    { 1, 1 }, { 1, 2 }, { 0, 2 } };
  for (int z = 0; z < 2; ++z)
    for (const auto& u : U)
      pts.push_back({ 2.0 + u[0], u[1], double(z) });
  auto g = Grid(pts);
  Add(g, VTK_TETRA, { 0, 1, 3, 4 });
  Faces bad = CubeFaces;
  bad[2][1] = 99;
  AddPolyhedron(g, bad);
  Faces open(CubeFaces.begin(), CubeFaces.end() - 1);
  AddPolyhedron(g, open);
  Faces flipped = CubeFaces;
  std::reverse(flipped[3].begin(), flipped[3].end());
  AddPolyhedron(g, flipped);
  Faces u = { { 15, 14, 13, 12, 11, 10, 9, 8 }, { 16, 17, 18, 19, 20, 21, 22, 23 } };
  for (int k = 0; k < 8; ++k)
    u.push_back({ 8 + k, 8 + (k + 1) % 8, 16 + (k + 1) % 8, 16 + k });
  AddPolyhedron(g, u);
  AddPolyhedron(g, CubeFaces);

  Built b(g);
  ASSERT_TRUE(b.Ok) << b.Errors();
  const auto& rep = b.Mesh->GetReport();
  EXPECT_EQ(rep.BadPolyhedra, 4);
  EXPECT_EQ(rep.FirstBadPolyhedron, 1);
  EXPECT_EQ(rep.NonTetraCells, 1); // the good cube
  EXPECT_TRUE(b.Warned("4 VTK_POLYHEDRON cells were dropped (first: cell 1: face 2 "
                       "refers to point 99, outside [0, 24))"));
  EXPECT_NEAR(MeshVolume(b.Mesh), (1.0 + 1.0 / 6.0) * MapDet(), 1e-12);

  // Each reason on its own.
  const std::pair<Faces, std::string> one[] = { { open, "the polyhedron is open" },
    { flipped, "the faces are not consistently oriented" }, { u, "it is not star-shaped" },
    { Faces(CubeFaces.begin(), CubeFaces.begin() + 3), "at least 4" } };
  for (const auto& o : one)
  {
    auto h = Grid(pts);
    Add(h, VTK_TETRA, { 0, 1, 3, 4 });
    AddPolyhedron(h, o.first);
    Built bo(h);
    ASSERT_TRUE(bo.Ok) << bo.Errors();
    EXPECT_TRUE(bo.Warned("1 VTK_POLYHEDRON cells were dropped (first: cell 1: "));
    EXPECT_TRUE(bo.Warned(o.second));
  }

  // Nothing usable left: an error naming the cell, not a crash.
  auto h = Grid(pts);
  AddPolyhedron(h, bad);
  Built bo(h);
  EXPECT_FALSE(bo.Ok);
  EXPECT_NE(bo.Errors().find("1 VTK_POLYHEDRON cells dropped, first: cell 0: face 2 refers to "
                             "point 99"),
    std::string::npos)
    << bo.Errors();
}
