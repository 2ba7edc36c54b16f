// SPDX-License-Identifier: BSD-3-Clause
// vtkTetGenTetrahedralize: closed surfaces and point sets to tets; open and self-intersecting
// surfaces are errors.
#include "tvErrorCapture.h"
#include "tvMeshTestUtils.h"
#include "tvScenes.h"
#include "vtkTetGenTetrahedralize.h"
#include "vtkTetraMesh.h"

#include "vtkAbstractMapper.h"
#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCleanPolyData.h"
#include "vtkCommand.h"
#include "vtkCubeSource.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkMassProperties.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"

#define TETLIBRARY // as the module compiles tetgen.h
#include "tetgen.h"
#include "tvTetGenRun.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace
{
using tv::Text;

/// A closed triangulated box (shared corner points), centred at c with edge lengths s.
vtkSmartPointer<vtkPolyData> Box(double cx, double cy, double cz, double sx, double sy, double sz)
{
  vtkNew<vtkCubeSource> cube;
  cube->SetCenter(cx, cy, cz);
  cube->SetXLength(sx);
  cube->SetYLength(sy);
  cube->SetZLength(sz);
  vtkNew<vtkCleanPolyData> clean; // vtkCubeSource gives each side its own points
  clean->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(clean->GetOutputPort());
  tri->Update();
  vtkSmartPointer<vtkPolyData> out = tri->GetOutput();
  out->GetPointData()->Initialize();
  return out;
}

vtkSmartPointer<vtkPolyData> Sphere()
{
  vtkNew<vtkSphereSource> s;
  s->SetRadius(0.8);
  s->SetThetaResolution(24);
  s->SetPhiResolution(16);
  s->Update();
  vtkSmartPointer<vtkPolyData> out = s->GetOutput();
  out->GetPointData()->Initialize();
  return out;
}

struct Result
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  std::string Errors;
  double Seconds = 0.0;
};

Result Tetrahedralize(vtkPointSet* input, double ratio, double maxVolume,
  const char* extra = nullptr, bool isolate = true, double timeLimit = 300.0)
{
  vtkNew<vtkTetGenTetrahedralize> tg;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(tg);
  m->Watch(tg->GetExecutive());
  tg->SetInputData(input);
  tg->SetQualityRatio(ratio);
  tg->SetMaxVolume(maxVolume);
  tg->SetExtraSwitches(extra);
  tg->SetIsolate(isolate);
  tg->SetTimeLimit(timeLimit);
  const auto t0 = std::chrono::steady_clock::now();
  tg->Update();
  Result r;
  r.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.Grid = tg->GetOutput();
  r.Errors = Text(m->Errors);
  return r;
}

/// Builds a vtkTetraMesh (with a dummy scalar) and checks orientation; returns the total volume.
double CheckTets(vtkUnstructuredGrid* g)
{
  tv::SetPointField(g, "x", [](const double x[3]) { return x[0]; });
  vtkNew<vtkTetraMesh> mesh;
  EXPECT_TRUE(mesh->Build(g));
  const auto& rep = mesh->GetReport();
  EXPECT_EQ(rep.InvertedTets, 0) << "the filter must emit positively oriented tets";
  EXPECT_EQ(rep.DegenerateTets, 0);
  EXPECT_EQ(rep.NonManifoldFaces, 0);
  EXPECT_EQ(rep.NonTetraCells, 0);
  const double volume = tvtest::MeshVolume(mesh);
  g->GetPointData()->RemoveArray("x");
  return volume;
}

double EnclosedVolume(vtkPolyData* surface)
{
  vtkNew<vtkMassProperties> mp;
  mp->SetInputData(surface);
  mp->Update();
  return mp->GetVolume();
}
} // namespace

TEST(TetGenTetrahedralize, ClosedBoxGivesPositiveTetsFillingItsVolume)
{
  vtkSmartPointer<vtkPolyData> box = Box(0.1, -0.2, 0.3, 1.0, 0.7, 1.3);
  const double maxVolume = 0.002;
  Result r = Tetrahedralize(box, 1.5, maxVolume);
  ASSERT_EQ(r.Errors, "");
  // The volume bound forces refinement (TetGen's final optimisation may leave a few tets a
  // little above it, so the bound is checked on the count, not on each tet).
  ASSERT_GT(r.Grid->GetNumberOfCells(), 0.91 / maxVolume);
  const double expected = EnclosedVolume(box);
  EXPECT_NEAR(expected, 1.0 * 0.7 * 1.3, 1e-6); // vtkCubeSource's points are floats
  EXPECT_NEAR(CheckTets(r.Grid), expected, 1e-6 * expected);
}

TEST(TetGenTetrahedralize, ClosedSphereGivesPositiveTetsFillingItsVolume)
{
  vtkSmartPointer<vtkPolyData> sphere = Sphere();
  Result r = Tetrahedralize(sphere, 1.5, 0.0);
  ASSERT_EQ(r.Errors, "");
  ASSERT_GT(r.Grid->GetNumberOfCells(), 100);
  const double expected = EnclosedVolume(sphere);
  EXPECT_NEAR(CheckTets(r.Grid), expected, 1e-6 * expected);
  // The input points come first and unchanged.
  for (vtkIdType p = 0; p < sphere->GetNumberOfPoints(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_EQ(r.Grid->GetPoint(p)[k], sphere->GetPoint(p)[k]);
    }
  }
}

TEST(TetGenTetrahedralize, PointSetGivesItsDelaunayTetrahedra)
{
  // The 8 corners of the unit cube and random points inside: the convex hull is the cube.
  vtkNew<vtkPoints> pts;
  for (int i = 0; i < 8; ++i)
  {
    pts->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  }
  vtkNew<vtkMinimalStandardRandomSequence> rng;
  rng->SetSeed(7);
  for (int i = 0; i < 300; ++i)
  {
    double x[3];
    for (double& c : x)
    {
      c = 0.05 + 0.9 * rng->GetNextValue();
    }
    pts->InsertNextPoint(x);
  }
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(pts);
  Result r = Tetrahedralize(cloud, 0.0, 0.0);
  ASSERT_EQ(r.Errors, "");
  EXPECT_EQ(r.Grid->GetNumberOfPoints(), 308); // no Steiner points without -q / -a
  EXPECT_NEAR(CheckTets(r.Grid), 1.0, 1e-9);
}

TEST(TetGenTetrahedralize, OpenSurfaceIsAnError)
{
  vtkSmartPointer<vtkPolyData> box = Box(0, 0, 0, 1, 1, 1);
  // Drop the two triangles of one side: 4 edges become open.
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 2; c < box->GetNumberOfPolys(); ++c)
  {
    box->GetCellPoints(c, ids);
    polys->InsertNextCell(ids);
  }
  vtkNew<vtkPolyData> open;
  open->SetPoints(box->GetPoints());
  open->SetPolys(polys);
  Result r = Tetrahedralize(open, 1.5, 0.0);
  EXPECT_NE(r.Errors.find("The surface is not closed: 4 edges belong to one polygon only"),
    std::string::npos)
    << r.Errors;
  EXPECT_EQ(r.Grid->GetNumberOfCells(), 0);
}

TEST(TetGenTetrahedralize, UnmergedPointsAreReportedAsOpen)
{
  // vtkCubeSource alone: every side has its own points, so no edge is shared.
  vtkNew<vtkCubeSource> cube;
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(cube->GetOutputPort());
  tri->Update();
  Result r = Tetrahedralize(tri->GetOutput(), 1.5, 0.0);
  EXPECT_NE(r.Errors.find("not closed"), std::string::npos) << r.Errors;
  EXPECT_NE(r.Errors.find("vtkCleanPolyData"), std::string::npos) << r.Errors;
}

TEST(TetGenTetrahedralize, NonManifoldEdgeIsAnError)
{
  // Two boxes sharing one edge (merged points): that edge has four triangles.
  vtkNew<vtkAppendPolyData> both;
  both->AddInputData(Box(0.5, 0.5, 0.5, 1, 1, 1));
  both->AddInputData(Box(1.5, 1.5, 0.5, 1, 1, 1));
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(both->GetOutputPort());
  clean->Update();
  Result r = Tetrahedralize(clean->GetOutput(), 1.5, 0.0);
  EXPECT_NE(r.Errors.find("edges belong to more than two polygons"), std::string::npos) << r.Errors;
}

class SelfIntersecting : public ::testing::TestWithParam<int>
{
};

TEST_P(SelfIntersecting, IsAnErrorNotACrashOrAHang)
{
  // Closed surfaces (every edge has two triangles) that intersect themselves. TetGen detects
  // it; the filter reports it and returns (TetGen's own failure path used to crash, see
  // IO/tvTetGenTerminate.cxx).
  vtkSmartPointer<vtkPolyData> surface;
  if (GetParam() < 2)
  {
    // 0: two overlapping boxes in one polydata; 1: the same with coplanar top and bottom sides.
    vtkNew<vtkAppendPolyData> both;
    both->AddInputData(Box(0, 0, 0, 1, 1, 1));
    both->AddInputData(GetParam() == 0 ? Box(0.4, 0.3, 0.2, 1, 1, 1) : Box(0.5, 0.3, 0, 1, 1, 1));
    both->Update();
    surface = both->GetOutput();
  }
  else
  {
    // 2: one box with a corner pushed through the opposite side.
    surface = Box(0, 0, 0, 1, 1, 1);
    vtkIdType corner = 0;
    double x[3];
    surface->GetPoint(corner, x);
    surface->GetPoints()->SetPoint(corner, -2.0 * x[0], -2.0 * x[1], -2.0 * x[2]);
  }
  Result r = Tetrahedralize(surface, 1.5, 0.01);
  EXPECT_NE(
    r.Errors.find("TetGen failed (code 3: the surface intersects itself)"), std::string::npos)
    << r.Errors;
  EXPECT_EQ(r.Grid->GetNumberOfCells(), 0);
  EXPECT_LT(r.Seconds, 60.0); // no hang: a failed run ends, however loaded the machine
}

INSTANTIATE_TEST_SUITE_P(TetGenTetrahedralize, SelfIntersecting, ::testing::Values(0, 1, 2));

TEST(TetGenTetrahedralize, BadInputsAreErrors)
{
  vtkSmartPointer<vtkPolyData> box = Box(0, 0, 0, 1, 1, 1);
  box->GetPoints()->SetPoint(3, 0.5, std::nan(""), 0.5);
  Result r = Tetrahedralize(box, 1.5, 0.0);
  EXPECT_NE(r.Errors.find("Point 3 has a non-finite coordinate"), std::string::npos) << r.Errors;

  vtkNew<vtkPolyData> few;
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  few->SetPoints(pts);
  r = Tetrahedralize(few, 1.5, 0.0);
  EXPECT_NE(r.Errors.find("The input has 2 points; at least 4 are needed"), std::string::npos)
    << r.Errors;

  // Points in a plane have no tetrahedra: an error, not a crash (in a tilted plane TetGen
  // itself fails: an assertion in its predicates, contained by running it in a child process).
  for (int tilted = 0; tilted < 2; ++tilted)
  {
    vtkNew<vtkPolyData> flat;
    vtkNew<vtkPoints> fp;
    for (int k = 0; k < 20; ++k)
    {
      fp->InsertNextPoint(k % 5, k / 5, tilted ? 0.5 * (k % 5) + 0.25 * (k / 5) : 0.0);
    }
    flat->SetPoints(fp);
    r = Tetrahedralize(flat, 0.0, 0.0);
    EXPECT_NE(
      r.Errors.find(tilted ? "TetGen" : "The points have no extent along z"), std::string::npos)
      << r.Errors;
    EXPECT_EQ(r.Grid->GetNumberOfCells(), 0);
  }
}

TEST(TetGenTetrahedralize, SwitchesAreTheOnesAsked)
{
  vtkNew<vtkTetGenTetrahedralize> tg;
  tg->SetInputData(Box(0, 0, 0, 1, 1, 1));
  tg->SetQualityRatio(1.8);
  tg->SetMinDihedralAngle(12);
  tg->SetMaxVolume(0.05);
  tg->SetExtraSwitches("A");
  tg->Update();
  EXPECT_EQ(tg->GetSwitches(), "pzQq1.8/12a0.050000000000000003A");
  // -A gives region attributes: one region here.
  ASSERT_NE(tg->GetOutput()->GetCellData()->GetArray("region"), nullptr);
  EXPECT_GE(tg->GetOutput()->GetNumberOfCells(), 20);
}

TEST(TorusScene, IsANonConvexTetGenMeshOfAtLeast100kPositiveTets)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("torus", s, error)) << error;
  ASSERT_EQ(s.Array, "scalar");
  vtkUnstructuredGrid* g = s.Grid;
  ASSERT_GE(g->GetNumberOfCells(), 100000);
  vtkNew<vtkTetraMesh> mesh;
  mesh->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName("scalar");
  ASSERT_TRUE(mesh->Build(g));
  const auto& rep = mesh->GetReport();
  EXPECT_EQ(rep.InvertedTets, 0);
  EXPECT_EQ(rep.DegenerateTets, 0);
  EXPECT_EQ(rep.NonManifoldFaces, 0);
  vtkIdType nonPositive = 0;
  const double volume = tvtest::SignedVolume(mesh, nonPositive);
  EXPECT_EQ(nonPositive, 0);
  // A torus of ring radius 1 and tube radius 0.4 (2 pi^2 R r^2), less the faceting of its surface.
  const double exact = 2.0 * M_PI * M_PI * 1.0 * 0.4 * 0.4;
  EXPECT_LT(volume, exact);
  EXPECT_GT(volume, 0.99 * exact);
  // The scalar has real variation.
  const double* r = mesh->GetScalarRange();
  EXPECT_GT(r[1] - r[0], 0.5);
  // Non-convex: some boundary face's plane has boundary vertices on its outer side.
  const int32_t* tets = mesh->GetTets();
  std::vector<char> onBoundary(static_cast<size_t>(mesh->GetNumberOfPoints()), 0);
  for (int64_t bf : mesh->GetBoundaryFaces())
  {
    for (int k = 0; k < 3; ++k)
    {
      onBoundary[tets[4 * (bf / 4) + vtkTetraMesh::FaceVertex[bf % 4][k]]] = 1;
    }
  }
  vtkIdType concaveFaces = 0;
  const double* pts = mesh->GetPoints();
  for (int64_t bf : mesh->GetBoundaryFaces())
  {
    double n[3], d;
    mesh->GetFacePlane(bf / 4, static_cast<int>(bf % 4), n, d);
    for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); p += 97)
    {
      const double* x = pts + 3 * p;
      if (onBoundary[p] && n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - d > 1e-3)
      {
        ++concaveFaces;
        break;
      }
    }
    if (concaveFaces > 10)
    {
      break;
    }
  }
  EXPECT_GT(concaveFaces, 10);
  EXPECT_EQ(s.Elevation, 35.0);
}

TEST(TetGenTetrahedralize, InProcessRunGivesTheSameMeshAndContainsFailures)
{
  // Isolate off: TetGen runs in this process; the result is the same, and a failure is still
  // an error (its thrown code is caught; see IO/tvTetGenTerminate.cxx).
  vtkSmartPointer<vtkPolyData> sphere = Sphere();
  Result isolated = Tetrahedralize(sphere, 1.5, 0.01, nullptr, true);
  Result here = Tetrahedralize(sphere, 1.5, 0.01, nullptr, false);
  ASSERT_EQ(here.Errors, "");
  ASSERT_GT(here.Grid->GetNumberOfCells(), 0);
  EXPECT_EQ(here.Grid->GetNumberOfCells(), isolated.Grid->GetNumberOfCells());
  EXPECT_EQ(here.Grid->GetNumberOfPoints(), isolated.Grid->GetNumberOfPoints());

  vtkNew<vtkAppendPolyData> both;
  both->AddInputData(Box(0, 0, 0, 1, 1, 1));
  both->AddInputData(Box(0.4, 0.3, 0.2, 1, 1, 1));
  both->Update();
  Result bad = Tetrahedralize(both->GetOutput(), 1.5, 0.01, nullptr, false);
  EXPECT_NE(
    bad.Errors.find("TetGen failed (code 3: the surface intersects itself)"), std::string::npos)
    << bad.Errors;
}

TEST(TetGenTetrahedralize, RunPastTheTimeLimitIsStopped)
{
  Result r = Tetrahedralize(Sphere(), 1.2, 1e-6, nullptr, true, 0.05);
  EXPECT_NE(r.Errors.find("TetGen did not finish within"), std::string::npos) << r.Errors;
  EXPECT_EQ(r.Grid->GetNumberOfCells(), 0);
  EXPECT_LT(r.Seconds, 30.0); // stopped at its limit, not run to the end
}

TEST(TetGenRun, AnAssertionInsideTetGenIsAFailureNotTheEndOfTheProcess)
{
  // A point set flat in z trips `assert(maxz > 0)` in TetGen's predicates (an abort). The
  // filter rejects such input before TetGen sees it; here TetGen is called directly to show
  // that the abort stays in the child process.
  tetgenio in;
  in.firstnumber = 0;
  in.numberofpoints = 20;
  in.pointlist = new REAL[60];
  for (int k = 0; k < 20; ++k)
  {
    in.pointlist[3 * k] = k % 5;
    in.pointlist[3 * k + 1] = k / 5;
    in.pointlist[3 * k + 2] = 0.0;
  }
  tv::TetGenRunOptions options;
  tv::TetGenMesh mesh;
  std::string failure, output;
  EXPECT_FALSE(tv::RunTetGen(in, "zQ", options, mesh, failure, output));
  EXPECT_NE(failure.find("TetGen crashed (signal 6"), std::string::npos) << failure;
  EXPECT_NE(output.find("maxz > 0"), std::string::npos) << output;
  EXPECT_TRUE(mesh.Tets.empty());
}
