// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraVolumeMapper: the automatic choice against the reference, every fallback reason
// forced once (and the fallback drawing the frame), composite input merged across blocks,
// the automatic integration mode; the CPU ray caster on a software GL (and the override that
// keeps the GPU methods there), what the caster cannot draw kept on the GPU methods, and the
// first-frame timing of the GPU method against the CPU caster.
// The GPU-method tests set AllowSoftwareGL, so that they test the GPU rules on llvmpipe too.
#include "tvGPUTestUtils.h"
#include "tvScenes.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkExtractCells.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace
{
using tvtest::Capture;
using tvtest::Print;
using tvtest::Size;
using tvtest::Viewer;
// rc-exact against the reference: measured rmse 1.7e-7 to 6.2e-7 on llvmpipe (Mesa 22.3) over
// these tests; the bound leaves ~30x for other drivers' float rounding, far below the issue's
// target of 0.004, so that a walk that skips or repeats tets fails.
constexpr double ExactBound = 2e-5;
// The CPU caster against the reference: its early ray termination (0.998) costs at most 0.002
// per channel; the bound is TestCPURayCastMapper's.
constexpr double CPUBound = 1.0 / 255.0;

tv::Scene Grid16()
{
  tv::Scene s;
  std::string error;
  EXPECT_TRUE(tv::MakeScene("grid16", s, error)) << error;
  return s;
}

/// A mapper of the scene; `gpu`: the GPU methods kept on a software GL (AllowSoftwareGL).
vtkSmartPointer<vtkTetraVolumeMapper> MakeMapper(const tv::Scene& s, bool gpu = true)
{
  auto m = vtkSmartPointer<vtkTetraVolumeMapper>::New();
  m->SetAllowSoftwareGL(gpu);
  m->SetInputData(s.Grid);
  m->SetScalarModeToUsePointFieldData();
  m->SelectScalarArray(s.Array.c_str());
  m->CaptureFloatImageOn();
  return m;
}

// Render with a forced fallback; the frame must be drawn by the fallback and resemble the
// reference (VTK's projected tetrahedra, the interim fallback, is approximate: 8-bit, and
// linear colour over each projected cell).
void ExpectFallbackDraws(Viewer& v, vtkTetraVolumeMapper* m, const tv::Scene& s, int reason)
{
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CellProjection);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), reason);
  EXPECT_FALSE(m->GetLastFallbackReason().empty());
  std::cout << "fallback reason " << reason << ": " << m->GetLastFallbackReason() << std::endl;
  std::vector<float> ref =
    tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
  std::vector<float> img = v.WindowImage(ref);
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("fallback frame (8-bit window) vs reference", r);
  EXPECT_LT(r.RMSE, 0.03);
  double sum = 0.0;
  for (size_t i = 0; i < img.size(); i += 4)
  {
    sum += img[i] + img[i + 1] + img[i + 2];
  }
  EXPECT_GT(sum, 50.0); // something was drawn
}

/// The last frame's float image against the reference of the viewer's camera.
vtkTetraImageMetrics::Result CompareWithReference(
  Viewer& v, vtkTetraVolumeMapper* m, const tv::Scene& s, const char* what)
{
  std::vector<float> img = Capture(m);
  std::vector<float> ref =
    tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
  EXPECT_EQ(img.size(), ref.size()) << what;
  if (img.size() != ref.size())
  {
    vtkTetraImageMetrics::Result none;
    none.RMSE = 1.0;
    return none;
  }
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print(what, r);
  return r;
}
}

TEST(TetraVolumeMapper, AutoRayCastsAndMatchesReference)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s);
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::NoFallback);
  EXPECT_EQ(m->GetRayCastMapper()->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::Exact);
  auto r = CompareWithReference(v, m, s, "auto grid16");
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_EQ(r.NaNPixels, 0);
}

TEST(TetraVolumeMapper, ConstantTransferFunctionPicksConstant)
{
  tv::Scene s = Grid16();
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(-10, 0.8, 0.4, 0.2);
  c->AddRGBPoint(10, 0.8, 0.4, 0.2);
  vtkNew<vtkPiecewiseFunction> o;
  o->AddPoint(-10, 0.3);
  o->AddPoint(10, 0.3);
  s.Property->SetColor(c);
  s.Property->SetScalarOpacity(o);
  auto m = MakeMapper(s);
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetRayCastMapper()->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::Constant);
  auto r = CompareWithReference(v, m, s, "auto grid16, constant TF");
  EXPECT_LE(r.RMSE, ExactBound);
}

TEST(TetraVolumeMapper, FallbackAfterStepBound)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s);
  m->GetRayCastMapper()->SetMaxStepsPerRay(3); // far fewer than the tets a ray crosses
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  EXPECT_GT(m->GetRayCastMapper()->GetStepBoundHits(), 0);
  ExpectFallbackDraws(v, m, s, vtkTetraVolumeMapper::StepBound);
  // A new mesh tries ray casting again.
  m->GetRayCastMapper()->SetMaxStepsPerRay(0);
  s.Grid->Modified();
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  EXPECT_EQ(m->GetRayCastMapper()->GetStepBoundHits(), 0);
}

namespace
{
/// A fallback forced on grid16: how, the reason code it must give, and a part of the reason
/// text (nullptr: any).
struct FallbackCase
{
  const char* Name;
  void (*Force)(vtkTetraVolumeMapper* m);
  int Reason;
  const char* Text;
};

class TetraVolumeMapperFallback : public ::testing::TestWithParam<FallbackCase>
{
};
}

TEST_P(TetraVolumeMapperFallback, DrawsTheFrame)
{
  const FallbackCase& c = GetParam();
  tv::Scene s = Grid16();
  auto m = MakeMapper(s);
  c.Force(m);
  Viewer v(m, s.Property);
  ExpectFallbackDraws(v, m, s, c.Reason);
  if (c.Text)
  {
    EXPECT_NE(m->GetLastFallbackReason().find(c.Text), std::string::npos)
      << m->GetLastFallbackReason();
  }
}

INSTANTIATE_TEST_SUITE_P(Reasons, TetraVolumeMapperFallback,
  ::testing::Values(
    FallbackCase{ "MissingGLFeatures",
      [](vtkTetraVolumeMapper* m)
      { m->SetForceFallbackReasonForTesting(vtkTetraVolumeMapper::MissingGLFeatures); },
      vtkTetraVolumeMapper::MissingGLFeatures, nullptr },
    // grid16 has 24,576 tets
    FallbackCase{ "BufferLimits",
      [](vtkTetraVolumeMapper* m) { m->SetMaxTextureBufferSizeForTesting(10000); },
      vtkTetraVolumeMapper::BufferLimits, "24576 tets" },
    FallbackCase{ "CellProjectionOnRequest",
      [](vtkTetraVolumeMapper* m) { m->SetMethod(vtkTetraVolumeMapper::CellProjection); },
      vtkTetraVolumeMapper::Requested, nullptr }),
  [](const ::testing::TestParamInfo<FallbackCase>& i) { return std::string(i.param.Name); });

TEST(TetraVolumeMapper, MultiBlockInputIsMerged)
{
  tv::Scene s = Grid16();
  // Two blocks, x < 0.5 and x >= 0.5 by cell centre, each with its own copy of the points.
  vtkNew<vtkMultiBlockDataSet> mb;
  int b = 0;
  for (const auto& block : tvtest::SplitAtHalfX(s.Grid))
  {
    mb->SetBlock(b++, block);
  }
  vtkNew<vtkTetraVolumeMapper> m;
  m->AllowSoftwareGLOn();
  m->SetInputData(mb);
  m->SetScalarModeToUsePointFieldData();
  m->SelectScalarArray(s.Array.c_str());
  m->CaptureFloatImageOn();
  m->GetRayCastMapper()->CollectStatisticsOn();
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  ASSERT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  ASSERT_NE(m->GetRenderedGrid(), nullptr);
  EXPECT_EQ(m->GetRenderedGrid()->GetNumberOfPoints(), s.Grid->GetNumberOfPoints());
  EXPECT_EQ(m->GetRayCastMapper()->GetLastLayers(), 1); // no internal boundary to peel
  auto r = CompareWithReference(v, m, s, "auto multiblock grid16");
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_EQ(r.NaNPixels, 0);
}

TEST(TetraVolumeMapper, SoftwareGLRendererNames)
{
  for (const char* sw : { "llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe",
         "SWR (LLVM 6.0.0, 256 bits)", "Mesa OSMesa", "LLVMPIPE" })
  {
    EXPECT_TRUE(vtkTetraVolumeMapper::IsSoftwareGLRenderer(sw)) << sw;
  }
  for (const char* hw : { "NVIDIA GeForce RTX 3090/PCIe/SSE2", "NVIDIA H100 80GB HBM3/PCIe/SSE2",
         "AMD Radeon RX 6800 (navi21, LLVM 15.0.6, DRM 3.49, 6.1.0-13-amd64)",
         "Mesa Intel(R) UHD Graphics 620 (KBL GT2)", "" })
  {
    EXPECT_FALSE(vtkTetraVolumeMapper::IsSoftwareGLRenderer(hw)) << hw;
  }
}

TEST(TetraVolumeMapper, AutoTakesTheCPURayCasterOnSoftwareGL)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s, false);
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  const std::string gl = m->GetLastGLRenderer();
  std::cout << "GL_RENDERER " << gl << ": method " << m->GetLastMethod() << " ("
            << m->GetLastFallbackReason() << ")" << std::endl;
  ASSERT_FALSE(gl.empty());
  if (!vtkTetraVolumeMapper::IsSoftwareGLRenderer(gl))
  {
    // A GPU: the first frames time GPU ray casting.
    EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
    return;
  }
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CPURayCast);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::SoftwareGL);
  EXPECT_NE(m->GetLastFallbackReason().find("software rasterizer"), std::string::npos);
  EXPECT_NE(m->GetLastFallbackReason().find(gl), std::string::npos);
  EXPECT_TRUE(m->GetLastCPUDeclinedReason().empty());
  EXPECT_EQ(m->GetCPURayCastMapper()->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::Exact);
  EXPECT_EQ(m->GetRayCastMapper()->GetMesh()->GetNumberOfTets(), 0) << "the GPU caster never ran";
  auto r = CompareWithReference(v, m, s, "auto on software GL (CPU ray caster)");
  EXPECT_LE(r.RMSE, CPUBound);
  EXPECT_EQ(r.NaNPixels, 0);
  // The same mapper, told to keep the GPU methods: GPU ray casting, with the reason why the
  // CPU caster was not taken.
  m->AllowSoftwareGLOn();
  v.Render(s.Pose(1));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::NoFallback);
  EXPECT_NE(m->GetLastCPUDeclinedReason().find("SetAllowSoftwareGL"), std::string::npos)
    << m->GetLastCPUDeclinedReason();
  EXPECT_LE(CompareWithReference(v, m, s, "auto on software GL, GPU kept").RMSE, ExactBound);
}

TEST(TetraVolumeMapper, EnvironmentKeepsTheGPUMethodsOnSoftwareGL)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s, false);
  Viewer v(m, s.Property);
  ASSERT_EQ(setenv("TETRAVOLUME_ALLOW_SOFTWARE_GL", "1", 1), 0);
  EXPECT_TRUE(m->GetSoftwareGLAllowed());
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  ASSERT_EQ(setenv("TETRAVOLUME_ALLOW_SOFTWARE_GL", "0", 1), 0);
  EXPECT_FALSE(m->GetSoftwareGLAllowed());
  unsetenv("TETRAVOLUME_ALLOW_SOFTWARE_GL");
  EXPECT_FALSE(m->GetSoftwareGLAllowed());
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(),
    vtkTetraVolumeMapper::IsSoftwareGLRenderer(m->GetLastGLRenderer())
      ? vtkTetraVolumeMapper::CPURayCast
      : vtkTetraVolumeMapper::RayCast);
}

TEST(TetraVolumeMapper, WhatTheCPUCasterCannotDrawStaysOnTheGPU)
{
  tv::Scene s = Grid16();
  s.Property->GetIsoSurfaceValues()->SetValue(0, 0.5);
  auto m = MakeMapper(s, false);
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  if (!vtkTetraVolumeMapper::IsSoftwareGLRenderer(m->GetLastGLRenderer()))
  {
    GTEST_SKIP() << "not a software GL: " << m->GetLastGLRenderer();
  }
  ASSERT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CPURayCast);
  // Isosurfaces: the GPU ray caster draws them (no fallback to cell projection).
  m->SetIsoSurfaceMode(1);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::NoFallback);
  EXPECT_NE(m->GetLastCPUDeclinedReason().find("isosurfaces"), std::string::npos)
    << m->GetLastCPUDeclinedReason();
  // Pre-integration ((s_f, s_b, l) table): the GPU ray caster has it.
  m->SetIsoSurfaceMode(0);
  m->SetIntegrationMode(vtkTetraGPUVolumeMapper::PreIntegrated);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  EXPECT_EQ(
    m->GetRayCastMapper()->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::PreIntegrated);
  EXPECT_NE(m->GetLastCPUDeclinedReason().find("pre-integration"), std::string::npos)
    << m->GetLastCPUDeclinedReason();
  // Back to what the caster does: the CPU again.
  m->SetIntegrationMode(vtkTetraGPUVolumeMapper::PartialPreIntegrated);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CPURayCast);
  EXPECT_TRUE(m->GetLastCPUDeclinedReason().empty());
}

TEST(TetraVolumeMapper, CPURayCastOnRequest)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s); // GPU methods allowed: the request still takes the CPU caster
  m->SetMethod(vtkTetraVolumeMapper::CPURayCast);
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CPURayCast);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::Requested);
  auto r = CompareWithReference(v, m, s, "CPURayCast on request");
  EXPECT_LE(r.RMSE, CPUBound);
  EXPECT_EQ(r.NaNPixels, 0);
}

TEST(TetraVolumeMapper, FirstFramesTimeBothMethodsAndKeepTheFaster)
{
  // As on a hardware GL: two frames of the GPU method, two of the CPU caster (the second of
  // each timed), then the faster of the two for the next frames of the mesh.
  tv::Scene s = Grid16();
  auto m = MakeMapper(s, false);
  m->SetTreatGLAsHardwareForTesting(true);
  Viewer v(m, s.Property);
  for (int frame = 0; frame < 2; ++frame)
  {
    v.Render(s.Pose(0));
    EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast) << frame;
  }
  EXPECT_GT(m->GetMeasuredMilliseconds(vtkTetraVolumeMapper::RayCast), 0.0);
  EXPECT_LT(m->GetMeasuredMilliseconds(vtkTetraVolumeMapper::CPURayCast), 0.0);
  for (int frame = 2; frame < 4; ++frame)
  {
    v.Render(s.Pose(0));
    EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CPURayCast) << frame;
    EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::Timing) << frame;
  }
  const double gpu = m->GetMeasuredMilliseconds(vtkTetraVolumeMapper::RayCast);
  const double cpu = m->GetMeasuredMilliseconds(vtkTetraVolumeMapper::CPURayCast);
  std::cout << "measured: GPU ray casting " << gpu << " ms, CPU ray caster " << cpu << " ms"
            << std::endl;
  ASSERT_GT(cpu, 0.0);
  for (int frame = 4; frame < 6; ++frame)
  {
    v.Render(s.Pose(0));
    if (cpu < gpu)
    {
      EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CPURayCast);
      EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::MeasuredFaster);
      EXPECT_NE(m->GetLastFallbackReason().find("measured faster"), std::string::npos);
    }
    else
    {
      EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
      EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::NoFallback);
    }
  }
  auto r = CompareWithReference(v, m, s, "auto after the first-frame timing");
  EXPECT_LE(r.RMSE, cpu < gpu ? CPUBound : ExactBound);
  // A new mesh is timed again; TimeFirstFrames off keeps the GPU method.
  s.Grid->Modified();
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  EXPECT_LT(m->GetMeasuredMilliseconds(vtkTetraVolumeMapper::CPURayCast), 0.0);
  m->TimeFirstFramesOff();
  for (int frame = 0; frame < 4; ++frame)
  {
    v.Render(s.Pose(0));
    EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast) << frame;
  }
}
