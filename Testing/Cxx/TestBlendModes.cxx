// SPDX-License-Identifier: BSD-3-Clause
// Blend modes (tvBlendModes.h): the per-segment kernels against closed forms and quadrature,
// the reference renderer on a slab with s = z against the modes' closed forms, the CPU and GPU
// ray casters and cell projection against the reference per mode (cell projection also on the
// slab's closed forms), and "unsupported" where a method does not draw a mode.
#include "tvBlendModes.h"
#include "tvBumpyBox.h"
#include "tvCPUTestUtils.h"
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"
#include "tvReferenceTestUtils.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkTetraVolumeMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace
{
using tvtest::AimAtTheBox;
using tvtest::BumpyBox;
using tvtest::BumpyProperty;

// Colour blue -> red and opacity a0 -> a1 over [lo, hi]; unit distance u.
vtkSmartPointer<vtkVolumeProperty> RampProperty(
  double lo, double hi, double a0, double a1, double u = 1.0)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(lo, 0, 0, 1);
  ctf->AddRGBPoint(hi, 1, 0, 0);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(lo, a0);
  pwf->AddPoint(hi, a1);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(u);
  return p;
}

tv::blend::Params MakeParams(int mode, double u, double r0, double r1)
{
  tv::blend::Params p;
  p.Mode = mode;
  p.UnitDistance = u;
  p.ScalarRange[0] = r0;
  p.ScalarRange[1] = r1;
  return p;
}

// Composite midpoint rule with n steps of f on [a, b].
template <typename F>
double Midpoint(F f, double a, double b, int n)
{
  double sum = 0.0;
  const double h = (b - a) / n;
  for (int i = 0; i < n; ++i)
  {
    sum += f(a + (i + 0.5) * h);
  }
  return sum * h;
}

// The pixel of the ray origin + t dir (t in [0, 1]) by the reference in `mode`.
void RefPixel(tvtest::RefSetup& r, int mode, const double o[3], const double d[3], double rgba[4])
{
  r.Ref->SetBlendMode(mode);
  ASSERT_TRUE(r.Ref->TraceRay(o, d, 0.0, 1.0, nullptr, rgba));
}
} // namespace

TEST(BlendKernel, ModeValuesAreVTKs)
{
  EXPECT_EQ(tv::blend::Composite, 0);
  EXPECT_EQ(tv::blend::Maximum, 1);
  EXPECT_EQ(tv::blend::Minimum, 2);
  EXPECT_EQ(tv::blend::Average, 3);
  EXPECT_EQ(tv::blend::Additive, 4);
  EXPECT_TRUE(tv::blend::IsSupported(4));
  EXPECT_FALSE(tv::blend::IsSupported(5)); // VTK's ISOSURFACE_BLEND
  EXPECT_FALSE(tv::blend::IsSupported(-1));
}

TEST(BlendKernel, LinearProductIntegralIsExact)
{
  // f = 1 + 2t, g = 3 - t on [0, 2]: int (3 + 5t - 2t^2) dt = 6 + 10 - 16/3.
  EXPECT_NEAR(tv::blend::LinearProductIntegral(1, 5, 3, 1, 2.0), 16.0 - 16.0 / 3.0, 1e-14);
  // Against midpoint quadrature for arbitrary ends.
  const double f0 = 0.3, f1 = -0.7, g0 = 1.9, g1 = 0.4, L = 1.7;
  const double q = Midpoint(
    [&](double t)
    {
      const double u = t / L;
      return (f0 + (f1 - f0) * u) * (g0 + (g1 - g0) * u);
    },
    0.0, L, 20000);
  EXPECT_NEAR(tv::blend::LinearProductIntegral(f0, f1, g0, g1, L), q, 1e-8);
}

TEST(BlendKernel, SegmentIntegralMatchesQuadratureAcrossNodes)
{
  auto prop = BumpyProperty();
  vtkNew<vtkTetraTransferFunction> tf;
  const double range[2] = { -0.2, 1.3 };
  ASSERT_TRUE(tf->Build(prop, range));
  const tv::blend::Params p = MakeParams(tv::blend::Additive, 0.7, range[0], range[1]);
  std::vector<tv::LinearPiece> pieces;
  const double cases[][3] = { { 0.05, 0.95, 0.8 }, { 0.9, 0.1, 2.0 }, { 0.31, 0.33, 0.01 },
    { -0.1, 0.2, 1.0 }, { 0.6, 0.6, 0.5 } };
  for (const auto& c : cases)
  {
    const double sf = c[0], sb = c[1], L = c[2];
    const double q = Midpoint(
      [&](double t)
      {
        const double s = sf + (sb - sf) * t / L;
        double rgb[3], tau;
        tf->Evaluate(s, rgb, tau);
        return tau * tv::blend::Normalized(p, s);
      },
      0.0, L, 200000);
    EXPECT_NEAR(tv::blend::SegmentIntegral(*tf, p, sf, sb, L, pieces), q, 1e-8 * (1 + q))
      << sf << " -> " << sb << " over " << L;
  }
}

TEST(BlendKernel, ResolveMapsEachMode)
{
  auto prop = RampProperty(0.0, 1.0, 0.1, 0.5, 2.0);
  vtkNew<vtkTetraTransferFunction> tf;
  const double range[2] = { 0.0, 1.0 };
  ASSERT_TRUE(tf->Build(prop, range));
  std::vector<tv::LinearPiece> pieces;
  for (int mode = tv::blend::Maximum; mode <= tv::blend::Additive; ++mode)
  {
    const tv::blend::Params p = MakeParams(mode, 2.0, 0.0, 1.0);
    tv::blend::Accumulator acc;
    double rgba[4];
    tv::blend::Resolve(*tf, p, acc, rgba);
    EXPECT_EQ(rgba[3], 0.0) << "a ray that meets no volume stays transparent";
    // Two segments, s: 0.25 -> 0.75 over 1, then 0.75 -> 0.5 over 0.5.
    tv::blend::AccumulateSegment(*tf, p, 0.25, 0.75, 1.0, acc, pieces);
    tv::blend::AccumulateSegment(*tf, p, 0.75, 0.5, 0.5, acc, pieces);
    tv::blend::AccumulateSegment(*tf, p, NAN, 0.5, 0.5, acc, pieces); // skipped
    tv::blend::Resolve(*tf, p, acc, rgba);
    EXPECT_DOUBLE_EQ(acc.Length, 1.5);
    // otf(s) = 0.1 + 0.4 s, n(s) = s: int otf n over each piece in closed form.
    auto F = [](double s) { return 0.05 * s * s + 0.4 * s * s * s / 3.0; }; // int otf(s) s ds
    const double I = (F(0.75) - F(0.25)) / 0.5 * 1.0 + (F(0.75) - F(0.5)) / 0.25 * 0.5;
    if (mode == tv::blend::Maximum || mode == tv::blend::Minimum)
    {
      const double s = mode == tv::blend::Maximum ? 0.75 : 0.25;
      const double a = 0.1 + 0.4 * s;
      EXPECT_NEAR(rgba[0], s * a, 1e-12);
      EXPECT_NEAR(rgba[1], 0.0, 1e-12);
      EXPECT_NEAR(rgba[2], (1 - s) * a, 1e-12);
      EXPECT_NEAR(rgba[3], a, 1e-12);
    }
    else
    {
      const double g = mode == tv::blend::Average ? I / 1.5 : I / 2.0;
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_NEAR(rgba[k], g, 1e-12) << tv::blend::ModeName(mode);
      }
      EXPECT_EQ(rgba[3], 1.0);
    }
  }
}

// A unit cube of tets with s = z (scaled to [lo, hi]); rays along z and oblique.
TEST(BlendReference, SlabClosedForms)
{
  const double lo = 0.2, hi = 0.4;
  auto g = tvtest::Box(tvtest::Unit, 3, [&](const double* x) { return lo + (hi - lo) * x[2]; });
  auto prop = RampProperty(lo, hi, 0.1, 0.5, 0.5);
  tvtest::RefSetup r(g, prop);
  const double o[3] = { 0.4, 0.55, -1.0 }, d[3] = { 0.0, 0.0, 3.0 };
  double rgba[4];
  // MIP: the TF at the slab's largest scalar; MinIP at the smallest.
  RefPixel(r, tv::blend::Maximum, o, d, rgba);
  EXPECT_NEAR(rgba[0], 0.5, 1e-12);
  EXPECT_NEAR(rgba[2], 0.0, 1e-12);
  EXPECT_NEAR(rgba[3], 0.5, 1e-12);
  RefPixel(r, tv::blend::Minimum, o, d, rgba);
  EXPECT_NEAR(rgba[0], 0.0, 1e-12);
  EXPECT_NEAR(rgba[2], 0.1, 1e-12);
  EXPECT_NEAR(rgba[3], 0.1, 1e-12);
  // n = z along the ray: int_0^1 (0.1 + 0.4 z) z dz = 0.05 + 0.4 / 3.
  const double I = 0.05 + 0.4 / 3.0;
  RefPixel(r, tv::blend::Average, o, d, rgba);
  EXPECT_NEAR(rgba[0], I, 1e-12); // average = integral / length (length 1)
  EXPECT_NEAR(rgba[1], I, 1e-12);
  EXPECT_EQ(rgba[3], 1.0);
  RefPixel(r, tv::blend::Additive, o, d, rgba);
  EXPECT_NEAR(rgba[0], I / 0.5, 1e-12); // (1 / unit distance) int otf n
  EXPECT_EQ(rgba[3], 1.0);
  // Oblique through the bottom and top faces: the chord is longer by 1 / cos; the average
  // (a mean over the length) is unchanged, the additive sum grows with the chord.
  const double o2[3] = { 0.2, 0.3, -1.0 }, d2[3] = { 0.9, 0.6, 3.0 };
  const double chord = std::sqrt(0.3 * 0.3 + 0.2 * 0.2 + 1.0);
  RefPixel(r, tv::blend::Average, o2, d2, rgba);
  EXPECT_NEAR(rgba[0], I, 1e-12);
  RefPixel(r, tv::blend::Additive, o2, d2, rgba);
  EXPECT_NEAR(rgba[0], chord * I / 0.5, 1e-12);
  // A ray that misses the slab stays transparent in every mode.
  const double o3[3] = { 2.0, 2.0, -1.0 };
  for (int mode = tv::blend::Maximum; mode <= tv::blend::Additive; ++mode)
  {
    RefPixel(r, mode, o3, d, rgba);
    EXPECT_EQ(rgba[3], 0.0) << tv::blend::ModeName(mode);
  }
}

TEST(BlendReference, AverageAndAdditiveIgnoreTheColourAndTheScalarOffset)
{
  // VTK's average and additive are grey levels of otf(s) n(s): the same for any colour TF
  // and for any affine change of s with the TF moved along.
  const double o[3] = { 0.5, 0.5, -1.0 }, d[3] = { 0.0, 0.0, 3.0 };
  double px[2][2][4]; // [variant][average, additive][rgba]
  for (int v = 0; v < 2; ++v)
  {
    const double lo = v == 0 ? 0.0 : 5.0, hi = v == 0 ? 1.0 : 9.0;
    auto g = tvtest::Box(tvtest::Unit, 2, [&](const double* x) { return lo + (hi - lo) * x[2]; });
    auto prop = RampProperty(lo, hi, 0.3, 0.1, 1.0);
    if (v == 1)
    {
      prop->GetRGBTransferFunction(0)->RemoveAllPoints();
      prop->GetRGBTransferFunction(0)->AddRGBPoint(lo, 0, 1, 0);
      prop->GetRGBTransferFunction(0)->AddRGBPoint(hi, 0, 1, 1);
    }
    tvtest::RefSetup r(g, prop);
    RefPixel(r, tv::blend::Average, o, d, px[v][0]);
    RefPixel(r, tv::blend::Additive, o, d, px[v][1]);
  }
  for (int m = 0; m < 2; ++m)
  {
    EXPECT_NEAR(px[1][m][0], px[1][m][2], 1e-15) << "grey";
    EXPECT_NEAR(px[0][m][0], px[1][m][0], 1e-12);
  }
  const double(&ref)[2][4] = px[0];
  // int_0^1 (0.3 - 0.2 z) z dz = 0.15 - 0.2 / 3.
  EXPECT_NEAR(ref[0][0], 0.15 - 0.2 / 3.0, 1e-12);
}

TEST(BlendReference, UnsupportedModesAndIsosurfacesFail)
{
  auto g = tvtest::Box(tvtest::Unit, 2, [](const double* x) { return x[2]; });
  auto prop = RampProperty(0.0, 1.0, 0.1, 0.5);
  tvtest::RefSetup r(g, prop);
  vtkNew<vtkCamera> cam;
  r.Ref->SetCamera(cam);
  r.Ref->SetSize(8, 8);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(r.Ref);
  r.Ref->SetBlendMode(5);
  EXPECT_FALSE(r.Ref->Render());
  EXPECT_TRUE(errors->ErrorContains("unsupported")) << errors->AllErrors();
  r.Ref->SetBlendMode(tv::blend::Maximum);
  r.Ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  EXPECT_FALSE(r.Ref->Render());
  EXPECT_TRUE(errors->ErrorContains("Isosurfaces with the maximum blend mode are unsupported"))
    << errors->AllErrors();
  r.Ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesOff);
  EXPECT_TRUE(r.Ref->Render());
}

// The CPU ray caster against the reference per mode, on a non-linear field with a bumpy TF,
// perspective, camera outside. Tolerance: float scalars and lengths, 2e-5 per channel.
TEST(BlendCPURayCaster, MatchesTheReferencePerMode)
{
  auto g = BumpyBox(6, 0.45);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  vtkNew<vtkCamera> cam;
  AimAtTheBox(cam);
  const int w = 48, h = 40;
  for (int mode = tv::blend::Composite; mode <= tv::blend::Additive; ++mode)
  {
    std::vector<float> ref, cpu;
    ASSERT_TRUE(tvtest::RenderReference(mesh, prop, cam, w, h, ref, mode));
    tv::CPURayCaster rc;
    tvtest::KernelOptions opt;
    opt.BlendMode = mode;
    ASSERT_TRUE(tvtest::RenderKernel(rc, mesh, prop, cam, w, h, cpu, opt));
    EXPECT_GT(tvtest::Coverage(ref), 0.2) << tv::blend::ModeName(mode);
    EXPECT_LT(tvtest::MaxAbs(ref, cpu), mode == tv::blend::Composite ? 2e-3 : 2e-5)
      << tv::blend::ModeName(mode);
  }
}

// The GPU ray caster against the reference per mode, same scene as the CPU's, both peel paths
// (re-entry from the BVH in one pass, and the entry and peel passes). Tolerance: float in the
// walk and the integrals, 2e-4 per channel.
TEST(BlendRayCastMapper, MatchesTheReferencePerMode)
{
  auto g = BumpyBox(6, 0.45);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  const int w = 48, h = 40;
  for (int bvh = 0; bvh < 2; ++bvh)
  {
    for (int mode = tv::blend::Composite; mode <= tv::blend::Additive; ++mode)
    {
      vtkSmartPointer<vtkOpenGLTetraRayCastMapper> m = tvtest::BumpyRayCaster(g, mode, bvh == 1);
      tvtest::Viewer v(m, prop, w, h);
      vtkCamera* cam = v.Renderer->GetActiveCamera();
      AimAtTheBox(cam);
      v.Window->Render();
      ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
      const std::vector<float> gpu = tvtest::Capture(m);
      std::vector<float> ref;
      ASSERT_TRUE(tvtest::RenderReference(mesh, prop, cam, w, h, ref, mode));
      ASSERT_EQ(gpu.size(), ref.size());
      EXPECT_GT(tvtest::Coverage(gpu), 0.2) << tv::blend::ModeName(mode);
      const double tol = mode == tv::blend::Composite ? 2e-3 : 2e-4;
      EXPECT_LT(tvtest::MaxAbs(ref, gpu), tol) << tv::blend::ModeName(mode) << " bvh " << bvh;
    }
  }
}

// Cell projection against the reference per mode, the same scene as the ray casters'.
// Tolerance per channel: 2e-3 in composite (its own), 2e-4 for maximum and minimum, 1e-3 for
// average and additive (float eye-space lengths summed over the ray's tets).
TEST(BlendCellProjection, MatchesTheReferencePerMode)
{
  auto g = BumpyBox(6, 0.45);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  const int w = 48, h = 40;
  for (int mode = tv::blend::Composite; mode <= tv::blend::Additive; ++mode)
  {
    vtkNew<vtkOpenGLCellProjectionMapper> m;
    m->SetInputData(g);
    m->SetBlendMode(mode);
    m->CaptureFloatImageOn();
    tvtest::Viewer v(m, prop, w, h);
    vtkCamera* cam = v.Renderer->GetActiveCamera();
    AimAtTheBox(cam);
    v.Window->Render();
    ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
    const std::vector<float> img = tvtest::Capture(m);
    std::vector<float> ref;
    ASSERT_TRUE(tvtest::RenderReference(mesh, prop, cam, w, h, ref, mode));
    ASSERT_EQ(img.size(), ref.size());
    EXPECT_GT(tvtest::Coverage(img), 0.2) << tv::blend::ModeName(mode);
    const bool integral = mode == tv::blend::Average || mode == tv::blend::Additive;
    const double tol = mode == tv::blend::Composite ? 2e-3 : (integral ? 1e-3 : 2e-4);
    const double err = tvtest::MaxAbs(ref, img);
    std::cout << "cell projection " << tv::blend::ModeName(mode) << ": max_abs " << err << "\n";
    EXPECT_LT(err, tol) << tv::blend::ModeName(mode);
    // No visibility order outside composite.
    EXPECT_STREQ(
      m->GetLastSortName(), mode == tv::blend::Composite ? "vtkMPVOVisibilitySort" : "none");
  }
}

// The slab's closed forms (BlendReference.SlabClosedForms) through cell projection: a
// parallel view along z through the unit cube with s = z in [0.2, 0.4]; the pixel at the
// centre. Tolerance: float, 1e-5.
TEST(BlendCellProjection, SlabClosedForms)
{
  const double lo = 0.2, hi = 0.4;
  auto g = tvtest::Box(tvtest::Unit, 3, [&](const double* x) { return lo + (hi - lo) * x[2]; });
  auto prop = RampProperty(lo, hi, 0.1, 0.5, 0.5);
  const double I = 0.05 + 0.4 / 3.0; // int_0^1 (0.1 + 0.4 z) z dz
  // Expected premultiplied RGBA per mode (maximum, minimum, average, additive).
  const double expected[4][4] = { { 0.5 * 1.0, 0.0, 0.0, 0.5 }, { 0.0, 0.0, 0.1, 0.1 },
    { I, I, I, 1.0 }, { I / 0.5, I / 0.5, I / 0.5, 1.0 } };
  const int w = 33, h = 33;
  for (int mode = tv::blend::Maximum; mode <= tv::blend::Additive; ++mode)
  {
    vtkNew<vtkOpenGLCellProjectionMapper> m;
    m->SetInputData(g);
    m->SetBlendMode(mode);
    m->CaptureFloatImageOn();
    tvtest::Viewer v(m, prop, w, h);
    vtkCamera* cam = v.Renderer->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetParallelScale(1.0);
    cam->SetPosition(0.41, 0.53, 3.0);
    cam->SetFocalPoint(0.41, 0.53, 0.5);
    cam->SetViewUp(0, 1, 0);
    cam->SetClippingRange(0.5, 10.0);
    v.Window->Render();
    ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
    const std::vector<float> img = tvtest::Capture(m);
    ASSERT_EQ(img.size(), static_cast<size_t>(4 * w * h));
    const float* centre = &img[4 * (h / 2 * w + w / 2)];
    const float* corner = &img[0]; // outside the cube (parallel scale 1: the view is 2 wide)
    for (int c = 0; c < 4; ++c)
    {
      EXPECT_NEAR(centre[c], expected[mode - 1][c], 1e-5) << tv::blend::ModeName(mode) << c;
      EXPECT_EQ(corner[c], 0.0f) << tv::blend::ModeName(mode) << " no volume: transparent";
    }
  }
}

// The tets the TF makes transparent are still drawn outside composite: a ray's largest
// scalar may have opacity 0 (maximum: transparent), and its length counts (average).
TEST(BlendCellProjection, DrawsTheTetsTheTFCulls)
{
  auto g = BumpyBox(5, 0.45);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = RampProperty(0.0, 0.6, 0.2, 0.7);
  prop->GetScalarOpacity(0)->AddPoint(0.6001, 0.0);
  prop->GetScalarOpacity(0)->AddPoint(1.0, 0.0);
  const int w = 40, h = 32;
  for (int mode = tv::blend::Maximum; mode <= tv::blend::Additive; ++mode)
  {
    vtkNew<vtkOpenGLCellProjectionMapper> m;
    m->SetInputData(g);
    m->SetBlendMode(mode);
    m->CaptureFloatImageOn();
    tvtest::Viewer v(m, prop, w, h);
    vtkCamera* cam = v.Renderer->GetActiveCamera();
    AimAtTheBox(cam);
    v.Window->Render();
    ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
    EXPECT_GT(m->GetCulledTets(), 0) << "composite would cull some";
    EXPECT_EQ(m->GetLastDrawnTets(), mesh->GetNumberOfTets()) << tv::blend::ModeName(mode);
    std::vector<float> ref;
    ASSERT_TRUE(tvtest::RenderReference(mesh, prop, cam, w, h, ref, mode));
    const bool integral = mode == tv::blend::Average || mode == tv::blend::Additive;
    EXPECT_LT(tvtest::MaxAbs(ref, tvtest::Capture(m)), integral ? 1e-3 : 2e-4)
      << tv::blend::ModeName(mode);
  }
}

// Rays that pass a tet's silhouette edge closer than a step of the rasterizer's subpixel grid:
// the fragment stage, not where the rasterizer snapped the edge, decides whether they meet the
// tet. One tet under a parallel view of one world unit per pixel; its lower edge crosses row 4
// (pixel centres y = 4.5) at distances from -0.0013 to +0.0051 pixel, its end points 1e-5
// above the middle of a 1/256 pixel step so that a rasterizer that rounds them to that grid
// moves the edge up by 0.0019 pixel. Maximum intensity: a ray that meets the tet takes
// s ~ 1 near that edge (opacity s); composite: a grazing segment of length 2/3 of the
// distance (c and d are 3 pixels above the edge, at z = +-1).
// Pixel centres within 2e-4 pixel of the edge (float) are not checked.
TEST(BlendCellProjection, SilhouetteRaysWithinASubpixelStep)
{
  const double ya = 4.5 + 1.0 / 512 + 1e-5, yb = 4.5 - 3.0 / 512 + 1e-5;
  const double x0 = 0.25, x1 = 63.75;
  const double corners[4][3] = { { x0, ya, 0.0 }, { x1, yb, 0.0 }, { 32.0, 7.5, 1.0 },
    { 32.0, 7.5, -1.0 } };
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> sc;
  sc->SetName("s");
  for (int k = 0; k < 4; ++k)
  {
    pts->InsertNextPoint(corners[k]);
    sc->InsertNextValue(k < 2 ? 1.0 : 0.0);
  }
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  g->InsertNextCell(VTK_TETRA, 4, ids);
  g->GetPointData()->SetScalars(sc);
  auto prop = RampProperty(0.0, 1.0, 0.0, 1.0);
  const int w = 64, h = 8;
  for (int mode : { tv::blend::Composite, tv::blend::Maximum })
  {
    vtkNew<vtkOpenGLCellProjectionMapper> m;
    m->SetInputData(g);
    m->SetBlendMode(mode);
    m->CaptureFloatImageOn();
    tvtest::Viewer v(m, prop, w, h);
    vtkCamera* cam = v.Renderer->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetParallelScale(0.5 * h);
    cam->SetPosition(0.5 * w, 0.5 * h, 10.0);
    cam->SetFocalPoint(0.5 * w, 0.5 * h, 0.0);
    cam->SetViewUp(0, 1, 0);
    cam->SetClippingRange(1.0, 20.0);
    v.Window->Render();
    ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
    const std::vector<float> img = tvtest::Capture(m);
    ASSERT_EQ(img.size(), static_cast<size_t>(4 * w * h));
    int inside = 0, outside = 0;
    for (int i = 2; i < w - 2; ++i)
    {
      const double x = i + 0.5;
      const double dist = 4.5 - (ya + (yb - ya) * (x - x0) / (x1 - x0)); // > 0: inside
      const float a = img[4 * (4 * w + i) + 3];
      if (dist > 2e-4)
      {
        ++inside;
        if (mode == tv::blend::Maximum)
        {
          // s = 1 - lambda_c - lambda_d, constant along the ray: 1 - dist / (height of the
          // midpoint of c and d above the edge); the opacity ramp maps it to itself.
          const double height = 7.5 - (ya + (yb - ya) * (32.0 - x0) / (x1 - x0));
          EXPECT_NEAR(a, 1.0 - dist / height, 1e-5) << "pixel " << i << " inside by " << dist;
        }
        else
        {
          const double expected = 1.0 - std::exp(-2.0 / 3.0 * dist); // opacity ~1, unit 1
          EXPECT_NEAR(a, expected, 0.05 * expected) << "pixel " << i << " inside by " << dist;
        }
      }
      else if (dist < -2e-4)
      {
        ++outside;
        EXPECT_EQ(a, 0.0f) << tv::blend::ModeName(mode) << " pixel " << i << " outside by "
                           << -dist;
      }
    }
    EXPECT_GT(inside, 40);
    EXPECT_GT(outside, 5);
  }
}

// What cell projection does not draw says "unsupported" and draws nothing: a mode VTK has
// but tvBlendModes.h not, and isosurfaces outside composite (as the reference).
TEST(BlendCellProjection, ReportsUnsupportedModes)
{
  auto g = tvtest::Box(tvtest::Unit, 2, [](const double* x) { return x[2]; });
  auto prop = RampProperty(0.0, 1.0, 0.1, 0.5);
  for (int c = 0; c < 2; ++c)
  {
    vtkNew<vtkOpenGLCellProjectionMapper> m;
    m->SetInputData(g);
    m->SetBlendMode(c == 0 ? 5 : tv::blend::Maximum);
    m->SetIsoSurfaceMode(c == 0 ? vtkOpenGLCellProjectionMapper::IsoSurfacesOff
                                : vtkOpenGLCellProjectionMapper::IsoSurfacesWithVolume);
    m->CaptureFloatImageOn();
    vtkNew<tv::ErrorCapture> errors; // an observer: the expected error stays off the output
    errors->Watch(m);
    tvtest::Viewer v(m, prop, 16, 16);
    v.Window->Render();
    EXPECT_TRUE(errors->ErrorContains(c == 0 ? "unsupported by this method"
                                             : "Isosurfaces with the maximum blend mode are "
                                               "unsupported"))
      << errors->AllErrors();
    EXPECT_NE(m->GetLastError().find("unsupported"), std::string::npos) << m->GetLastError();
    EXPECT_TRUE(tvtest::Capture(m).empty());
  }
}

// vtkTetraVolumeMapper picks a method that draws the mode: the ray caster, or cell projection
// where ray casting falls back or is not wanted, or the CPU ray caster (asked for, or Auto's
// choice on a software GL); isosurfaces say "unsupported".
TEST(BlendTetraVolumeMapper, AutoPicksAMethodThatDrawsTheMode)
{
  auto g = BumpyBox(4, 0.4);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  const int w = 40, h = 32;
  struct Case
  {
    int Method, Force, Iso, Expect; // Expect: the method used, Auto (0) for nothing drawn
    bool GPURules = true; // SetAllowSoftwareGL: the GPU methods' rules on this software GL
  };
  const Case cases[] = {
    { vtkTetraVolumeMapper::Auto, vtkTetraVolumeMapper::NoFallback, 0,
      vtkTetraVolumeMapper::RayCast },
    { vtkTetraVolumeMapper::Auto, vtkTetraVolumeMapper::MissingGLFeatures, 0,
      vtkTetraVolumeMapper::CellProjection },
    { vtkTetraVolumeMapper::CPURayCast, vtkTetraVolumeMapper::NoFallback, 0,
      vtkTetraVolumeMapper::CPURayCast },
    { vtkTetraVolumeMapper::CellProjection, vtkTetraVolumeMapper::NoFallback, 0,
      vtkTetraVolumeMapper::CellProjection },
    { vtkTetraVolumeMapper::Auto, vtkTetraVolumeMapper::NoFallback, 1, vtkTetraVolumeMapper::Auto },
    // Auto's own choice on a software GL: the CPU ray caster, which draws every mode.
    { vtkTetraVolumeMapper::Auto, vtkTetraVolumeMapper::NoFallback, 0,
      vtkTetraVolumeMapper::CPURayCast, false },
  };
  for (int mode = tv::blend::Maximum; mode <= tv::blend::Additive; ++mode)
  {
    for (const Case& c : cases)
    {
      vtkNew<vtkTetraVolumeMapper> m;
      m->SetInputData(g);
      m->SetBlendMode(mode);
      m->SetMethod(c.Method);
      m->SetForceFallbackReasonForTesting(c.Force);
      m->SetIsoSurfaceMode(c.Iso);
      m->SetAllowSoftwareGL(c.GPURules);
      m->CaptureFloatImageOn();
      vtkNew<tv::ErrorCapture> errors;
      errors->Watch(m);
      tvtest::Viewer v(m, prop, w, h);
      vtkCamera* cam = v.Renderer->GetActiveCamera();
      AimAtTheBox(cam);
      v.Window->Render();
      const std::string what = std::string(tv::blend::ModeName(mode)) + " method " +
        std::to_string(c.Method) + " force " + std::to_string(c.Force) + " iso " +
        std::to_string(c.Iso);
      EXPECT_EQ(m->GetLastMethod(), c.Expect) << what;
      if (c.Expect == vtkTetraVolumeMapper::Auto)
      {
        EXPECT_TRUE(errors->ErrorContains("unsupported")) << what << "\n" << errors->AllErrors();
        continue;
      }
      const std::vector<float> img = tvtest::Capture(m);
      std::vector<float> ref;
      ASSERT_TRUE(tvtest::RenderReference(mesh, prop, cam, w, h, ref, mode));
      ASSERT_EQ(img.size(), ref.size()) << what;
      const bool cpIntegral = c.Expect == vtkTetraVolumeMapper::CellProjection &&
        (mode == tv::blend::Average || mode == tv::blend::Additive);
      EXPECT_LT(tvtest::MaxAbs(ref, img), cpIntegral ? 1e-3 : 2e-4) << what;
    }
  }
}
