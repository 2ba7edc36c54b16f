// SPDX-License-Identifier: BSD-3-Clause
// vtkOpenGLTetraRayCastMapper (rc-exact) against the exact CPU reference, and the walk's own
// invariants: watertight on a convex mesh, re-entry into a non-convex one, a camera inside
// the mesh, a transfer-function edit, empty-space skipping that changes nothing.
#include "tvGPUTestUtils.h"
#include "tvReferenceTestUtils.h"
#include "tvScenes.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkActor.h"
#include "vtkAppendFilter.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkExtractCells.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlaneSource.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyDataMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace
{
using tvtest::Capture;
using tvtest::Print;
using tvtest::Reference;
using tvtest::Size;
using tvtest::Viewer;
// rc-exact against the reference: measured rmse 1.7e-7 to 6.2e-7 on llvmpipe (Mesa 22.3) over
// these tests; the bound leaves ~30x for other drivers' float rounding, far below the issue's
// target of 0.004, so that a walk that skips or repeats tets fails.
constexpr double ExactBound = 2e-5;

// `m` draws the scene's grid and array and captures its float image; returns the scene's
// volume property (what a Viewer of the scene takes).
vtkVolumeProperty* SelectArray(vtkOpenGLTetraRayCastMapper* m, const tv::Scene& s)
{
  tv::SelectSceneArray(s, m);
  m->SetInputData(s.Grid);
  m->CaptureFloatImageOn();
  return s.Property;
}

// With TV_DUMP_IMAGES set: the two images side by side (test | reference) as a PNG.
void Dump(const std::string& name, const std::vector<float>& a, const std::vector<float>& b)
{
  const char* dir = std::getenv("TV_DUMP_IMAGES");
  if (!dir || a.size() != b.size() || a.empty())
  {
    return;
  }
  vtkNew<vtkImageData> img;
  img->SetDimensions(2 * Size, Size, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
  for (int j = 0; j < Size; ++j)
  {
    for (int i = 0; i < 2 * Size; ++i)
    {
      const auto& src = i < Size ? a : b;
      const int k = 4 * (j * Size + (i % Size));
      for (int c = 0; c < 3; ++c)
      {
        p[3 * (j * 2 * Size + i) + c] =
          static_cast<unsigned char>(std::min(255.0f, std::max(0.0f, src[k + c] * 255.0f)));
      }
    }
  }
  vtkNew<vtkPNGWriter> w;
  w->SetFileName((std::string(dir) + "/" + name + ".png").c_str());
  w->SetInputData(img);
  w->Write();
}

vtkTetraImageMetrics::Result CompareWithReference(tv::Scene& s, const tv::CameraPose& pose,
  vtkOpenGLTetraRayCastMapper* mapper, long long* boundHits = nullptr)
{
  Viewer v(mapper, SelectArray(mapper, s));
  v.Render(pose);
  std::vector<float> img = Capture(mapper);
  EXPECT_EQ(img.size(), size_t(4 * Size * Size));
  std::vector<float> ref =
    Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
  if (boundHits)
  {
    *boundHits = mapper->GetStepBoundHits();
  }
  if (img.size() != ref.size())
  {
    return {};
  }
  if (std::getenv("TV_DUMP_IMAGES"))
  {
    size_t worst = 0;
    for (size_t k = 0; k < img.size(); ++k)
    {
      if (std::abs(img[k] - ref[k]) > std::abs(img[worst] - ref[worst]))
      {
        worst = k;
      }
    }
    const size_t px = worst / 4;
    std::cout << "worst pixel (" << px % Size << ", " << px / Size << "): test " << img[4 * px + 3]
              << " reference " << ref[4 * px + 3] << " (alpha)" << std::endl;
  }
  Dump(s.Name + "_" + std::to_string(static_cast<int>(pose.Position[0] * 1000)), img, ref);
  return vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
}

double Coverage(const std::vector<float>& img)
{
  size_t n = 0;
  for (size_t i = 3; i < img.size(); i += 4)
  {
    n += img[i] > 0.01f ? 1 : 0;
  }
  return static_cast<double>(n) / (img.size() / 4);
}

// A U-shaped (non-convex) block: the 16^3 grid without the cubes in x (5/16, 11/16), y > 6/16
// (whole cubes: the thresholds are grid planes, so the 6 tets of a cube go together).
vtkSmartPointer<vtkUnstructuredGrid> UShape()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = tv::MakeGridMesh(16);
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->SetPoints(g->GetPoints());
  out->GetPointData()->ShallowCopy(g->GetPointData());
  out->Allocate(g->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    g->GetCellPoints(c, ids);
    double centre[3] = { 0, 0, 0 };
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double x[3];
      g->GetPoint(ids->GetId(k), x);
      for (int j = 0; j < 3; ++j)
      {
        centre[j] += x[j] / ids->GetNumberOfIds();
      }
    }
    if (centre[0] > 0.3125 && centre[0] < 0.6875 && centre[1] > 0.375)
    {
      continue;
    }
    out->InsertNextCell(g->GetCellType(c), ids);
  }
  return out;
}
}

namespace
{
/// A registry scene the test cannot go on without.
tv::Scene LoadScene(const char* name)
{
  tv::Scene s;
  std::string error;
  EXPECT_TRUE(tv::MakeScene(name, s, error)) << error;
  return s;
}

/// rc-exact on a registry scene: its poses and the number of layers the peeling takes.
struct SceneCase
{
  const char* Name;
  int Poses;
  int MinLayers;
  int MaxLayers;
};

class RayCastScenes : public ::testing::TestWithParam<SceneCase>
{
};
}

TEST_P(RayCastScenes, MatchReference)
{
  const SceneCase& c = GetParam();
  tv::Scene s;
  std::string error;
  if (!tv::MakeScene(c.Name, s, error))
  {
    if (std::string(c.Name) == "torus")
    {
      GTEST_SKIP() << "torus scene not available: " << error;
    }
    FAIL() << error;
  }
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  long long hits = -1;
  for (int k = 0; k < c.Poses; ++k)
  {
    auto r = CompareWithReference(s, s.Pose(k), m, &hits);
    Print(c.Name, r);
    EXPECT_TRUE(r.Valid);
    EXPECT_LE(r.RMSE, ExactBound);
    EXPECT_EQ(r.NaNPixels, 0);
    EXPECT_EQ(hits, 0);
  }
  EXPECT_GE(m->GetLastLayers(), c.MinLayers);
  EXPECT_LE(m->GetLastLayers(), c.MaxLayers);
  EXPECT_FALSE(m->GetLayerBoundHit());
  EXPECT_LE(m->GetGPUBytesPerTet(), 48.0);
}

// The volume's matrix places the mesh (as for cell projection and the CPU ray caster): a
// volume moved by an offset, seen from a camera moved by the same offset, is the reference
// image of the mesh where it is, seen from the camera where it was.
TEST(RayCastMapper, FollowsTheVolumesMatrix)
{
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  const double offset[3] = { 0.4, -0.25, 0.3 };
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", s, error)) << error;
  Viewer v(m, SelectArray(m, s));
  v.Volume->SetPosition(offset[0], offset[1], offset[2]);
  vtkCamera* cam = v.Renderer->GetActiveCamera();
  tv::ApplyPose(s.Pose(0), cam);
  double p[3], f[3];
  cam->GetPosition(p);
  cam->GetFocalPoint(f);
  cam->SetPosition(p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]);
  cam->SetFocalPoint(f[0] + offset[0], f[1] + offset[1], f[2] + offset[2]);
  v.Window->Render();
  const std::vector<float> img = Capture(m);
  vtkNew<vtkCamera> back; // the camera as rendered, moved back by the offset
  back->DeepCopy(cam);
  back->SetPosition(p);
  back->SetFocalPoint(f);
  const std::vector<float> ref = Reference(s.Grid, s.Array, s.CellScalars, s.Property, back);
  ASSERT_EQ(img.size(), ref.size());
  const auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("grid16 moved", r);
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_GT(Coverage(img), 0.1); // the mesh is in view
}

// grid16 is convex (one layer); the torus is not (two or more); bluntfin's layers are not
// bounded here.
INSTANTIATE_TEST_SUITE_P(Scenes, RayCastScenes,
  ::testing::Values(SceneCase{ "grid16", 2, 1, 1 }, SceneCase{ "bluntfin", 1, 1, 1 << 30 },
    SceneCase{ "torus", 1, 2, 1 << 30 }),
  [](const ::testing::TestParamInfo<SceneCase>& i) { return std::string(i.param.Name); });

TEST(RayCastMapper, NonConvexReentryMatchesReference)
{
  tv::Scene s;
  s.Grid = UShape();
  s.Array = "scalar";
  tv::FrameScene(s);
  s.Property = tv::MakeRecipeProperty(-0.3, 1.3, 0.5 * s.Radius);
  s.Elevation = 10.0;
  s.Azimuth0 = 80.0; // looking across both arms of the U
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  long long hits = -1;
  auto r = CompareWithReference(s, s.Pose(0), m, &hits);
  Print("u-shape", r);
  EXPECT_TRUE(r.Valid);
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_EQ(r.NaNPixels, 0);
  EXPECT_EQ(hits, 0);
  EXPECT_GE(m->GetLastLayers(), 2);
  // MaxLayers 1: the frame does not drop the far arm, it goes on past the bound (flagged).
  vtkNew<vtkOpenGLTetraRayCastMapper> one;
  one->SetMaxLayers(1);
  auto r1 = CompareWithReference(s, s.Pose(0), one);
  Print("u-shape, MaxLayers 1", r1);
  EXPECT_LE(r1.RMSE, ExactBound);
  EXPECT_TRUE(one->GetLayerBoundHit());
  EXPECT_FALSE(one->GetLayersTruncated());
  EXPECT_EQ(one->GetLastLayers(), m->GetLastLayers());
}

TEST(RayCastMapper, CameraInsideMatchesReference)
{
  tv::Scene s = LoadScene("grid16");
  ASSERT_FALSE(HasFailure());
  tv::CameraPose pose = tv::LookAt({ 0.42, 0.47, 0.38 }, { 0.9, 0.7, 0.95 }, 0.02, 3.0);
  pose.ViewAngle = 60.0;
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  m->CollectStatisticsOn();
  long long hits = -1;
  auto r = CompareWithReference(s, pose, m, &hits);
  Print("grid16 inside", r);
  EXPECT_TRUE(r.Valid);
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_EQ(r.NaNPixels, 0);
  EXPECT_EQ(hits, 0);
  EXPECT_EQ(m->GetLastStatistics().Rays, Size * Size); // every ray starts inside
  EXPECT_GT(m->GetLastStatistics().BackwardSteps, 0.0);
  EXPECT_GT(Coverage(Capture(m)), 0.9);
}

// The summed segment length of every pixel equals the ray's chord through the cube [0,1]^3.
TEST(RayCastMapper, WalkIsWatertight)
{
  tv::Scene s = LoadScene("grid16");
  ASSERT_FALSE(HasFailure());
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  m->CollectStatisticsOn();
  m->SetEarlyTerminationAlpha(1.0); // walk every ray to its exit
  Viewer v(m, SelectArray(m, s));
  // A pose with rays through vertices and edges: axis-aligned, centred on a grid vertex.
  const tv::CameraPose pose = tv::LookAt({ 0.5, 0.5, 3.0 }, { 0.5, 0.5, 0.5 }, 1.0, 4.0);
  for (int k = 0; k < 2; ++k)
  {
    const tv::CameraPose p = k == 0 ? pose : s.Pose(1);
    v.Render(p);
    vtkCamera* cam = v.Renderer->GetActiveCamera();
    const auto& len = m->GetLastSegmentLengths();
    ASSERT_EQ(len.size(), size_t(Size * Size));
    double worst = 0.0;
    int inside = 0;
    for (int j = 0; j < Size; ++j)
    {
      for (int i = 0; i < Size; ++i)
      {
        double o[3], d[3];
        tvtest::NearFarRay(cam, Size, Size, i, j, o, d);
        double t0 = 0.0, t1 = 1.0;
        for (int c = 0; c < 3; ++c)
        {
          double ta = (0.0 - o[c]) / d[c], tb = (1.0 - o[c]) / d[c];
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
        }
        const double chord =
          t1 > t0 ? (t1 - t0) * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) : 0.0;
        inside += chord > 0 ? 1 : 0;
        worst = std::max(worst, std::abs(chord - len[j * Size + i]));
      }
    }
    std::cout << "watertight pose " << k << ": " << inside << " rays, worst |length - chord| "
              << worst << std::endl;
    EXPECT_GT(inside, 1000);
    EXPECT_LT(worst, 1e-4); // float walk over a unit cube
    EXPECT_EQ(m->GetStepBoundHits(), 0);
  }
}

TEST(RayCastMapper, TransferFunctionEditRerenders)
{
  tv::Scene s = LoadScene("grid16");
  ASSERT_FALSE(HasFailure());
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  Viewer v(m, SelectArray(m, s));
  v.Render(s.Pose(0));
  std::vector<float> before = Capture(m);
  // Move the spike and raise the opacity of the top of the range.
  vtkPiecewiseFunction* pwf = s.Property->GetScalarOpacity();
  double r[2];
  pwf->GetRange(r);
  pwf->AddPoint(r[0] + 0.3 * (r[1] - r[0]), 0.8);
  v.Render(s.Pose(0));
  std::vector<float> after = Capture(m);
  std::vector<float> ref =
    Reference(s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera());
  auto changed = vtkTetraImageMetrics::Compare(after.data(), before.data(), Size * Size);
  auto now = vtkTetraImageMetrics::Compare(after.data(), ref.data(), Size * Size);
  Print("after TF edit", now);
  EXPECT_GT(changed.RMSE, 0.01);
  // The edit makes rays opaque sooner, and early termination (alpha >= 0.998) leaves at most
  // 2e-3 on a pixel: measured 2.2e-5, bound twice ExactBound.
  EXPECT_LE(now.RMSE, 2.0 * ExactBound);
  EXPECT_EQ(now.NaNPixels, 0);
}

TEST(RayCastMapper, EmptySpaceSkippingChangesNothing)
{
  tv::Scene s = LoadScene("bluntfin");
  ASSERT_FALSE(HasFailure());
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  m->CollectStatisticsOn();
  Viewer v(m, SelectArray(m, s));
  v.Render(s.Pose(0));
  std::vector<float> skip = Capture(m);
  const auto with = m->GetLastStatistics();
  m->EmptySpaceSkippingOff();
  v.Render(s.Pose(0));
  std::vector<float> full = Capture(m);
  const auto without = m->GetLastStatistics();
  auto r = vtkTetraImageMetrics::Compare(skip.data(), full.data(), Size * Size);
  std::cout << "bluntfin: culled tets " << m->GetCulledTets() << " of "
            << m->GetMesh()->GetNumberOfTets() << "; steps " << with.Steps << ", integrated "
            << with.IntegratedSteps << " (without skipping " << without.IntegratedSteps << ")"
            << std::endl;
  EXPECT_EQ(with.Steps, without.Steps);
  EXPECT_EQ(without.IntegratedSteps, without.Steps);
  EXPECT_LT(with.IntegratedSteps, without.IntegratedSteps);
  EXPECT_LT(r.MaxAbs, 1e-6);
}

// Two blocks that do not share their points: the interface is a crack of coincident boundary
// faces, which the peeling must cross at the same t (re-entry at the exit point).
TEST(RayCastMapper, CrackBetweenUnmergedBlocksIsCrossed)
{
  tv::Scene s = LoadScene("grid16");
  ASSERT_FALSE(HasFailure());
  vtkNew<vtkAppendFilter> append;
  append->MergePointsOff();
  for (const auto& block : tvtest::SplitAtHalfX(s.Grid))
  {
    append->AddInputData(block);
  }
  append->Update();
  s.Grid = append->GetOutput();
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  long long hits = -1;
  auto r = CompareWithReference(s, s.Pose(0), m, &hits);
  Print("grid16 in two unmerged blocks", r);
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_EQ(hits, 0);
  EXPECT_GE(m->GetLastLayers(), 2);
}

// While the camera moves (high desired update rate) the reduced frame casts half the rays in
// each direction: it equals the reference at half the size; the still frame is full size.
TEST(RayCastMapper, InteractiveReductionHalvesTheRays)
{
  tv::Scene s = LoadScene("grid16");
  ASSERT_FALSE(HasFailure());
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  m->InteractiveReductionOn();
  Viewer v(m, SelectArray(m, s));
  v.Window->SetDesiredUpdateRate(15.0);
  v.Render(s.Pose(0));
  EXPECT_TRUE(m->GetLastReduced());
  vtkNew<vtkFloatArray> a;
  int size[2] = { 0, 0 };
  ASSERT_TRUE(m->GetLastFloatImage(a, size));
  EXPECT_EQ(size[0], Size / 2);
  EXPECT_EQ(size[1], Size / 2);
  std::vector<float> ref = Reference(
    s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera(), Size / 2, Size / 2);
  ASSERT_EQ(ref.size(), size_t(4 * a->GetNumberOfTuples()));
  auto r = vtkTetraImageMetrics::Compare(a->GetPointer(0), ref.data(), Size * Size / 4);
  Print("grid16 reduced", r);
  EXPECT_LE(r.RMSE, ExactBound);
  v.Window->SetDesiredUpdateRate(0.0001);
  v.Render(s.Pose(0));
  EXPECT_FALSE(m->GetLastReduced());
  EXPECT_EQ(Capture(m).size(), size_t(4 * Size * Size));
}

// Opaque geometry stops the rays at its depth: a plane across the whole view at view depth D
// gives the reference image of the camera whose far clipping plane is at D.
TEST(RayCastMapper, OpaqueGeometryStopsRays)
{
  tv::Scene s = LoadScene("grid16");
  ASSERT_FALSE(HasFailure());
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  Viewer v(m, SelectArray(m, s));
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(-5, -5, 0.45);
  plane->SetPoint1(5, -5, 0.45);
  plane->SetPoint2(-5, 5, 0.45);
  vtkNew<vtkPolyDataMapper> pm;
  pm->SetInputConnection(plane->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(pm);
  v.Renderer->AddActor(actor);
  const tv::CameraPose pose = tv::LookAt({ 0.47, 0.52, 3.0 }, { 0.47, 0.52, 0.5 }, 1.0, 4.0);
  v.Render(pose);
  std::vector<float> img = Capture(m);
  vtkNew<vtkCamera> cut;
  cut->DeepCopy(v.Renderer->GetActiveCamera());
  cut->SetClippingRange(1.0, 3.0 - 0.45);
  std::vector<float> ref = Reference(s.Grid, s.Array, false, s.Property, cut);
  std::vector<float> full =
    Reference(s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera());
  ASSERT_EQ(img.size(), ref.size());
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  auto unclipped = vtkTetraImageMetrics::Compare(full.data(), ref.data(), Size * Size);
  Print("grid16 behind an opaque plane", r);
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_GT(unclipped.RMSE, 10.0 * std::max(r.RMSE, 1e-4)); // the plane does hide a part
}

namespace
{
/// A table mode on a registry scene and its rmse bound.
struct TableCase
{
  const char* Scene;
  int Mode;
  double Bound;
};

class RayCastTableModes : public ::testing::TestWithParam<TableCase>
{
};
}

// The PreIntegrated and PartialPreIntegrated modes through the shared tables
// (tvOpenGLIntegrationTables).
TEST_P(RayCastTableModes, MatchReference)
{
  const TableCase& c = GetParam();
  tv::Scene s = LoadScene(c.Scene);
  ASSERT_FALSE(HasFailure());
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  m->SetIntegrationMode(c.Mode);
  auto r = CompareWithReference(s, s.Pose(0), m);
  Print(c.Scene, r);
  EXPECT_TRUE(r.Valid);
  EXPECT_EQ(m->GetLastIntegrationMode(), c.Mode);
  EXPECT_LE(r.RMSE, c.Bound) << c.Scene;
  EXPECT_EQ(r.NaNPixels, 0);
}

// Measured at 128x128 (grid16 / torus): rc-preint 1.18e-3 / 2.25e-4 (table resolution at the
// opacity spike), rc-partial 2.6e-7 / 2.6e-7 (psi table). Bounds: about twice those.
INSTANTIATE_TEST_SUITE_P(Scenes, RayCastTableModes,
  ::testing::Values(TableCase{ "grid16", vtkTetraGPUVolumeMapper::PreIntegrated, 2.4e-3 },
    TableCase{ "grid16", vtkTetraGPUVolumeMapper::PartialPreIntegrated, 2e-5 },
    TableCase{ "torus", vtkTetraGPUVolumeMapper::PreIntegrated, 4.5e-4 },
    TableCase{ "torus", vtkTetraGPUVolumeMapper::PartialPreIntegrated, 2e-5 }),
  [](const ::testing::TestParamInfo<TableCase>& i)
  {
    return std::string(i.param.Scene) + "_" +
      vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(i.param.Mode);
  });
