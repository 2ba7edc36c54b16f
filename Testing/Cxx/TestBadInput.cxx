// SPDX-License-Identifier: BSD-3-Clause
// Bad input to the mesh model and the transfer function: each case gets a specific error
// (naming the cell, point, array or limit), never a crash, and Build returns false.
#include "tvErrorCapture.h"
#include "tvMeshTestUtils.h"
#include "tvScenes.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkAbstractMapper.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkScalarsToColors.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
// Two tets sharing a face, with a point array "s" (1 component) and nothing else.
vtkSmartPointer<vtkUnstructuredGrid> TwoTets()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = tvtest::CornerTets(true);
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (int i = 0; i < 5; ++i)
    s->InsertNextValue(i);
  g->GetPointData()->AddArray(s);
  return g;
}

}

// Select a point array by name, as the mappers do.
static void vtkTetraMeshSelect(vtkTetraMesh* m, const char* name)
{
  m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  m->SetArrayName(name);
}

TEST(BadInput, EmptyGrid)
{
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(mesh);
  vtkNew<vtkUnstructuredGrid> empty;
  EXPECT_FALSE(mesh->Build(empty));
  EXPECT_TRUE(cap->ErrorContains("Empty input")) << cap->AllErrors();
  EXPECT_FALSE(mesh->Build(nullptr));
}

TEST(BadInput, NoScalars)
{
  auto g = TwoTets();
  g->GetPointData()->RemoveArray("s");
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(mesh);
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_TRUE(cap->ErrorContains("No scalars")) << cap->AllErrors();
}

TEST(BadInput, WrongArrayNameListsWhatExists)
{
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(mesh);
  vtkTetraMeshSelect(mesh, "temperature");
  EXPECT_FALSE(mesh->Build(TwoTets()));
  EXPECT_TRUE(cap->ErrorContains("'temperature'")) << cap->AllErrors();
  EXPECT_TRUE(cap->ErrorContains("point:'s'")) << cap->AllErrors();
}

TEST(BadInput, CellDataOnlyIsUsedAsCellScalars)
{
  auto g = TwoTets();
  g->GetPointData()->RemoveArray("s");
  vtkNew<vtkIntArray> mat;
  mat->SetName("material");
  mat->InsertNextValue(3);
  mat->InsertNextValue(7);
  g->GetCellData()->SetScalars(mat);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  EXPECT_FALSE(mesh->HasPointScalars());
  EXPECT_TRUE(mesh->GetReport().IntegerCellScalars);
  EXPECT_EQ(mesh->GetScalars()[1], 7.0);
}

TEST(BadInput, ThreeComponentArrayUsesMagnitudeOrComponent)
{
  auto g = TwoTets();
  vtkNew<vtkDoubleArray> v;
  v->SetName("velocity");
  v->SetNumberOfComponents(3);
  for (int i = 0; i < 5; ++i)
    v->InsertNextTuple3(3.0 * i, 4.0 * i, 0.0);
  g->GetPointData()->AddArray(v);
  vtkNew<vtkTetraMesh> mesh;
  vtkTetraMeshSelect(mesh, "velocity");
  ASSERT_TRUE(mesh->Build(g));
  EXPECT_DOUBLE_EQ(mesh->GetScalars()[2], 10.0); // |(6, 8, 0)|
  mesh->SetVectorMode(vtkScalarsToColors::COMPONENT);
  mesh->SetVectorComponent(1);
  ASSERT_TRUE(mesh->Build(g));
  EXPECT_DOUBLE_EQ(mesh->GetScalars()[2], 8.0);
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(mesh);
  mesh->SetVectorComponent(5);
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_TRUE(cap->ErrorContains("component 5 does not exist")) << cap->AllErrors();
}

TEST(BadInput, PointIndexOutOfRangeNamesTheCell)
{
  auto g = TwoTets();
  vtkIdType bad[4] = { 0, 1, 2, 99 };
  g->InsertNextCell(VTK_TETRA, 4, bad);
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(mesh);
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_TRUE(cap->ErrorContains("Cell 2 refers to point 99")) << cap->AllErrors();
}

TEST(BadInput, NonFiniteCoordinateNamesThePoint)
{
  for (double bad :
    { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
  {
    auto g = TwoTets();
    g->GetPoints()->SetPoint(4, 1.0, bad, 1.0);
    vtkNew<vtkTetraMesh> mesh;
    vtkNew<tv::ErrorCapture> cap;
    cap->Watch(mesh);
    EXPECT_FALSE(mesh->Build(g));
    EXPECT_TRUE(cap->ErrorContains("Point 4 has a non-finite coordinate")) << cap->AllErrors();
  }
}

TEST(BadInput, NaNScalarsAreCountedAndTransparent)
{
  auto g = TwoTets();
  vtkDoubleArray::SafeDownCast(g->GetPointData()->GetArray("s"))->SetValue(4, std::nan(""));
  vtkNew<vtkTetraMesh> mesh;
  vtkTetraMeshSelect(mesh, "s");
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(mesh);
  ASSERT_TRUE(mesh->Build(g));
  EXPECT_EQ(mesh->GetReport().NaNScalars, 1);
  EXPECT_TRUE(cap->WarningContains("NaN")) << "expected one warning";
  EXPECT_EQ(cap->Warnings.size(), 1u);
  EXPECT_EQ(mesh->GetScalarRange()[1], 3.0); // NaN left out of the range
}

TEST(BadInput, OnlyLowerDimensionalCells)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->SetPoints(TwoTets()->GetPoints());
  vtkIdType tri[3] = { 0, 1, 2 };
  g->InsertNextCell(VTK_TRIANGLE, 3, tri);
  vtkNew<vtkTetraMesh> mesh;
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(mesh);
  EXPECT_FALSE(mesh->Build(g));
  EXPECT_TRUE(cap->ErrorContains("no 3D cells")) << cap->AllErrors();
}

TEST(BadInput, OpacityFunctionWithoutNodes)
{
  vtkNew<vtkTetraTransferFunction> tf;
  vtkNew<tv::ErrorCapture> cap;
  cap->Watch(tf);
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  const double range[2] = { 0, 1 };
  EXPECT_FALSE(tf->Build(ctf, pwf, 1.0, range));
  EXPECT_TRUE(cap->ErrorContains("no nodes")) << cap->AllErrors();
}

TEST(BadInput, UnitDistanceZeroOrNegative)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0, 1, 0, 0);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(0, 0.5);
  const double range[2] = { 0, 1 };
  for (double u : { 0.0, -1.0, std::nan("") })
  {
    vtkNew<vtkTetraTransferFunction> tf;
    vtkNew<tv::ErrorCapture> cap;
    cap->Watch(tf);
    EXPECT_FALSE(tf->Build(ctf, pwf, u, range));
    EXPECT_TRUE(cap->ErrorContains("unit distance")) << cap->AllErrors();
  }
}

TEST(BadInput, VolumePropertyDefaults)
{
  // A fresh vtkVolumeProperty has default (ramp) functions: usable, never an error.
  vtkNew<vtkVolumeProperty> p;
  vtkNew<vtkTetraTransferFunction> tf;
  const double range[2] = { 0, 10 };
  EXPECT_TRUE(tf->Build(p, range));
  EXPECT_GT(tf->GetNumberOfNodes(), 0);
}
