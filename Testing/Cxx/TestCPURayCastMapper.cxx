// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraCPURayCastMapper through a real render window (Xvfb): its float image and the
// window's pixels against the reference on grid16 and torus, and an opaque sphere inside the
// volume: the window must show the volume up to the sphere's depth composited over the sphere
// (the expected pixels from the reference's TraceRay ending at the sphere's depth).
#include "tvGPUTestUtils.h"
#include "tvReferenceTestUtils.h"
#include "tvScenes.h"
#include "vtkTetraCPURayCastMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
vtkSmartPointer<vtkTetraCPURayCastMapper> MakeMapper(const tv::Scene& s)
{
  auto m = vtkSmartPointer<vtkTetraCPURayCastMapper>::New();
  m->SetInputData(s.Grid);
  tv::SelectSceneArray(s, m);
  m->CaptureFloatImageOn();
  return m;
}
}

TEST(CPURayCastMapper, MatchesTheReference)
{
  for (const char* name : { "grid16", "torus" })
  {
    tv::Scene s;
    std::string error;
    ASSERT_TRUE(tv::MakeScene(name, s, error)) << error;
    auto m = MakeMapper(s);
    tvtest::Viewer v(m, s.Property);
    for (int k = 0; k < 2; ++k)
    {
      v.Render(s.Pose(k));
      ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
      EXPECT_EQ(m->GetBrokenWalks(), 0);
      const std::vector<float> img = tvtest::Capture(m);
      const std::vector<float> ref = tvtest::Reference(
        s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
      ASSERT_EQ(img.size(), ref.size());
      const auto r =
        vtkTetraImageMetrics::Compare(img.data(), ref.data(), tvtest::Size * tvtest::Size);
      tvtest::Print((std::string(name) + " float").c_str(), r);
      EXPECT_LE(r.RMSE, 1.0 / 255.0);
      EXPECT_EQ(r.NaNPixels, 0);
      // The window: 8-bit colour over black (alpha taken from the reference).
      const std::vector<float> win = v.WindowImage(ref);
      const auto rw =
        vtkTetraImageMetrics::Compare(win.data(), ref.data(), tvtest::Size * tvtest::Size);
      tvtest::Print((std::string(name) + " window").c_str(), rw);
      EXPECT_LE(rw.RMSE, 1.0 / 255.0);
      // vtkRayCastImageDisplayHelper samples its texture with linear filtering: measured
      // max_abs 0.034 to 0.041 at sharp edges (grid16, torus on llvmpipe), rmse ~0.002.
      EXPECT_LE(rw.MaxAbs, 16.0 / 255.0);
    }
  }
}

TEST(CPURayCastMapper, OpaqueSphereInsideTheVolume)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", s, error)) << error;
  const int n = 64;
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(n, n);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0, 0, 0);
  win->AddRenderer(ren);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0.5, 0.5, 0.5);
  sphere->SetRadius(0.35);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> pm;
  pm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(pm);
  actor->GetProperty()->SetColor(0.2, 0.6, 1.0);
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  actor->GetProperty()->SetSpecular(0.0);
  ren->AddActor(actor);
  tv::ApplyPose(s.Pose(0), ren->GetActiveCamera());
  // The sphere alone: its colour and depth.
  win->Render();
  std::vector<float> depth(static_cast<size_t>(n) * n);
  win->GetZbufferData(0, 0, n - 1, n - 1, depth.data());
  vtkNew<vtkFloatArray> solid;
  win->GetRGBAPixelData(0, 0, n - 1, n - 1, 0, solid);
  int covered = 0;
  for (float z : depth)
  {
    covered += z < 1.0f ? 1 : 0;
  }
  ASSERT_GT(covered, n * n / 20) << "the sphere should cover part of the view";
  // With the volume.
  auto m = MakeMapper(s);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(m);
  vol->SetProperty(s.Property);
  ren->AddVolume(vol);
  win->Render();
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  vtkNew<vtkFloatArray> px;
  win->GetRGBAPixelData(0, 0, n - 1, n - 1, 0, px);
  // Expected: the reference's ray up to the sphere's depth, over the sphere's colour.
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(s, mesh));
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(s.Property);
  const tvtest::Unprojector unproject(ren->GetActiveCamera(), 1.0);
  double sum2 = 0.0, worst = 0.0;
  double volumeInFront = 0.0;
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      const size_t p = static_cast<size_t>(j) * n + i;
      const double x = 2.0 * (i + 0.5) / n - 1.0, y = 2.0 * (j + 0.5) / n - 1.0;
      double p0[3], p1[3], q[3], d[3];
      unproject(x, y, -1.0, p0);
      unproject(x, y, 1.0, p1);
      for (int k = 0; k < 3; ++k)
      {
        d[k] = p1[k] - p0[k];
      }
      double tmax = 1.0;
      if (depth[p] < 1.0f)
      {
        unproject(x, y, 2.0 * depth[p] - 1.0, q);
        tmax = ((q[0] - p0[0]) * d[0] + (q[1] - p0[1]) * d[1] + (q[2] - p0[2]) * d[2]) /
          (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      }
      double rgba[4];
      ASSERT_TRUE(ref->TraceRay(p0, d, 0.0, tmax, nullptr, rgba));
      if (depth[p] < 1.0f)
      {
        volumeInFront += rgba[3];
      }
      for (int c = 0; c < 3; ++c)
      {
        const double want = rgba[c] + (1.0 - rgba[3]) * solid->GetValue(4 * p + c);
        const double e = px->GetValue(4 * p + c) - want;
        sum2 += e * e;
        worst = std::max(worst, std::fabs(e));
      }
    }
  }
  const double rmse = std::sqrt(sum2 / (3.0 * n * n));
  std::cout << "sphere inside: rmse " << rmse << " max_abs " << worst << "\n";
  EXPECT_GT(volumeInFront, 1.0) << "the volume should lie partly in front of the sphere";
  // Measured rmse 0.005 on llvmpipe, from the display's linear filtering at the sphere's
  // silhouette; ignoring the depth would add the volume behind the sphere everywhere it covers.
  EXPECT_LE(rmse, 2.0 / 255.0);
  EXPECT_LE(worst, 16.0 / 255.0); // the display's linear filtering, as above
}

// Level of detail: a frame while the window asks for an interactive rate is cast at a
// reduced resolution (the minimum interactive sample distance or more); once still, the
// full image comes back, the same as before the interaction.
TEST(CPURayCastMapper, InteractiveFramesAreReducedAndRefineWhenStill)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", s, error)) << error;
  auto m = MakeMapper(s);
  tvtest::Viewer v(m, s.Property);
  v.Window->SetDesiredUpdateRate(0.0001); // vtkRenderWindowInteractor's StillUpdateRate
  v.Render(s.Pose(0));
  vtkNew<vtkFloatArray> still;
  int size[2] = { 0, 0 };
  ASSERT_TRUE(m->GetLastFloatImage(still, size));
  EXPECT_EQ(size[0], tvtest::Size);
  EXPECT_EQ(size[1], tvtest::Size);
  EXPECT_FALSE(m->GetLastFrameInteractive());
  EXPECT_EQ(m->GetLastImageSampleDistance(), 1.0);

  v.Window->SetDesiredUpdateRate(15.0); // the interactor's DesiredUpdateRate while moving
  v.Render(s.Pose(0));
  vtkNew<vtkFloatArray> moving;
  int small[2] = { 0, 0 };
  ASSERT_TRUE(m->GetLastFloatImage(moving, small));
  EXPECT_TRUE(m->GetLastFrameInteractive());
  EXPECT_GE(m->GetLastImageSampleDistance(), m->GetMinimumInteractiveSampleDistance());
  EXPECT_LE(m->GetLastImageSampleDistance(), m->GetMaximumImageSampleDistance());
  EXPECT_LT(small[0], size[0]);
  EXPECT_LT(small[1], size[1]);
  EXPECT_EQ(moving->GetNumberOfTuples(), static_cast<vtkIdType>(small[0]) * small[1]);

  // A tighter budget never gives a finer image.
  const double d15 = m->GetLastImageSampleDistance();
  v.Window->SetDesiredUpdateRate(1e5);
  v.Render(s.Pose(0));
  EXPECT_GE(m->GetLastImageSampleDistance(), d15);

  v.Window->SetDesiredUpdateRate(0.0001);
  v.Render(s.Pose(0));
  vtkNew<vtkFloatArray> again;
  int back[2] = { 0, 0 };
  ASSERT_TRUE(m->GetLastFloatImage(again, back));
  EXPECT_FALSE(m->GetLastFrameInteractive());
  ASSERT_EQ(back[0], size[0]);
  ASSERT_EQ(back[1], size[1]);
  ASSERT_EQ(again->GetNumberOfTuples(), still->GetNumberOfTuples());
  // Every pixel is independent of the others: the same pose gives the same image.
  for (vtkIdType i = 0; i < 4 * still->GetNumberOfTuples(); ++i)
  {
    ASSERT_EQ(again->GetValue(i), still->GetValue(i)) << "value " << i;
  }

  // Off: interaction renders at ImageSampleDistance.
  m->AutoAdjustSampleDistancesOff();
  v.Window->SetDesiredUpdateRate(15.0);
  v.Render(s.Pose(0));
  EXPECT_FALSE(m->GetLastFrameInteractive());
  EXPECT_EQ(m->GetLastImageSampleDistance(), 1.0);
}
