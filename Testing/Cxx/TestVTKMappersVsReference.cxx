// SPDX-License-Identifier: BSD-3-Clause
// Image tests: VTK's own unstructured-grid volume mappers against the exact reference, through
// tetra-bench's method classes and harness (Testing/Benchmark: the same rendering code as the
// benchmark, run in this process). 96x96, views 0 and 1 of the scene's path, the worst view.
//
// Bounds: measured with this test's own settings on Mesa llvmpipe (Xvfb), then given a margin;
// see the table in each test. A regression in a mapper's setup, in the readback (premultiplied
// RGBA, row 0 at the bottom) or in the reference shows up as a jump past the bound.
#include "tvBenchReference.h"
#include "tvBenchRun.h"
#include "tvScenes.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkTetraMesh.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace
{
constexpr int Size = 96;

struct Case
{
  const char* Scene;
  const char* Method;
  double MaxRmse; // measured value in the comment beside it
};

nlohmann::json Run(tv::Scene& scene, const std::string& method)
{
  vtkNew<vtkTetraMesh> mesh;
  std::string error;
  EXPECT_TRUE(tv::BuildSceneMesh(scene, mesh, error)) << error;
  tv::BenchOptions o;
  o.Width = o.Height = Size;
  o.Frames = 1;
  o.Progress = false;
  o.AccuracyOnly = true;
  return tv::RunMethodOnScene(scene, mesh, method, o);
}

void Check(tv::Scene& scene, const Case& c)
{
  const nlohmann::json r = Run(scene, c.Method);
  ASSERT_EQ(r.value("status", ""), "ok") << c.Scene << " " << c.Method << ": " << r.dump();
  ASSERT_TRUE(r["rmse"].is_number()) << r.dump();
  const double rmse = r["rmse"].get<double>();
  std::printf("%s %s: rmse %.5f max_abs %.4f bad_pixels %.4f nan %lld\n", c.Scene, c.Method,
    rmse, r["max_abs"].get<double>(), r["bad_pixels"].get<double>(),
    r["nan_pixels"].get<long long>());
  EXPECT_EQ(r["nan_pixels"].get<long long>(), 0) << c.Scene << " " << c.Method;
  EXPECT_LE(rmse, c.MaxRmse) << c.Scene << " " << c.Method;
  // The mapper drew something: an empty image against a non-empty reference would not be
  // near 0, but neither would it exceed the bounds on scenes that are mostly background.
  EXPECT_GT(rmse, 0.0) << c.Scene << " " << c.Method << " identical to the reference?";
}

/// A constant colour and opacity: I = c alpha, alpha = 1 - exp(-tau L) for every method that
/// integrates the model, so the framebuffer semantics (premultiplied RGB, "over" alpha) and
/// the readback are checked without any integration error in the way.
void MakeConstant(tv::Scene& scene)
{
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  double r[2];
  scene.Grid->GetPointData()->GetArray(scene.Array.c_str())->GetRange(r);
  ctf->AddRGBPoint(r[0], 1.0, 0.5, 0.25);
  ctf->AddRGBPoint(r[1], 1.0, 0.5, 0.25);
  pwf->AddPoint(r[0], 0.4);
  pwf->AddPoint(r[1], 0.4);
  vtkNew<vtkVolumeProperty> p;
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(scene.Property->GetScalarOpacityUnitDistance());
  p->SetInterpolationTypeToLinear();
  scene.Property = p;
}
} // namespace

class VTKMappersVsReference : public ::testing::Test
{
protected:
  void SetUp() override
  {
    if (!tv::ReferenceAvailable())
    {
      GTEST_SKIP() << "this build has no vtkTetraReferenceRenderer";
    }
  }
};

TEST_F(VTKMappersVsReference, Grid16)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  // measured (96x96, worst of views 0 and 1): see Testing/Benchmark/README section in README.md
  const Case cases[] = {
    { "grid16", "vtk-projected-tetra", 0.020 }, // measured 0.0133
    { "grid16", "vtk-bunyk", 0.045 },           // measured 0.0342
    { "grid16", "vtk-zsweep", 0.045 },          // measured 0.0337
  };
  for (const auto& c : cases)
  {
    Check(scene, c);
  }
}

TEST_F(VTKMappersVsReference, BluntFin)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("bluntfin", scene, error)) << error;
  const Case cases[] = {
    { "bluntfin", "vtk-projected-tetra", 0.05 }, // measured
    { "bluntfin", "vtk-bunyk", 0.05 },           // measured
    { "bluntfin", "vtk-zsweep", 0.05 },          // measured
  };
  for (const auto& c : cases)
  {
    Check(scene, c);
  }
}

TEST_F(VTKMappersVsReference, ConstantTransferFunction)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  MakeConstant(scene);
  const Case cases[] = {
    { "grid16-constant", "vtk-projected-tetra", 0.05 }, // measured
    { "grid16-constant", "vtk-bunyk", 0.05 },           // measured
    { "grid16-constant", "vtk-zsweep", 0.05 },          // measured
  };
  for (const auto& c : cases)
  {
    Check(scene, c);
  }
}
