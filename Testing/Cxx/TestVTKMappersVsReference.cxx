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
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkTetraMesh.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <initializer_list>

namespace
{
constexpr int Size = 96;

struct Case
{
  const char* Scene;
  const char* Method;
  double MaxRmse; // measured value in the comment beside it
  // Mean alpha of view 0 over the reference's: measured, +-20% (default: 1, i.e. 0.8 .. 1.2).
  double AlphaRatio = 1.0;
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
  std::printf("%s %s: rmse %.5f max_abs %.4f bad_pixels %.4f nan %lld\n", c.Scene, c.Method, rmse,
    r["max_abs"].get<double>(), r["bad_pixels"].get<double>(), r["nan_pixels"].get<long long>());
  EXPECT_EQ(r["nan_pixels"].get<long long>(), 0) << c.Scene << " " << c.Method;
  EXPECT_LE(rmse, c.MaxRmse) << c.Scene << " " << c.Method;
  // How much the mapper drew against the reference (an empty image could pass an rmse bound
  // on a faint scene): mean alpha of view 0 over the reference's, within 20% of the measured
  // ratio.
  const double a = r["views"][0]["mean_alpha"].get<double>();
  const double refA = r["views"][0]["reference_mean_alpha"].get<double>();
  std::printf("  mean alpha %.4f, reference %.4f, ratio %.3f\n", a, refA, a / refA);
  ASSERT_GT(refA, 0.005) << "reference image nearly empty";
  EXPECT_NEAR(a / refA, c.AlphaRatio, 0.2 * c.AlphaRatio) << c.Scene << " " << c.Method;
  // An 8-bit image can never equal the float reference exactly: 0 would mean no comparison.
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
// Each case against the reference on the registry's scene `name`, edited by `edit` first
// when one is given.
void CheckScene(
  const char* name, std::initializer_list<Case> cases, void (*edit)(tv::Scene&) = nullptr)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene(name, scene, error)) << error;
  if (edit)
  {
    edit(scene);
  }
  for (const auto& c : cases)
  {
    Check(scene, c);
  }
}
} // namespace

class VTKMappersVsReference : public ::testing::Test
{
};

// Measured on Mesa llvmpipe 22.3.6 (Xvfb), 96x96, worst of views 0 and 1; bound = measured
// value plus the margin given. vtk-projected-tetra's error changes from run to run (its
// images are not deterministic here: 0.0012 to 0.0059 on the constant case in four runs),
// hence its wider margins.
TEST_F(VTKMappersVsReference, Grid16)
{
  CheckScene("grid16",
    {
      { "grid16", "vtk-projected-tetra", 0.070 }, // measured 0.0475 (+50%)
      { "grid16", "vtk-bunyk", 0.095 },           // measured 0.0758 (+25%)
      { "grid16", "vtk-zsweep", 0.089 },          // measured 0.0683 (+30%)
    });
}

TEST_F(VTKMappersVsReference, BluntFin)
{
  CheckScene("bluntfin",
    {
      { "bluntfin", "vtk-projected-tetra", 0.035 }, // measured 0.0153 (x2.3)
      // Bunyk draws 1.6 times the reference's mean alpha on bluntfin (projected tetra: 0.94).
      { "bluntfin", "vtk-bunyk", 0.100, 1.59 }, // measured 0.0752 (+33%), alpha ratio 1.59
    });
}

// VTK's ZSweep takes about a minute per frame on bluntfin here (224,874 tets, whatever the
// image size): its own test, so that its time shows in ctest's report.
TEST_F(VTKMappersVsReference, ZSweepBluntFin)
{
  // ZSweep draws 2.1 times the reference's mean alpha on bluntfin.
  CheckScene("bluntfin",
    { { "bluntfin", "vtk-zsweep", 0.170, 2.08 } }); // measured 0.1292 (+31%), ratio 2.08
}

// Constant colour (1, 0.5, 0.25) and opacity 0.4: no integration error, so what is left is the
// framebuffer's semantics and readback (premultiplied RGB, "over" alpha, 8 bits, row 0 at the
// bottom) and each mapper's own artifacts. Bunyk's error is mostly a one-pixel column of
// wrong pixels through the middle of the image (max_abs 0.68), ZSweep's a speckle of small ones.
TEST_F(VTKMappersVsReference, ConstantTransferFunction)
{
  CheckScene("grid16",
    {
      { "grid16-constant", "vtk-projected-tetra", 0.012 }, // measured 0.0012 .. 0.0059 (x2)
      { "grid16-constant", "vtk-bunyk", 0.056 },           // measured 0.0419 (+33%)
      { "grid16-constant", "vtk-zsweep", 0.032 },          // measured 0.0214 (+50%)
    },
    MakeConstant);
}
