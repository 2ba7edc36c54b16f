// SPDX-License-Identifier: BSD-3-Clause
// Deformed FEA meshes (the stability scenes tangled, crumpled, layers100): the scene builders
// produce what they are named for (inverted and overlapping tets, more boundary layers than
// MaxLayers); a folded face is no connection and overlapping tets add up (the reference's
// definition, checked on two tets); the ray caster, cell projection and vtkTetraVolumeMapper
// agree with the reference on every scene; the ray caster integrates each ray's tets once
// (its summed segment length equals the reference's, multiplicity included) and goes on
// past MaxLayers instead of cutting the image.
#include "tvGPUTestUtils.h"
#include "tvReferenceTestUtils.h"
#include "tvScenes.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{
using tvtest::Capture;
using tvtest::Print;
using tvtest::Size;
using tvtest::Viewer;

// The accuracy target for every method on these scenes: rmse within 1/255.
constexpr double Bound = 1.0 / 255.0;

vtkSmartPointer<vtkTetraMesh> MeshOf(const tv::Scene& s)
{
  auto m = vtkSmartPointer<vtkTetraMesh>::New();
  EXPECT_TRUE(tv::BuildSceneMesh(s, m));
  return m;
}

tv::Scene Make(const char* name)
{
  tv::Scene s;
  std::string e;
  EXPECT_TRUE(tv::MakeScene(name, s, e)) << e;
  return s;
}

// Boundary layers a ray enters: runs of the reference's segments that start where no
// earlier segment ends.
int LayersAlong(vtkTetraReferenceRenderer* ref, const double o[3], const double d[3])
{
  std::vector<vtkTetraReferenceRenderer::RaySegment> segs;
  double rgba[4];
  ref->TraceRay(o, d, 0.0, 1.0, &segs, rgba);
  int layers = 0;
  double prevEnd = -1.0;
  for (const auto& g : segs)
  {
    if (std::abs(g.T0 - prevEnd) > 1e-12)
    {
      ++layers;
    }
    prevEnd = g.T1;
  }
  return layers;
}
}

TEST(DeformedMeshes, ScenesHaveTheirDefects)
{
  for (const char* name : { "tangled", "crumpled" })
  {
    auto s = Make(name);
    auto m = MeshOf(s);
    const auto& r = m->GetReport();
    std::cout << name << ": " << m->GetNumberOfTets() << " tets, " << r.Summary() << std::endl;
    EXPECT_GT(r.NonTetraCells, 0) << name << ": hexahedra, split by the mixed-cell path";
    EXPECT_GT(r.InvertedTets, 0) << name;
    EXPECT_GT(r.FoldedFaces, 0) << name;
    EXPECT_GT(r.OverlappingTets, 0) << name;
    EXPECT_TRUE(m->HasOverlaps()) << name;
  }
  // layers100: a ray through the middle of the stack enters more boundary layers than the
  // ray caster's default MaxLayers.
  auto s = Make("layers100");
  auto m = MeshOf(s);
  EXPECT_EQ(m->GetReport().FoldedFaces, 0);
  EXPECT_FALSE(m->HasOverlaps());
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(m);
  ref->SetProperty(s.Property);
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(s.Pose(0), cam);
  double o[3], d[3];
  tvtest::NearFarRay(cam, Size, Size, Size / 2, Size / 2, o, d);
  vtkNew<vtkOpenGLTetraRayCastMapper> rc;
  const int layers = LayersAlong(ref, o, d);
  std::cout << "layers100: " << layers << " layers on the centre ray, MaxLayers "
            << rc->GetMaxLayers() << std::endl;
  EXPECT_GT(layers, rc->GetMaxLayers());
}

TEST(DeformedMeshes, FoldedFaceIsNoConnectionAndOverlapsAdd)
{
  // Two tets on the same side of their shared face (a fold): the face is boundary on both
  // sides, and a ray through both gets both segments, each over its own tet's span.
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(0, 1, 0);
  pts->InsertNextPoint(0.2, 0.2, 1.0); // apex of A
  pts->InsertNextPoint(0.3, 0.3, 0.6); // apex of B, inverted in input order
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  vtkIdType a[4] = { 0, 1, 2, 3 }, b[4] = { 0, 2, 1, 4 };
  g->InsertNextCell(VTK_TETRA, 4, a);
  g->InsertNextCell(VTK_TETRA, 4, b);
  vtkNew<vtkDoubleArray> f;
  f->SetName("scalar");
  for (int k = 0; k < 5; ++k)
    f->InsertNextValue(1.0);
  g->GetPointData()->SetScalars(f);
  vtkNew<vtkTetraMesh> m;
  m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  m->SetArrayName("scalar");
  ASSERT_TRUE(m->Build(g));
  EXPECT_EQ(m->GetReport().InvertedTets, 1);
  EXPECT_EQ(m->GetReport().FoldedFaces, 1);
  EXPECT_EQ(m->GetReport().OverlappingTets, 2);
  EXPECT_EQ(m->GetReport().BoundaryFaces, 8);
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(m->GetNeighbors()[k], -1);
  // A vertical ray at (0.25, 0.25): in A over z in [0, 1 - ...], in B over [0, 0.6 * ...].
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 1, 1, 1);
  ctf->AddRGBPoint(2.0, 1, 1, 1);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(0.0, 0.5);
  pwf->AddPoint(2.0, 0.5);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(ctf);
  prop->SetScalarOpacity(pwf);
  prop->SetScalarOpacityUnitDistance(1.0);
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(m);
  ref->SetProperty(prop);
  for (int dir : { -1, 1 })
  {
    const double o[3] = { 0.25, 0.25, dir < 0 ? 2.0 : -1.0 }, d[3] = { 0, 0, dir * 3.0 };
    std::vector<vtkTetraReferenceRenderer::RaySegment> segs;
    double rgba[4];
    EXPECT_TRUE(ref->TraceRay(o, d, 0.0, 1.0, &segs, rgba));
    // Height of each tet above (0.25, 0.25): its base is z = 0, its top the lowest of the
    // three side planes (through two base corners and the apex) over that point.
    auto height = [](const double apex[3])
    {
      const double base[3][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } };
      double h = 1e300;
      for (int e = 0; e < 3; ++e)
      {
        const double* a = base[e];
        const double* b = base[(e + 1) % 3];
        const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
        const double v[3] = { apex[0] - a[0], apex[1] - a[1], apex[2] - a[2] };
        const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
          u[0] * v[1] - u[1] * v[0] };
        const double z = -(n[0] * (0.25 - a[0]) + n[1] * (0.25 - a[1])) / n[2];
        if (z > 0)
          h = std::min(h, z);
      }
      return h;
    };
    const double pa[3] = { 0.2, 0.2, 1.0 }, pb[3] = { 0.3, 0.3, 0.6 };
    const double la = height(pa), lb = height(pb);
    ASSERT_EQ(segs.size(), 2u);
    EXPECT_NE(segs[0].Tet, segs[1].Tet) << "each tet its own segment";
    double total = 0.0;
    for (const auto& sg : segs)
      total += (sg.T1 - sg.T0) * 3.0;
    EXPECT_NEAR(total, la + lb, 1e-6) << "direction " << dir; // float points
    // Constant TF: alpha = 1 - exp(-tau (la + lb)), whatever the order.
    EXPECT_NEAR(rgba[3], 1.0 - std::exp(-0.5 * (la + lb)), 1e-6);
  }
}

namespace
{
void Select(vtkUnstructuredGridVolumeMapper* m, const tv::Scene& s)
{
  m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SelectScalarArray(s.Array.c_str());
  m->SetInputData(s.Grid);
}

// The summed segment length of the reference's walk of each pixel (multiplicity included).
std::vector<double> ReferenceLengths(const tv::Scene& s, vtkCamera* cam)
{
  auto m = MeshOf(s);
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(m);
  ref->SetProperty(s.Property);
  std::vector<double> out(Size * Size, 0.0);
  for (int j = 0; j < Size; ++j)
  {
    for (int i = 0; i < Size; ++i)
    {
      double o[3], d[3], rgba[4];
      tvtest::NearFarRay(cam, Size, Size, i, j, o, d);
      std::vector<vtkTetraReferenceRenderer::RaySegment> segs;
      ref->TraceRay(o, d, 0.0, 1.0, &segs, rgba);
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (const auto& g : segs)
        out[j * Size + i] += (g.T1 - g.T0) * len;
    }
  }
  return out;
}

class DeformedScene : public ::testing::TestWithParam<const char*>
{
};
}

TEST_P(DeformedScene, RayCasterMatchesReference)
{
  auto s = Make(GetParam());
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  Select(m, s);
  m->CaptureFloatImageOn();
  m->CollectStatisticsOn();
  m->SetEarlyTerminationAlpha(1.0); // walk every ray to the end: the lengths compare
  Viewer v(m, s.Property);
  for (int k = 0; k < 2; ++k)
  {
    v.Render(s.Pose(k));
    auto img = Capture(m);
    auto ref = tvtest::Reference(s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera());
    ASSERT_EQ(img.size(), ref.size());
    auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
    Print((std::string(GetParam()) + " rc-exact, view " + std::to_string(k)).c_str(), r);
    EXPECT_LE(r.RMSE, Bound);
    EXPECT_EQ(r.NaNPixels, 0);
    EXPECT_EQ(m->GetStepBoundHits(), 0);
    EXPECT_FALSE(m->GetLayersTruncated());
    // The walk bound: each tet segment integrated once. Per pixel the summed length of the
    // walked segments equals the reference's (multiplicity included), to float rounding.
    const auto want = ReferenceLengths(s, v.Renderer->GetActiveCamera());
    const auto& got = m->GetLastSegmentLengths();
    ASSERT_EQ(got.size(), want.size());
    double worst = 0.0, longest = 0.0;
    int off = 0;
    for (size_t p = 0; p < want.size(); ++p)
    {
      const double e = std::abs(got[p] - want[p]);
      worst = std::max(worst, e);
      longest = std::max(longest, want[p]);
      off += e > 1e-3 * std::max(1.0, want[p]) ? 1 : 0;
    }
    std::cout << "  summed length: worst |rc - reference| " << worst << " (longest " << longest
              << "), pixels off by > 1e-3: " << off << "; steps " << m->GetLastStatistics().Steps
              << ", layers " << m->GetLastLayers() << std::endl;
    // A few pixels may meet an edge exactly, where float and double walks part.
    EXPECT_LE(off, Size * Size / 500);
  }
}

TEST_P(DeformedScene, CellProjectionAndAutoMatchReference)
{
  auto s = Make(GetParam());
  vtkNew<vtkOpenGLCellProjectionMapper> cp;
  vtkNew<vtkTetraVolumeMapper> au;
  Select(cp, s);
  Select(au, s);
  cp->CaptureFloatImageOn();
  au->CaptureFloatImageOn();
  Viewer vc(cp, s.Property), va(au, s.Property);
  for (int k = 0; k < 2; ++k)
  {
    vc.Render(s.Pose(k));
    va.Render(s.Pose(k));
    auto ref =
      tvtest::Reference(s.Grid, s.Array, false, s.Property, vc.Renderer->GetActiveCamera());
    for (int which = 0; which < 2; ++which)
    {
      auto img = which == 0 ? Capture(cp) : Capture(au);
      ASSERT_EQ(img.size(), ref.size()) << which;
      auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
      Print((std::string(GetParam()) + (which == 0 ? " cp-exact" : " auto") + ", view " +
              std::to_string(k))
              .c_str(),
        r);
      EXPECT_LE(r.RMSE, Bound);
      EXPECT_EQ(r.NaNPixels, 0);
    }
  }
  const int last = au->GetLastMethod();
  std::cout << GetParam() << " auto: "
            << (last == vtkTetraVolumeMapper::RayCast
                   ? "ray casting"
                   : (last == vtkTetraVolumeMapper::CPURayCast ? "CPU ray casting"
                                                               : "cell projection"))
            << (au->GetLastFallbackReason().empty() ? "" : " (" + au->GetLastFallbackReason() + ")")
            << std::endl;
}

TEST_P(DeformedScene, CellProjectionLayersMatchReference)
{
  // Overlapping meshes through per-pixel layers: within rmse 1/255 of the reference at
  // 128x128 on both views, no NaN, every fragment in a layer it was linked into.
  auto s = Make(GetParam());
  vtkNew<vtkOpenGLCellProjectionMapper> cp;
  Select(cp, s);
  cp->CaptureFloatImageOn();
  Viewer v(cp, s.Property);
  for (int k = 0; k < 2; ++k)
  {
    v.Render(s.Pose(k));
    auto img = Capture(cp);
    auto ref = tvtest::Reference(s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera());
    ASSERT_EQ(img.size(), ref.size());
    auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
    Print((std::string(GetParam()) + " cp-exact layers, view " + std::to_string(k)).c_str(), r);
    std::cout << "  layers " << cp->GetLastLayers() << ", fragments " << cp->GetLastFragments()
              << ", pool " << cp->GetLastFragmentPoolCapacity() << ", grown "
              << cp->GetLastFragmentPoolGrown() << ", bands " << cp->GetLastFragmentBands()
              << ", longest list " << cp->GetLastMaxFragmentsPerPixel() << ", orphans "
              << cp->GetLastOrphanFragments() << std::endl;
    EXPECT_EQ(cp->GetLastLayers(), std::string(GetParam()) != "layers100");
    EXPECT_LE(r.RMSE, Bound);
    EXPECT_EQ(r.NaNPixels, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, DeformedScene,
  ::testing::Values("tangled", "crumpled", "layers100"),
  [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

TEST(DeformedMeshes, LayerBoundGoesOnInFurtherPasses)
{
  // layers100 with MaxLayers 8: the frame goes on past the bound (flagged, warned once), and
  // the image is the full one.
  auto s = Make("layers100");
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  Select(m, s);
  m->CaptureFloatImageOn();
  m->SetMaxLayers(8);
  Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  EXPECT_TRUE(m->GetLayerBoundHit());
  EXPECT_FALSE(m->GetLayersTruncated());
  EXPECT_GE(m->GetLastLayers(), 100);
  auto img = Capture(m);
  auto ref = tvtest::Reference(s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera());
  ASSERT_EQ(img.size(), ref.size());
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("layers100, MaxLayers 8", r);
  EXPECT_LE(r.RMSE, Bound);
}

TEST_P(DeformedScene, OnePassWalkMatchesThePeel)
{
  // The walk that finds every layer's entry in the boundary faces' BVH (one screen pass) and
  // the entry pass with one depth-peel pass per layer give the same image and layer count.
  auto s = Make(GetParam());
  vtkNew<vtkOpenGLTetraRayCastMapper> bvh, peel;
  for (auto* m : { bvh.Get(), peel.Get() })
  {
    Select(m, s);
    m->CaptureFloatImageOn();
    m->SetMaxLayers(4096); // no warning for layers100
  }
  EXPECT_TRUE(bvh->GetBVHReentry()); // the default
  peel->BVHReentryOff();
  Viewer vb(bvh, s.Property), vp(peel, s.Property);
  for (int k = 0; k < 2; ++k)
  {
    vb.Render(s.Pose(k));
    vp.Render(s.Pose(k));
    auto a = Capture(bvh);
    auto b = Capture(peel);
    ASSERT_EQ(a.size(), b.size());
    auto r = vtkTetraImageMetrics::Compare(a.data(), b.data(), Size * Size);
    Print((std::string(GetParam()) + " one pass vs peel, view " + std::to_string(k)).c_str(), r);
    std::cout << "  layers: one pass " << bvh->GetLastLayers() << ", peel " << peel->GetLastLayers()
              << std::endl;
    // The crossing tests differ only on pixels through an edge of the boundary (the BVH's
    // is watertight on the face's own edges, the rasterizer's on the screen's).
    EXPECT_LE(r.RMSE, 0.5 * Bound);
    EXPECT_EQ(r.NaNPixels, 0);
    EXPECT_EQ(bvh->GetStepBoundHits(), 0);
    EXPECT_EQ(bvh->GetLastLayers(), peel->GetLastLayers());
    EXPECT_FALSE(bvh->GetLayersTruncated());
  }
}

TEST(DeformedMeshes, AutoDecidesOnLayersBeforeTheFirstFrame)
{
  // layers100 (no overlapping tets, more layers than MaxLayers): the estimate from the
  // boundary faces sends the very first frame to cell projection, with the reason; tangled
  // (overlapping tets, fewer layers) keeps ray casting.
  auto s = Make("layers100");
  vtkNew<vtkTetraVolumeMapper> au;
  Select(au, s);
  au->CaptureFloatImageOn();
  au->AllowSoftwareGLOn(); // the GPU rules, on llvmpipe too
  Viewer v(au, s.Property);
  v.Render(s.Pose(0));
  EXPECT_EQ(au->GetLastMethod(), vtkTetraVolumeMapper::CellProjection);
  EXPECT_EQ(au->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::LayerBound);
  std::cout << "layers100 auto, first frame: " << au->GetLastFallbackReason() << std::endl;
  EXPECT_NE(
    au->GetLastFallbackReason().find("estimated before the first frame"), std::string::npos);
  EXPECT_EQ(au->GetRayCastMapper()->GetLastLayers(), 0); // the ray caster never ran
  const int estimate = au->GetRayCastMapper()->EstimateLayers(v.Renderer, v.Volume);
  EXPECT_GT(estimate, au->GetRayCastMapper()->GetMaxLayers());
  EXPECT_LE(estimate, 2 * 100); // 100 layers, each entered once by a ray (once more at a seam)
  auto img = Capture(au);
  auto ref = tvtest::Reference(s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera());
  ASSERT_EQ(img.size(), ref.size());
  EXPECT_LE(vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size).RMSE, Bound);

  auto t = Make("tangled");
  vtkNew<vtkTetraVolumeMapper> at;
  Select(at, t);
  at->AllowSoftwareGLOn();
  Viewer vt(at, t.Property);
  vt.Render(t.Pose(0));
  EXPECT_EQ(at->GetLastMethod(), vtkTetraVolumeMapper::RayCast);
}
