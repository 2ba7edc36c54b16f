// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraMesh::Build on mixed-cell and bad input: non-tet 3D cells are tetrahedralized (with a
// report), 2D cells dropped with a warning, the volume kept; bad ids, coordinates and arrays are
// errors that name what is wrong.
#include "tvErrorCapture.h"
#include "tvMeshTestUtils.h"
#include "tvScenes.h"
#include "vtkTetraMesh.h"
#include "vtkTetraXMLUnstructuredGridReader.h"

#include "vtkAbstractMapper.h"
#include "vtkCell.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkQuadraticTetra.h"
#include "vtkScalarsToColors.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
using tv::Text;

vtkSmartPointer<vtkUnstructuredGrid> ReadLegacy(const std::string& file)
{
  vtkNew<vtkUnstructuredGridReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  vtkSmartPointer<vtkUnstructuredGrid> g = r->GetOutput();
  return g;
}

vtkSmartPointer<vtkUnstructuredGrid> ReadXML(const std::string& file)
{
  vtkNew<vtkTetraXMLUnstructuredGridReader> r; // the file's appended data is raw
  r->SetFileName(file.c_str());
  r->Update();
  vtkSmartPointer<vtkUnstructuredGrid> g = r->GetOutput();
  return g;
}

/// Volume of a 3D cell by the divergence theorem over its (triangulated) faces, independent of
/// how the cell is cut into tets. Faces of VTK's cells are wound consistently.
double CellVolume(vtkCell* cell)
{
  double v = 0.0;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> pts;
  for (int f = 0; f < cell->GetNumberOfFaces(); ++f)
  {
    vtkCell* face = cell->GetFace(f);
    face->Triangulate(0, ids, pts);
    for (vtkIdType t = 0; t + 2 < pts->GetNumberOfPoints(); t += 3)
    {
      double a[3], b[3], c[3];
      pts->GetPoint(t, a);
      pts->GetPoint(t + 1, b);
      pts->GetPoint(t + 2, c);
      v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
             a[2] * (b[0] * c[1] - b[1] * c[0])) /
        6.0;
    }
  }
  return std::fabs(v);
}

/// Volume of a quadratic tet's isoparametric map: the integral of det J over the reference tet,
/// exact with Keast's degree-3 rule (det J has degree 3).
double QuadraticTetVolume(vtkCell* cell)
{
  static const double rule[5][4] = { { 0.25, 0.25, 0.25, -0.8 }, { 1 / 6., 1 / 6., 1 / 6., 0.45 },
    { 0.5, 1 / 6., 1 / 6., 0.45 }, { 1 / 6., 0.5, 1 / 6., 0.45 }, { 1 / 6., 1 / 6., 0.5, 0.45 } };
  double x[10][3];
  for (int k = 0; k < 10; ++k)
  {
    cell->GetPoints()->GetPoint(k, x[k]);
  }
  double v = 0.0;
  for (const auto& q : rule)
  {
    double derivs[30];
    vtkQuadraticTetra::InterpolationDerivs(q, derivs);
    double J[3][3] = {};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int k = 0; k < 10; ++k)
          J[a][b] += derivs[10 * a + k] * x[k][b];
    const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
      J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
      J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    v += q[3] * det / 6.0;
  }
  return v;
}

/// Volume of the 3D cells of a grid, and how many there are of each kind.
double SolidVolume(vtkUnstructuredGrid* g, vtkIdType& tets, vtkIdType& other3D, vtkIdType& lower)
{
  tets = other3D = lower = 0;
  double v = 0.0;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    vtkCell* cell = g->GetCell(c);
    if (cell->GetCellDimension() != 3)
    {
      ++lower;
      continue;
    }
    (g->GetCellType(c) == VTK_TETRA ? tets : other3D) += 1;
    v += CellVolume(cell);
  }
  return v;
}

using tvtest::MeshVolume;

/// Two tets sharing a face, and whatever the test adds.
vtkSmartPointer<vtkUnstructuredGrid> OneTet()
{
  return tvtest::CornerTets(true);
}

/// A geometry or topology fault put into the two tets (with point scalars "s" = 1), and the
/// error it must give.
struct BadInputCase
{
  const char* Name;
  void (*Corrupt)(vtkUnstructuredGrid* g);
  const char* Error;
};

class MixedCellsBadInput : public ::testing::TestWithParam<BadInputCase>
{
};
// An array `name` of n tuples, each `value`.
template <class Array>
vtkSmartPointer<Array> Filled(const char* name, vtkIdType n, double value)
{
  vtkNew<Array> a;
  a->SetName(name);
  a->SetNumberOfTuples(n);
  a->FillValue(static_cast<typename Array::ValueType>(value));
  return a.Get();
}
} // namespace

TEST(MixedCells, UGridExIsTetrahedralizedWithAReport)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = ReadLegacy(tv::DataFile("uGridEx/uGridEx.vtk"));
  ASSERT_EQ(g->GetNumberOfCells(), 12);
  vtkIdType tets, other3D, lower;
  const double volume = SolidVolume(g, tets, other3D, lower);
  ASSERT_EQ(tets, 2);
  ASSERT_EQ(other3D, 2); // two hexahedra
  ASSERT_EQ(lower, 8);   // polygon, strip, quad, triangles, lines, vertex
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(mesh);
  ASSERT_TRUE(mesh->Build(g)) << Text(m->Errors);
  const auto& rep = mesh->GetReport();
  EXPECT_EQ(rep.InputCells, 12);
  EXPECT_EQ(rep.NonTetraCells, 2);
  EXPECT_EQ(rep.FirstNonTetraCell, 0);
  EXPECT_EQ(rep.DroppedLowerDimCells, 8);
  EXPECT_EQ(rep.FirstDroppedCell, 4);
  EXPECT_NE(
    Text(m->Warnings).find("2 non-tetrahedral 3D cells (first: cell 0) were split into tetrahedra"),
    std::string::npos)
    << Text(m->Warnings);
  EXPECT_NE(Text(m->Warnings).find("8 cells of dimension < 3 were dropped (first: cell 4)"),
    std::string::npos)
    << Text(m->Warnings);
  EXPECT_GE(mesh->GetNumberOfTets(), 2 + 2 * 5);
  EXPECT_NEAR(MeshVolume(mesh), volume, 1e-12 * volume);
  // Only tets are left; the points used only by 2D cells are reported as unused.
  vtkUnstructuredGrid* tg = mesh->GetTetrahedralGrid();
  ASSERT_NE(tg, nullptr);
  for (vtkIdType c = 0; c < tg->GetNumberOfCells(); ++c)
  {
    ASSERT_EQ(tg->GetCellType(c), VTK_TETRA);
  }
  EXPECT_GT(rep.UnusedPoints, 0);
  // The point scalars are the file's.
  ASSERT_TRUE(mesh->HasPointScalars());
  ASSERT_EQ(mesh->GetNumberOfPoints(), g->GetNumberOfPoints());
  vtkDataArray* s = g->GetPointData()->GetScalars();
  for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
  {
    EXPECT_EQ(mesh->GetScalars()[p], s->GetComponent(p, 0));
  }
}

TEST(MixedCells, QuadraticTetIsSplitAndQuadraticTrianglesDropped)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = ReadXML(tv::DataFile("tetra_small/tetra.vtu"));
  ASSERT_EQ(g->GetNumberOfCells(), 3);
  ASSERT_EQ(g->GetCellType(0), VTK_QUADRATIC_TETRA);
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(mesh);
  ASSERT_TRUE(mesh->Build(g)) << Text(m->Errors);
  EXPECT_EQ(mesh->GetReport().NonTetraCells, 1);
  EXPECT_EQ(mesh->GetReport().DroppedLowerDimCells, 2);
  EXPECT_NE(Text(m->Warnings).find("were split into tetrahedra"), std::string::npos)
    << Text(m->Warnings);
  EXPECT_NE(Text(m->Warnings).find("were dropped"), std::string::npos) << Text(m->Warnings);
  // This tet is curved (a mid-edge node is 0.2 off its edge): the linear split approximates
  // the isoparametric volume, 0.1284, which the corner tet alone misses by 3.8 %.
  const double curved = QuadraticTetVolume(g->GetCell(0));
  EXPECT_NEAR(curved, 0.1284, 1e-6);
  EXPECT_NEAR(MeshVolume(mesh), curved, 0.02 * curved);

  // With its mid-edge nodes on the edges, the split tiles the straight tet (up to the rounding
  // of the new mid-edge points to the file's float coordinates).
  static const int edge[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
  vtkCell* cell = g->GetCell(0);
  for (int e = 0; e < 6; ++e)
  {
    double a[3], b[3];
    g->GetPoint(cell->GetPointId(edge[e][0]), a);
    g->GetPoint(cell->GetPointId(edge[e][1]), b);
    g->GetPoints()->SetPoint(
      cell->GetPointId(4 + e), 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]));
  }
  g->GetPoints()->Modified();
  g->Modified();
  ASSERT_TRUE(mesh->Build(g)) << Text(m->Errors);
  const double straight = CellVolume(g->GetCell(0));
  EXPECT_NEAR(QuadraticTetVolume(g->GetCell(0)), straight, 1e-8 * straight);
  EXPECT_NEAR(MeshVolume(mesh), straight, 1e-8 * straight);
}

TEST(MixedCells, PureTetFileBuildsWithoutNotes)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = ReadXML(tv::DataFile("tetra_small/Tetrahedron.vtu"));
  ASSERT_EQ(g->GetNumberOfCells(), 96);
  vtkIdType tets, other3D, lower;
  const double volume = SolidVolume(g, tets, other3D, lower);
  vtkNew<vtkTetraMesh> mesh;
  mesh->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName("Polynomial");
  vtkNew<tv::ErrorCapture> m;
  m->Watch(mesh);
  ASSERT_TRUE(mesh->Build(g)) << Text(m->Errors);
  EXPECT_EQ(mesh->GetNumberOfTets(), 96);
  EXPECT_EQ(mesh->GetReport().NonTetraCells, 0);
  EXPECT_EQ(mesh->GetReport().DroppedLowerDimCells, 0);
  EXPECT_EQ(mesh->GetReport().ScalarArray, "Polynomial");
  EXPECT_NEAR(MeshVolume(mesh), volume, 1e-12 * volume);
}

TEST_P(MixedCellsBadInput, IsAnErrorNamingWhatIsWrong)
{
  const BadInputCase& c = GetParam();
  vtkSmartPointer<vtkUnstructuredGrid> g = OneTet();
  c.Corrupt(g);
  g->GetPointData()->SetScalars(Filled<vtkDoubleArray>("s", g->GetNumberOfPoints(), 1.0));
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(mesh);
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_NE(Text(m->Errors).find(c.Error), std::string::npos) << Text(m->Errors);
  EXPECT_EQ(mesh->GetNumberOfTets(), 0);
}

INSTANTIATE_TEST_SUITE_P(Faults, MixedCellsBadInput,
  ::testing::Values(BadInputCase{ "OutOfRangePointIdNamesTheCell",
                      [](vtkUnstructuredGrid* g)
                      {
                        vtkIdType bad[4] = { 0, 1, 2, 99 };
                        g->InsertNextCell(VTK_TETRA, 4, bad);
                      },
                      "Cell 2 refers to point 99, outside [0, 5)" },
    BadInputCase{ "NaNCoordinateNamesThePoint",
      [](vtkUnstructuredGrid* g) { g->GetPoints()->SetPoint(3, 0.0, std::nan(""), 1.0); },
      "Point 3 has a non-finite coordinate" }),
  [](const ::testing::TestParamInfo<BadInputCase>& i) { return std::string(i.param.Name); });

TEST(MixedCells, MissingScalarsErrorNamesTheArraysThatExist)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = OneTet();
  // not the active scalars
  g->GetPointData()->AddArray(Filled<vtkDoubleArray>("temperature", 5, 300.0));
  g->GetCellData()->AddArray(Filled<vtkIntArray>("material", 2, 3));

  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(mesh);
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_NE(Text(m->Errors).find("No scalars to render"), std::string::npos) << Text(m->Errors);
  EXPECT_NE(Text(m->Errors).find("'temperature'"), std::string::npos) << Text(m->Errors);
  EXPECT_NE(Text(m->Errors).find("'material'"), std::string::npos) << Text(m->Errors);

  // A name that is not there: the error says so and lists the arrays.
  m->Errors.clear();
  mesh->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName("pressure");
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_NE(Text(m->Errors).find("No scalar array named 'pressure'"), std::string::npos)
    << Text(m->Errors);
  EXPECT_NE(Text(m->Errors).find("'temperature'"), std::string::npos) << Text(m->Errors);

  // The right name works, and categorical cell data is recognised as such.
  mesh->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_FIELD_DATA);
  mesh->SetArrayName("material");
  m->Errors.clear();
  EXPECT_TRUE(mesh->Build(g)) << Text(m->Errors);
  EXPECT_FALSE(mesh->HasPointScalars());
  EXPECT_TRUE(mesh->GetReport().IntegerCellScalars);
  EXPECT_EQ(mesh->GetScalars()[1], 3.0);

  // Empty input.
  vtkNew<vtkUnstructuredGrid> empty;
  m->Errors.clear();
  EXPECT_FALSE(mesh->Build(empty));
  EXPECT_NE(Text(m->Errors).find("Empty input"), std::string::npos) << Text(m->Errors);
}

TEST(MixedCells, VectorArrayIsReducedToItsMagnitudeOrAComponent)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = ReadLegacy(tv::DataFile("uGridEx/uGridEx.vtk"));
  vtkDataArray* v = g->GetPointData()->GetArray("vectors");
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(v->GetNumberOfComponents(), 3);
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(mesh);
  mesh->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName("vectors");
  ASSERT_TRUE(mesh->Build(g)) << Text(m->Errors); // magnitude by default
  for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
  {
    const double* x = v->GetTuple3(p);
    EXPECT_NEAR(mesh->GetScalars()[p], std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), 1e-12);
  }
  EXPECT_DOUBLE_EQ(mesh->GetScalars()[2], 2.0);            // (0, 2, 0)
  EXPECT_DOUBLE_EQ(mesh->GetScalars()[1], std::sqrt(2.0)); // (1, 1, 0)

  mesh->SetVectorMode(vtkScalarsToColors::COMPONENT);
  mesh->SetVectorComponent(1);
  ASSERT_TRUE(mesh->Build(g)) << Text(m->Errors);
  for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
  {
    EXPECT_EQ(mesh->GetScalars()[p], v->GetComponent(p, 1));
  }

  mesh->SetVectorComponent(5);
  m->Errors.clear();
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_NE(Text(m->Errors).find("Array 'vectors' has 3 components; component 5 does not exist"),
    std::string::npos)
    << Text(m->Errors);
}
