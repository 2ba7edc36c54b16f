// SPDX-License-Identifier: BSD-3-Clause
// Auto integration with a tolerance: vtkTetraIntegrationModeSelector's per-segment figures
// against random chords of the mesh (seeded), the constant-TF and spike cases, tolerance 0,
// the mapper's caching; then vtkTetraVolumeMapper on grid16 and bluntfin: the picked mode's
// image error against the reference stays within the tolerance.
#include "tvGPUTestUtils.h"
#include "tvScenes.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPreIntegrationTable.h"
#include "vtkTetraGPUVolumeMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraIntegrationModeSelector.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkColorTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <random>

namespace
{
using Selector = vtkTetraIntegrationModeSelector;

struct Model
{
  tv::Scene Scene;
  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<vtkTetraTransferFunction> TF;
};

void Load(const std::string& name, Model& m)
{
  std::string error;
  ASSERT_TRUE(tv::MakeScene(name, m.Scene, error)) << error;
  m.Mesh->SetScalarMode(m.Scene.CellScalars ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
                                            : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m.Mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  m.Mesh->SetArrayName(m.Scene.Array.c_str());
  ASSERT_TRUE(m.Mesh->Build(m.Scene.Grid));
  ASSERT_TRUE(m.TF->Build(m.Scene.Property, m.Mesh->GetScalarRange()));
}

double Error(const double a[4], const double b[4])
{
  double dc = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    dc = std::max(dc, std::fabs(a[c] - b[c]));
  }
  return dc + std::fabs(a[3] - b[3]);
}

// Random chords of random tets (two points on two different faces, uniform barycentric):
// each mode's error must stay below the selector's per-segment figure.
void CheckSegmentBounds(Model& m)
{
  vtkNew<Selector> sel;
  sel->SetMaxTableBuildWork(1e15); // estimate PreIntegrated whatever its table costs
  sel->Select(m.Mesh, m.TF, true);
  std::cout << m.Scene.Name << ": table rebuild " << sel->GetTableBuildWork()
            << " piece integrations, predicted " << sel->GetPredictedTableBuildSeconds()
            << " s, took " << sel->GetPreIntegrationTable()->GetLastBuildSeconds() << " s"
            << std::endl;
  const double eC = sel->GetSegmentError(Selector::Constant);
  const double eP = sel->GetSegmentError(Selector::PreIntegrated);
  const double eQ = sel->GetSegmentError(Selector::PartialPreIntegrated);
  std::cout << m.Scene.Name << ": segments " << sel->GetNumberOfSegments() << ", N "
            << sel->GetSegmentsPerRay() << ", " << sel->GetLastEstimateSeconds() * 1e3
            << " ms; segment error Constant " << eC << " PreIntegrated " << eP << " Partial " << eQ
            << "; image estimate Constant " << sel->GetEstimatedError(Selector::Constant)
            << " PreIntegrated " << sel->GetEstimatedError(Selector::PreIntegrated) << " Partial "
            << sel->GetEstimatedError(Selector::PartialPreIntegrated) << " ("
            << sel->GetSkipReason(Selector::PreIntegrated) << ")" << std::endl;
  ASSERT_GE(eC, 0.0);
  ASSERT_GE(eQ, 0.0);
  vtkPreIntegrationTable* table = eP >= 0.0 ? sel->GetPreIntegrationTable() : nullptr;
  std::mt19937 rng(20240617u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const vtkIdType nt = m.Mesh->GetNumberOfTets();
  const double* pts = m.Mesh->GetPoints();
  const int32_t* tets = m.Mesh->GetTets();
  const double* sc = m.Mesh->GetScalars();
  double worst[3] = { 0, 0, 0 };
  for (int trial = 0; trial < 20000; ++trial)
  {
    const vtkIdType t = std::min<vtkIdType>(nt - 1, static_cast<vtkIdType>(u(rng) * nt));
    double x[2][3], s[2];
    const int f0 = static_cast<int>(u(rng) * 4) % 4;
    const int f1 = (f0 + 1 + static_cast<int>(u(rng) * 3) % 3) % 4;
    for (int e = 0; e < 2; ++e)
    {
      // A point on face f (opposite vertex f): barycentric over the other three.
      const int f = e ? f1 : f0;
      double a = u(rng), b = u(rng);
      if (a + b > 1)
      {
        a = 1 - a;
        b = 1 - b;
      }
      const double w3[3] = { a, b, 1 - a - b };
      x[e][0] = x[e][1] = x[e][2] = 0.0;
      s[e] = 0.0;
      int k = 0;
      for (int v = 0; v < 4; ++v)
      {
        if (v == f)
        {
          continue;
        }
        const int32_t id = tets[4 * t + v];
        for (int c = 0; c < 3; ++c)
        {
          x[e][c] += w3[k] * pts[3 * id + c];
        }
        s[e] += w3[k] * (m.Mesh->HasPointScalars() ? sc[id] : sc[t]);
        ++k;
      }
    }
    const double L = std::sqrt((x[1][0] - x[0][0]) * (x[1][0] - x[0][0]) +
      (x[1][1] - x[0][1]) * (x[1][1] - x[0][1]) + (x[1][2] - x[0][2]) * (x[1][2] - x[0][2]));
    double exact[4], r[4];
    m.TF->IntegrateSegment(s[0], s[1], L, exact);
    m.TF->IntegrateSegmentConstant(s[0], s[1], L, r);
    worst[0] = std::max(worst[0], Error(exact, r));
    if (table)
    {
      table->Lookup(s[0], s[1], L, r);
      worst[1] = std::max(worst[1], Error(exact, r));
    }
    vtkPartialPreIntegrationTable::IntegrateSegment(*m.TF, s[0], s[1], L, r);
    worst[2] = std::max(worst[2], Error(exact, r));
  }
  std::cout << m.Scene.Name << ": worst random-chord error Constant " << worst[0]
            << " PreIntegrated " << worst[1] << " Partial " << worst[2] << std::endl;
  EXPECT_LE(worst[0], eC);
  if (table)
  {
    EXPECT_LE(worst[1], eP);
  }
  EXPECT_LE(worst[2], eQ);
  // The estimate exists to tell the modes apart: on a TF with structure Constant is worse.
  EXPECT_GT(eC, eQ);
  EXPECT_GT(eP, eQ);
}

vtkSmartPointer<vtkVolumeProperty> Property(
  const std::vector<std::array<double, 2>>& opacity, double lo, double hi, double unit)
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(lo, 0.2, 0.3, 0.9);
  c->AddRGBPoint(hi, 0.9, 0.6, 0.1);
  vtkNew<vtkPiecewiseFunction> o;
  for (const auto& n : opacity)
  {
    o->AddPoint(n[0], n[1]);
  }
  p->SetColor(c);
  p->SetScalarOpacity(o);
  p->SetScalarOpacityUnitDistance(unit);
  return p;
}

// A GL-free vtkTetraGPUVolumeMapper: PrepareInput resolves the integration mode.
class PrepareOnlyMapper : public vtkTetraGPUVolumeMapper
{
public:
  static PrepareOnlyMapper* New();
  vtkTypeMacro(PrepareOnlyMapper, vtkTetraGPUVolumeMapper);
  void Render(vtkRenderer*, vtkVolume*) override {}
  double GetGPUBytesPerTet() const override { return 0.0; }
  bool Prepare(vtkVolume* v) { return this->PrepareInput(v); }
};
vtkStandardNewMacro(PrepareOnlyMapper);
}

TEST(IntegrationTolerance, SegmentFiguresBoundRandomChordsGrid16)
{
  Model m;
  Load("grid16", m);
  CheckSegmentBounds(m);
}

TEST(IntegrationTolerance, SegmentFiguresBoundRandomChordsBluntfin)
{
  Model m;
  Load("bluntfin", m);
  CheckSegmentBounds(m);
}

TEST(IntegrationTolerance, ConstantTransferFunctionPicksConstantAtAnyTolerance)
{
  Model m;
  Load("grid16", m);
  const double* r = m.Mesh->GetScalarRange();
  auto p = Property({ { r[0], 0.4 }, { r[1], 0.4 } }, r[0], r[1], 1.0);
  vtkNew<vtkColorTransferFunction> c;
  c->AddRGBPoint(r[0], 0.5, 0.5, 0.5);
  c->AddRGBPoint(r[1], 0.5, 0.5, 0.5);
  p->SetColor(c);
  ASSERT_TRUE(m.TF->Build(p, r));
  vtkNew<Selector> sel;
  for (double tol : { 1e-12, 1e-6, 1e-3, 0.5 })
  {
    sel->SetTolerance(tol);
    EXPECT_EQ(sel->Select(m.Mesh, m.TF), Selector::Constant) << "tolerance " << tol;
    EXPECT_EQ(sel->GetEstimatedError(Selector::Constant), 0.0);
  }
}

TEST(IntegrationTolerance, NarrowSpikeRejectsConstantAtATightTolerance)
{
  Model m;
  Load("grid16", m);
  const double* r = m.Mesh->GetScalarRange();
  const double mid = 0.5 * (r[0] + r[1]), w = 0.01 * (r[1] - r[0]);
  auto p =
    Property({ { r[0], 0.0 }, { mid - w, 0.0 }, { mid, 0.9 }, { mid + w, 0.0 }, { r[1], 0.0 } },
      r[0], r[1], 0.5);
  ASSERT_TRUE(m.TF->Build(p, r));
  vtkNew<Selector> sel;
  sel->SetTolerance(1e-3);
  const int mode = sel->Select(m.Mesh, m.TF);
  std::cout << "spike: picked " << mode << ", Constant estimate "
            << sel->GetEstimatedError(Selector::Constant) << ", segment error "
            << sel->GetSegmentError(Selector::Constant) << std::endl;
  EXPECT_NE(mode, Selector::Constant);
  EXPECT_GT(sel->GetEstimatedError(Selector::Constant), 1e-3);
  // The spike is missed entirely by a segment whose ends lie outside it: the sampled
  // per-segment error is of the order of the spike's own opacity.
  EXPECT_GT(sel->GetSegmentError(Selector::Constant), 0.1);
  // The picked mode's estimate meets the tolerance.
  EXPECT_LE(sel->GetEstimatedError(mode), 1e-3);
  // At a tolerance of 1 every mode qualifies: the cheapest is taken.
  sel->SetTolerance(1.0);
  EXPECT_EQ(sel->Select(m.Mesh, m.TF), Selector::Constant);
}

TEST(IntegrationTolerance, MapperToleranceZeroKeepsTodaysChoiceAndCaches)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", s, error)) << error;
  vtkNew<PrepareOnlyMapper> m;
  m->SetInputData(s.Grid);
  m->SetScalarModeToUsePointFieldData();
  m->SelectScalarArray(s.Array.c_str());
  m->SetIntegrationMode(vtkTetraGPUVolumeMapper::Auto);
  vtkNew<vtkVolume> v;
  v->SetProperty(s.Property);
  ASSERT_TRUE(m->Prepare(v));
  EXPECT_EQ(m->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::Exact); // tolerance 0: as before
  EXPECT_EQ(m->GetLastEstimatedError(), -1.0);
  EXPECT_EQ(m->GetIntegrationModeSelector()->GetNumberOfEstimates(), 0);

  m->SetIntegrationTolerance(1.0); // anything qualifies: Constant
  ASSERT_TRUE(m->Prepare(v));
  EXPECT_EQ(m->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::Constant);
  EXPECT_GE(m->GetLastEstimatedError(), 0.0);
  EXPECT_EQ(m->GetIntegrationModeSelector()->GetNumberOfEstimates(), 1);
  ASSERT_TRUE(m->Prepare(v)); // nothing changed: no new estimate
  EXPECT_EQ(m->GetIntegrationModeSelector()->GetNumberOfEstimates(), 1);

  m->SetIntegrationTolerance(1e-9); // only Exact meets it on this TF
  ASSERT_TRUE(m->Prepare(v));
  EXPECT_EQ(m->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::Exact);
  EXPECT_EQ(m->GetIntegrationModeSelector()->GetNumberOfEstimates(), 2);

  // A TF edit re-estimates.
  s.Property->GetScalarOpacity()->AddPoint(
    0.5 * (m->GetMesh()->GetScalarRange()[0] + m->GetMesh()->GetScalarRange()[1]), 0.5);
  ASSERT_TRUE(m->Prepare(v));
  EXPECT_EQ(m->GetIntegrationModeSelector()->GetNumberOfEstimates(), 3);

  m->SetIntegrationMode(vtkTetraGPUVolumeMapper::PreIntegrated); // explicit modes are kept
  ASSERT_TRUE(m->Prepare(v));
  EXPECT_EQ(m->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::PreIntegrated);
  EXPECT_EQ(m->GetLastEstimatedError(), -1.0);
}

namespace
{
struct Outcome
{
  int Mode = -1;
  double Estimate = -1.0;
  vtkTetraImageMetrics::Result Metrics;
};

// vtkTetraVolumeMapper with Auto integration and `tolerance` on pose 0 of the scene, against
// the reference: the promise is that the image error stays within the tolerance.
Outcome RenderWithTolerance(const tv::Scene& s, vtkVolumeProperty* property, double tolerance)
{
  Outcome out;
  vtkNew<vtkTetraVolumeMapper> m;
  m->SetInputData(s.Grid);
  tv::SelectSceneArray(s, m);
  m->CaptureFloatImageOn();
  m->SetIntegrationTolerance(tolerance);
  m->AllowSoftwareGLOn(); // the GPU ray caster's modes, on llvmpipe too
  tvtest::Viewer v(m, property);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
  vtkOpenGLTetraRayCastMapper* rc = m->GetRayCastMapper();
  out.Mode = rc->GetLastIntegrationMode();
  out.Estimate = rc->GetLastEstimatedError();
  std::vector<float> img = tvtest::Capture(m);
  std::vector<float> ref =
    tvtest::Reference(s.Grid, s.Array, s.CellScalars, property, v.Renderer->GetActiveCamera());
  EXPECT_EQ(img.size(), ref.size());
  if (img.size() != ref.size() || img.empty())
  {
    return out;
  }
  out.Metrics = vtkTetraImageMetrics::Compare(img.data(), ref.data(), tvtest::Size * tvtest::Size);
  std::cout << s.Name << " tolerance " << tolerance << ": picked "
            << vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(out.Mode) << ", estimate "
            << out.Estimate << " (Constant "
            << rc->GetIntegrationModeSelector()->GetEstimatedError(Selector::Constant)
            << ", PreIntegrated "
            << rc->GetIntegrationModeSelector()->GetEstimatedError(Selector::PreIntegrated) << " "
            << rc->GetIntegrationModeSelector()->GetSkipReason(Selector::PreIntegrated) << ", "
            << rc->GetIntegrationModeSelector()->GetLastEstimateSeconds() * 1e3 << " ms); ";
  tvtest::Print("image vs reference", out.Metrics);
  EXPECT_GE(out.Estimate, 0.0);
  EXPECT_LE(out.Estimate, tolerance);
  EXPECT_LE(out.Metrics.MaxAbs, tolerance) << "the image error exceeds the tolerance";
  EXPECT_EQ(out.Metrics.NaNPixels, 0);
  return out;
}

// A smooth TF (no spike): three opacity nodes, a colour ramp, over the scene's range.
vtkSmartPointer<vtkVolumeProperty> SmoothProperty(const tv::Scene& s)
{
  vtkNew<vtkTetraMesh> mesh;
  EXPECT_TRUE(tv::BuildSceneMesh(s, mesh));
  const double lo = mesh->GetScalarRange()[0], hi = mesh->GetScalarRange()[1];
  // Half the mesh's radius as the unit distance (five times the scene's own): thin enough
  // that each of the three tolerances below has its own cheapest mode.
  return Property({ { lo, 0.0 }, { 0.5 * (lo + hi), 0.3 }, { hi, 0.1 } }, lo, hi,
    5.0 * s.Property->GetScalarOpacityUnitDistance());
}

tv::Scene Scene(const std::string& name)
{
  tv::Scene s;
  std::string error;
  EXPECT_TRUE(tv::MakeScene(name, s, error)) << error;
  return s;
}

/// The smooth TF at tolerances 0.5, 0.05 and 1/255 and the scene's TF at 1/255 pick Constant,
/// PreIntegrated, PartialPreIntegrated and PartialPreIntegrated, each image within its
/// tolerance (RenderWithTolerance asserts that).
void ExpectModesPicked(const char* name)
{
  tv::Scene s = Scene(name);
  auto smooth = SmoothProperty(s);
  EXPECT_EQ(RenderWithTolerance(s, smooth, 0.5).Mode, vtkTetraGPUVolumeMapper::Constant);
  EXPECT_EQ(RenderWithTolerance(s, smooth, 0.05).Mode, vtkTetraGPUVolumeMapper::PreIntegrated);
  EXPECT_EQ(RenderWithTolerance(s, smooth, 1.0 / 255.0).Mode,
    vtkTetraGPUVolumeMapper::PartialPreIntegrated);
  EXPECT_EQ(RenderWithTolerance(s, s.Property, 1.0 / 255.0).Mode,
    vtkTetraGPUVolumeMapper::PartialPreIntegrated);
}
}

// Measured on llvmpipe (Mesa 22.3), 128x128, pose 0 (estimate -> image max_abs):
//   smooth TF, tolerance 0.5:   Constant,      0.154   -> 0.0023
//   smooth TF, tolerance 0.05:  PreIntegrated, 0.031   -> 0.0037
//   smooth TF, tolerance 1/255: Partial,       1.1e-5  -> 1.3e-6
//   scene TF (spike), 1/255:    Partial,       5.5e-5  -> 1.1e-6 (Constant's estimate 1)
TEST(IntegrationToleranceGPU, Grid16)
{
  ExpectModesPicked("grid16");
}

// Measured as above:
//   smooth TF, tolerance 0.5:   Constant,      0.18    -> 0.00027
//   smooth TF, tolerance 0.05:  PreIntegrated, 0.039   -> 0.00079
//   smooth TF, tolerance 1/255: Partial,       2.9e-5  -> 4.9e-6
//   scene TF (spike), 1/255:    Partial,       1.1e-4  -> 5.3e-6
TEST(IntegrationToleranceGPU, Bluntfin)
{
  ExpectModesPicked("bluntfin");
}

// The estimate's cost on the largest standard scene (616,050 tets): a few thousand sampled
// tets, so it does not grow with the mesh. The scene's TF has a narrow spike: Constant is
// rejected at 1/255 and its table is too costly to rebuild on every edit.
TEST(IntegrationTolerance, LoxpostCost)
{
  Model m;
  Load("loxpost", m);
  vtkNew<Selector> sel;
  sel->SetTolerance(1.0 / 255.0);
  const int mode = sel->Select(m.Mesh, m.TF);
  std::cout << "loxpost (" << m.Mesh->GetNumberOfTets() << " tets): picked " << mode << " in "
            << sel->GetLastEstimateSeconds() * 1e3 << " ms, " << sel->GetNumberOfSegments()
            << " segments; estimates Constant " << sel->GetEstimatedError(Selector::Constant)
            << " PreIntegrated " << sel->GetEstimatedError(Selector::PreIntegrated) << " ("
            << sel->GetSkipReason(Selector::PreIntegrated) << ") Partial "
            << sel->GetEstimatedError(Selector::PartialPreIntegrated) << std::endl;
  EXPECT_NE(mode, Selector::Constant);
  EXPECT_LE(sel->GetEstimatedError(mode), 1.0 / 255.0);
  sel->Select(m.Mesh, m.TF, true);
  std::cout << "loxpost, every mode estimated: " << sel->GetLastEstimateSeconds() * 1e3
            << " ms; PreIntegrated " << sel->GetEstimatedError(Selector::PreIntegrated)
            << std::endl;
}
