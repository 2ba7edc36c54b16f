// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraVolumeMapper: the automatic choice against the reference, every fallback reason
// forced once (and the fallback drawing the frame), composite input merged across blocks,
// the automatic integration mode.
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



tv::Scene Grid16()
{
  tv::Scene s;
  std::string error;
  EXPECT_TRUE(tv::MakeScene("grid16", s, error)) << error;
  return s;
}

vtkSmartPointer<vtkTetraVolumeMapper> MakeMapper(const tv::Scene& s)
{
  auto m = vtkSmartPointer<vtkTetraVolumeMapper>::New();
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
  std::vector<float> ref = tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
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
  std::vector<float> img = Capture(m);
  std::vector<float> ref = tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
  ASSERT_EQ(img.size(), ref.size());
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("auto grid16", r);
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
  std::vector<float> img = Capture(m);
  std::vector<float> ref = tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
  ASSERT_EQ(img.size(), ref.size());
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("auto grid16, constant TF", r);
  EXPECT_LE(r.RMSE, ExactBound);
}

TEST(TetraVolumeMapper, FallbackMissingGLFeatures)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s);
  m->SetForceFallbackReasonForTesting(vtkTetraVolumeMapper::MissingGLFeatures);
  Viewer v(m, s.Property);
  ExpectFallbackDraws(v, m, s, vtkTetraVolumeMapper::MissingGLFeatures);
}

TEST(TetraVolumeMapper, FallbackBufferLimits)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s);
  m->SetMaxTextureBufferSizeForTesting(10000); // grid16 has 24,576 tets
  Viewer v(m, s.Property);
  ExpectFallbackDraws(v, m, s, vtkTetraVolumeMapper::BufferLimits);
  EXPECT_NE(m->GetLastFallbackReason().find("24576 tets"), std::string::npos);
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

TEST(TetraVolumeMapper, CellProjectionOnRequest)
{
  tv::Scene s = Grid16();
  auto m = MakeMapper(s);
  m->SetMethod(vtkTetraVolumeMapper::CellProjection);
  Viewer v(m, s.Property);
  ExpectFallbackDraws(v, m, s, vtkTetraVolumeMapper::Requested);
}

TEST(TetraVolumeMapper, MultiBlockInputIsMerged)
{
  tv::Scene s = Grid16();
  // Two blocks, x < 0.5 and x >= 0.5 by cell centre, each with its own copy of the points.
  vtkNew<vtkIdList> left, right;
  vtkNew<vtkIdList> pts;
  for (vtkIdType c = 0; c < s.Grid->GetNumberOfCells(); ++c)
  {
    s.Grid->GetCellPoints(c, pts);
    double x = 0.0;
    for (vtkIdType k = 0; k < pts->GetNumberOfIds(); ++k)
    {
      x += s.Grid->GetPoint(pts->GetId(k))[0] / pts->GetNumberOfIds();
    }
    (x < 0.5 ? left : right)->InsertNextId(c);
  }
  vtkNew<vtkMultiBlockDataSet> mb;
  int b = 0;
  for (vtkIdList* ids : { left.Get(), right.Get() })
  {
    vtkNew<vtkExtractCells> ex;
    ex->SetInputData(s.Grid);
    ex->SetCellList(ids);
    ex->Update();
    vtkNew<vtkUnstructuredGrid> block;
    block->ShallowCopy(ex->GetOutput());
    mb->SetBlock(b++, block);
  }
  vtkNew<vtkTetraVolumeMapper> m;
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
  std::vector<float> img = Capture(m);
  std::vector<float> ref = tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
  ASSERT_EQ(img.size(), ref.size());
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("auto multiblock grid16", r);
  EXPECT_LE(r.RMSE, ExactBound);
  EXPECT_EQ(r.NaNPixels, 0);
}
