// SPDX-License-Identifier: BSD-3-Clause
// Clipping planes (tvClipPlanes.h): the kernel against closed forms (one plane, a plane
// parallel to the ray, six planes making a box, a frame change), the reference on a slab with
// s = z against the closed forms of a clipped slab (composite, MIP, average, additive), and
// every method against the reference on a clipped bumpy box, with a camera outside and inside
// the mesh, in composite and the other blend modes, and with isosurfaces.
#include "tvBumpyBox.h"
#include "tvCPUTestUtils.h"
#include "tvClipPlanes.h"
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"

#include "vtkCamera.h"
#include "vtkContourValues.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkTetraCPURayCastMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraVolumeMapper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace
{
using tvtest::AimAtTheBox;
using tvtest::BumpyBox;
using tvtest::BumpyProperty;

vtkSmartPointer<vtkPlane> MakePlane(
  double ox, double oy, double oz, double nx, double ny, double nz)
{
  auto p = vtkSmartPointer<vtkPlane>::New();
  p->SetOrigin(ox, oy, oz);
  p->SetNormal(nx, ny, nz);
  return p;
}

tv::clip::Planes ToPlanes(vtkPlaneCollection* c)
{
  tv::clip::Planes p;
  std::string error;
  EXPECT_TRUE(tv::clip::FromCollection(c, p, error)) << error;
  return p;
}

/// Six planes keeping the box [b0, b1] x [b2, b3] x [b4, b5].
vtkSmartPointer<vtkPlaneCollection> BoxPlanes(const double b[6])
{
  auto c = vtkSmartPointer<vtkPlaneCollection>::New();
  for (int a = 0; a < 3; ++a)
  {
    double o[3] = { 0, 0, 0 }, n[3] = { 0, 0, 0 };
    o[a] = b[2 * a];
    n[a] = 1.0;
    c->AddItem(MakePlane(o[0], o[1], o[2], n[0], n[1], n[2]));
    o[a] = b[2 * a + 1];
    n[a] = -1.0;
    c->AddItem(MakePlane(o[0], o[1], o[2], n[0], n[1], n[2]));
  }
  return c;
}

/// The planes of the per-method tests: an oblique plane through the box's centre that keeps
/// the half away from the camera (rays start inside the mesh), and x <= 0.8.
vtkSmartPointer<vtkPlaneCollection> MethodPlanes()
{
  auto c = vtkSmartPointer<vtkPlaneCollection>::New();
  c->AddItem(MakePlane(0.5, 0.5, 0.5, -0.6, -0.3, -0.75));
  c->AddItem(MakePlane(0.8, 0.0, 0.0, -1.0, 0.0, 0.0));
  return c;
}

/// A camera inside the box, looking along +z; the plane keeps the part behind z = 0.45
/// (tilted), so rays start at the plane inside the mesh.
void InsideView(vtkCamera* cam, vtkPlaneCollection* planes)
{
  cam->SetPosition(0.45, 0.5, 0.15);
  cam->SetFocalPoint(0.5, 0.5, 1.0);
  cam->SetViewUp(0, 1, 0);
  cam->SetViewAngle(60.0);
  cam->SetClippingRange(0.01, 5.0);
  planes->AddItem(MakePlane(0.5, 0.5, 0.45, 0.3, 0.2, 1.0));
}

/// The per-method tests' two views: outside (aimed at the box, MethodPlanes()) or inside
/// (InsideView and its plane). Returns the view's planes.
vtkSmartPointer<vtkPlaneCollection> PlaceCamera(vtkCamera* cam, bool inside)
{
  if (!inside)
  {
    AimAtTheBox(cam);
    return MethodPlanes();
  }
  auto planes = vtkSmartPointer<vtkPlaneCollection>::New();
  InsideView(cam, planes);
  return planes;
}

/// The reference image with planes, a blend mode and an isosurface mode.
std::vector<float> Reference(vtkTetraMesh* mesh, vtkVolumeProperty* prop, vtkCamera* cam, int w,
  int h, vtkPlaneCollection* planes, int mode = 0, int iso = 0)
{
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(prop);
  ref->SetCamera(cam);
  ref->SetSize(w, h);
  ref->SetBlendMode(mode);
  ref->SetIsoSurfaceMode(iso);
  ref->SetClippingPlanes(planes);
  EXPECT_TRUE(ref->Render());
  EXPECT_EQ(ref->GetBrokenWalks(), 0);
  auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
  return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
}

/// rmse and max_abs of a method's image against the reference; rmse within 1/255.
void ExpectClose(const std::vector<float>& img, const std::vector<float>& ref, double maxAbs,
  const std::string& what)
{
  ASSERT_EQ(img.size(), ref.size()) << what;
  const auto r =
    vtkTetraImageMetrics::Compare(img.data(), ref.data(), static_cast<long long>(ref.size() / 4));
  tvtest::Print(what.c_str(), r);
  EXPECT_LE(r.RMSE, 1.0 / 255.0) << what;
  EXPECT_LE(r.MaxAbs, maxAbs) << what;
  EXPECT_EQ(r.NaNPixels, 0) << what;
}

/// The share of a clipped image's covered pixels that the unclipped one also covers and the
/// share it loses: both must be real (the planes cut the image, they do not blank it).
void ExpectPartlyClipped(const std::vector<float>& clipped, const std::vector<float>& full)
{
  const double c = tvtest::Coverage(clipped), f = tvtest::Coverage(full);
  EXPECT_GT(c, 0.1);
  double diff = 0.0;
  for (size_t i = 0; i < full.size(); ++i)
  {
    diff = std::max(diff, static_cast<double>(std::fabs(full[i] - clipped[i])));
  }
  EXPECT_GT(diff, 0.05) << "the planes change the image";
  EXPECT_LE(c, f + 1e-9);
}
} // namespace

// ---------------------------------------------------------------------------------------------
// The kernel.

TEST(ClipKernel, OnePlaneCutsTheRayAtItsCrossing)
{
  vtkNew<vtkPlaneCollection> c;
  c->AddItem(MakePlane(0.0, 0.0, 0.3, 0.0, 0.0, 1.0)); // keeps z >= 0.3
  const tv::clip::Planes p = ToPlanes(c);
  const double o[3] = { 0.5, 0.5, -1.0 }, d[3] = { 0.0, 0.0, 3.0 };
  double t0 = 0.0, t1 = 1.0;
  ASSERT_TRUE(tv::clip::ClipRay(p, o, d, t0, t1));
  EXPECT_NEAR(t0, 1.3 / 3.0, 1e-15);
  EXPECT_EQ(t1, 1.0);
  // The opposite normal keeps the other side: [0, 1.3 / 3].
  vtkNew<vtkPlaneCollection> c2;
  c2->AddItem(MakePlane(0.0, 0.0, 0.3, 0.0, 0.0, -2.0)); // a normal's length does not matter
  const tv::clip::Planes q = ToPlanes(c2);
  t0 = 0.0;
  t1 = 1.0;
  ASSERT_TRUE(tv::clip::ClipRay(q, o, d, t0, t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_NEAR(t1, 1.3 / 3.0, 1e-15);
  // VTK's convention: (x - origin) . normal >= 0 is kept.
  const double above[3] = { 0.1, 0.2, 0.31 }, below[3] = { 0.1, 0.2, 0.29 };
  EXPECT_TRUE(tv::clip::Keeps(p, above));
  EXPECT_FALSE(tv::clip::Keeps(p, below));
}

TEST(ClipKernel, APlaneParallelToTheRayKeepsAllOrNothing)
{
  vtkNew<vtkPlaneCollection> c;
  c->AddItem(MakePlane(0.2, 0.0, 0.0, 1.0, 0.0, 0.0)); // keeps x >= 0.2
  const tv::clip::Planes p = ToPlanes(c);
  const double d[3] = { 0.0, 0.0, 1.0 };
  const double in[3] = { 0.5, 0.5, -1.0 }, out[3] = { 0.1, 0.5, -1.0 }, on[3] = { 0.2, 0.5, -1.0 };
  double t0 = 0.0, t1 = 1.0;
  EXPECT_TRUE(tv::clip::ClipRay(p, in, d, t0, t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_EQ(t1, 1.0);
  EXPECT_FALSE(tv::clip::ClipRay(p, out, d, t0, t1));
  t0 = 0.0;
  t1 = 1.0;
  EXPECT_TRUE(tv::clip::ClipRay(p, on, d, t0, t1)) << "a ray in the plane is kept (>= 0)";
}

TEST(ClipKernel, SixPlanesMakeABox)
{
  const double b[6] = { 0.2, 0.7, 0.1, 0.9, 0.3, 0.6 };
  vtkSmartPointer<vtkPlaneCollection> c = BoxPlanes(b);
  const tv::clip::Planes p = ToPlanes(c);
  ASSERT_EQ(p.Count, 6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  int hits = 0;
  for (int k = 0; k < 200; ++k)
  {
    const double o[3] = { u(rng), u(rng), u(rng) };
    const double e[3] = { u(rng), u(rng), u(rng) };
    const double d[3] = { e[0] - o[0], e[1] - o[1], e[2] - o[2] };
    double t0 = 0.0, t1 = 1.0;
    const bool kept = tv::clip::ClipRay(p, o, d, t0, t1);
    // The slab method on the box: the same interval.
    double s0 = 0.0, s1 = 1.0;
    for (int a = 0; a < 3; ++a)
    {
      if (d[a] != 0.0)
      {
        const double ta = (b[2 * a] - o[a]) / d[a], tb = (b[2 * a + 1] - o[a]) / d[a];
        s0 = std::max(s0, std::min(ta, tb));
        s1 = std::min(s1, std::max(ta, tb));
      }
    }
    ASSERT_EQ(kept, s1 > s0) << k;
    if (kept)
    {
      ++hits;
      EXPECT_NEAR(t0, s0, 1e-12);
      EXPECT_NEAR(t1, s1, 1e-12);
      // Points inside the interval are kept, points just outside are not.
      const double mid = 0.5 * (t0 + t1);
      const double x[3] = { o[0] + mid * d[0], o[1] + mid * d[1], o[2] + mid * d[2] };
      EXPECT_TRUE(tv::clip::Keeps(p, x));
    }
  }
  EXPECT_GT(hits, 10);
}

TEST(ClipKernel, CutSegmentInterpolatesTheScalar)
{
  double t0 = 0.0, t1 = 2.0, s0 = 1.0, s1 = 3.0;
  ASSERT_TRUE(tv::clip::CutSegment(0.5, 1.5, t0, t1, s0, s1));
  EXPECT_DOUBLE_EQ(t0, 0.5);
  EXPECT_DOUBLE_EQ(t1, 1.5);
  EXPECT_DOUBLE_EQ(s0, 1.5);
  EXPECT_DOUBLE_EQ(s1, 2.5);
  // Inside: unchanged, bit for bit.
  float f0 = 0.3f, f1 = 0.7f;
  double a = 1.0, b = 1.25;
  ASSERT_TRUE(tv::clip::CutSegment(0.0, 2.0, a, b, f0, f1));
  EXPECT_EQ(f0, 0.3f);
  EXPECT_EQ(f1, 0.7f);
  // Outside or touching: nothing remains.
  t0 = 0.0;
  t1 = 2.0;
  EXPECT_FALSE(tv::clip::CutSegment(2.0, 3.0, t0, t1, s0, s1));
  EXPECT_FALSE(tv::clip::CutSegment(-1.0, -0.5, t0, t1, s0, s1));
}

TEST(ClipKernel, TransformKeepsTheSameSide)
{
  vtkNew<vtkPlaneCollection> c;
  c->AddItem(MakePlane(0.3, -0.2, 0.5, 0.4, -1.0, 0.7));
  c->AddItem(MakePlane(-0.1, 0.6, 0.0, -0.2, 0.3, 0.9));
  const tv::clip::Planes world = ToPlanes(c);
  // An affine frame -> world map: rotation, scale and shift.
  const double m[16] = { 0.8, -0.6, 0.0, 1.5, 0.3, 0.4, 0.5, -2.0, 0.0, 0.2, 1.7, 0.25, 0, 0, 0,
    1 };
  const tv::clip::Planes frame = tv::clip::Transform(world, m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 500; ++k)
  {
    const double y[3] = { u(rng), u(rng), u(rng) };
    double x[3];
    for (int r = 0; r < 3; ++r)
    {
      x[r] = m[4 * r] * y[0] + m[4 * r + 1] * y[1] + m[4 * r + 2] * y[2] + m[4 * r + 3];
    }
    EXPECT_EQ(tv::clip::Keeps(world, x), tv::clip::Keeps(frame, y)) << k;
  }
}

TEST(ClipKernel, MoreThanSixPlanesOrADegeneratePlaneAreRefused)
{
  vtkNew<vtkPlaneCollection> c;
  for (int k = 0; k < 7; ++k)
  {
    c->AddItem(MakePlane(0, 0, 0.1 * k, 0, 0, 1));
  }
  tv::clip::Planes p;
  std::string error;
  EXPECT_FALSE(tv::clip::FromCollection(c, p, error));
  EXPECT_NE(error.find("7 clipping planes are unsupported (at most 6)"), std::string::npos)
    << error;
  vtkNew<vtkPlaneCollection> z;
  z->AddItem(MakePlane(0, 0, 0, 0, 0, 0));
  EXPECT_FALSE(tv::clip::FromCollection(z, p, error));
  EXPECT_NE(error.find("clipping plane 0"), std::string::npos) << error;
  EXPECT_TRUE(tv::clip::FromCollection(nullptr, p, error));
  EXPECT_FALSE(p.Active());
}

// ---------------------------------------------------------------------------------------------
// The reference on a slab with s = z (unit cube), rays along z: closed forms.

namespace
{
vtkSmartPointer<vtkVolumeProperty> Ramp(double a0, double a1, double u)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 0, 0, 1);
  ctf->AddRGBPoint(1.0, 1, 0, 0);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(0.0, a0);
  pwf->AddPoint(1.0, a1);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(u);
  return p;
}

void RefPixel(tvtest::RefSetup& r, vtkPlaneCollection* planes, int mode, const double o[3],
  const double d[3], double rgba[4])
{
  r.Ref->SetClippingPlanes(planes);
  r.Ref->SetBlendMode(mode);
  ASSERT_TRUE(r.Ref->TraceRay(o, d, 0.0, 1.0, nullptr, rgba));
}
} // namespace

TEST(ClipReference, AClippedSlabIntegratesOverTheRemainingLength)
{
  auto g = tvtest::Box(tvtest::Unit, 3, [](const double* x) { return x[2]; });
  const double c[3] = { 0.2, 0.6, 1.0 };
  const double a = 0.4, u = 0.5, tau = a / u;
  tvtest::RefSetup r(g, tvtest::ConstantProperty(0.5, c, a, u));
  const double o[3] = { 0.4, 0.55, -1.0 }, d[3] = { 0.0, 0.0, 3.0 };
  vtkNew<vtkPlaneCollection> planes;
  planes->AddItem(MakePlane(0, 0, 0.3, 0, 0, 1));   // z >= 0.3
  planes->AddItem(MakePlane(0, 0, 0.85, 0, 0, -1)); // z <= 0.85
  double rgba[4];
  RefPixel(r, planes, tv::blend::Composite, o, d, rgba);
  const double alpha = 1.0 - std::exp(-tau * 0.55);
  EXPECT_NEAR(rgba[3], alpha, 1e-12);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(rgba[k], c[k] * alpha, 1e-12);
  }
  // The segments lie inside [0.3, 0.85] in z and add up to its length.
  std::vector<vtkTetraReferenceRenderer::RaySegment> segs;
  ASSERT_TRUE(r.Ref->TraceRay(o, d, 0.0, 1.0, &segs, rgba));
  double len = 0.0;
  for (const auto& s : segs)
  {
    EXPECT_GE(o[2] + s.T0 * d[2], 0.3 - 1e-12);
    EXPECT_LE(o[2] + s.T1 * d[2], 0.85 + 1e-12);
    EXPECT_NEAR(s.S0, o[2] + s.T0 * d[2], 1e-12) << "the scalar at a cut end is interpolated";
    len += (s.T1 - s.T0) * 3.0;
  }
  EXPECT_NEAR(len, 0.55, 1e-12);
  // An oblique plane: the kept length along z is where z >= 0.3 + 0.5 (x - 0.4).
  vtkNew<vtkPlaneCollection> tilted;
  tilted->AddItem(MakePlane(0.4, 0, 0.3, -0.5, 0, 1));
  RefPixel(r, tilted, tv::blend::Composite, o, d, rgba);
  EXPECT_NEAR(rgba[3], 1.0 - std::exp(-tau * 0.7), 1e-12);
}

TEST(ClipReference, ClippedSlabBlendModes)
{
  // s = z, otf = 0.1 + 0.4 s, ctf blue -> red, unit distance 0.5, kept z in [0.3, 0.6].
  auto g = tvtest::Box(tvtest::Unit, 3, [](const double* x) { return x[2]; });
  tvtest::RefSetup r(g, Ramp(0.1, 0.5, 0.5));
  const double o[3] = { 0.4, 0.55, -1.0 }, d[3] = { 0.0, 0.0, 3.0 };
  vtkNew<vtkPlaneCollection> planes;
  planes->AddItem(MakePlane(0, 0, 0.3, 0, 0, 1));
  planes->AddItem(MakePlane(0, 0, 0.6, 0, 0, -1));
  double rgba[4];
  // MIP: the TF at the largest kept scalar, 0.6; MinIP at 0.3.
  RefPixel(r, planes, tv::blend::Maximum, o, d, rgba);
  EXPECT_NEAR(rgba[3], 0.1 + 0.4 * 0.6, 1e-12);
  EXPECT_NEAR(rgba[0], 0.6 * (0.1 + 0.4 * 0.6), 1e-12);
  RefPixel(r, planes, tv::blend::Minimum, o, d, rgba);
  EXPECT_NEAR(rgba[3], 0.1 + 0.4 * 0.3, 1e-12);
  // int_0.3^0.6 (0.1 + 0.4 z) z dz; average = integral / 0.3, additive = integral / u.
  auto F = [](double z) { return 0.05 * z * z + 0.4 * z * z * z / 3.0; };
  const double I = F(0.6) - F(0.3);
  RefPixel(r, planes, tv::blend::Average, o, d, rgba);
  EXPECT_NEAR(rgba[0], I / 0.3, 1e-12);
  EXPECT_EQ(rgba[3], 1.0);
  RefPixel(r, planes, tv::blend::Additive, o, d, rgba);
  EXPECT_NEAR(rgba[0], I / 0.5, 1e-12);
  // Planes that keep nothing of the ray: transparent in every mode.
  vtkNew<vtkPlaneCollection> none;
  none->AddItem(MakePlane(0, 0, 0.7, 0, 0, 1));
  none->AddItem(MakePlane(0, 0, 0.6, 0, 0, -1));
  for (int mode = tv::blend::Composite; mode <= tv::blend::Additive; ++mode)
  {
    RefPixel(r, none, mode, o, d, rgba);
    EXPECT_EQ(rgba[3], 0.0) << tv::blend::ModeName(mode);
  }
}

TEST(ClipReference, ParallelPlaneAndSixPlaneBox)
{
  auto g = tvtest::Box(tvtest::Unit, 3, [](const double* x) { return x[2]; });
  const double c[3] = { 1.0, 1.0, 1.0 };
  const double tau = 0.3;
  tvtest::RefSetup r(g, tvtest::ConstantProperty(0.5, c, tau, 1.0));
  const double d[3] = { 0.0, 0.0, 3.0 };
  vtkNew<vtkPlaneCollection> parallel;
  parallel->AddItem(MakePlane(0.5, 0, 0, 1, 0, 0)); // keeps x >= 0.5
  double rgba[4];
  const double kept[3] = { 0.6, 0.5, -1.0 }, dropped[3] = { 0.4, 0.5, -1.0 };
  RefPixel(r, parallel, tv::blend::Composite, kept, d, rgba);
  EXPECT_NEAR(rgba[3], 1.0 - std::exp(-tau), 1e-12) << "all of the chord";
  RefPixel(r, parallel, tv::blend::Composite, dropped, d, rgba);
  EXPECT_EQ(rgba[3], 0.0) << "nothing";
  // Six planes making the box [0.2, 0.7] x [0.1, 0.9] x [0.3, 0.6]: an oblique ray through it
  // integrates over its chord in that box.
  const double b[6] = { 0.2, 0.7, 0.1, 0.9, 0.3, 0.6 };
  vtkSmartPointer<vtkPlaneCollection> box = BoxPlanes(b);
  const double o[3] = { 0.3, 0.3, -0.5 }, e[3] = { 0.6, 0.7, 1.5 };
  const double dd[3] = { e[0] - o[0], e[1] - o[1], e[2] - o[2] };
  RefPixel(r, box, tv::blend::Composite, o, dd, rgba);
  const double chord = tvtest::Chord(o, dd, b);
  ASSERT_GT(chord, 0.1);
  EXPECT_NEAR(rgba[3], 1.0 - std::exp(-tau * chord), 1e-12);
}

TEST(ClipReference, MoreThanSixPlanesFailWithUnsupported)
{
  auto g = tvtest::Box(tvtest::Unit, 2, [](const double* x) { return x[2]; });
  tvtest::RefSetup r(g, Ramp(0.1, 0.5, 1.0));
  vtkNew<vtkCamera> cam;
  r.Ref->SetCamera(cam);
  r.Ref->SetSize(8, 8);
  vtkNew<vtkPlaneCollection> c;
  for (int k = 0; k < 7; ++k)
  {
    c->AddItem(MakePlane(0, 0, 0.1 * k, 0, 0, 1));
  }
  r.Ref->SetClippingPlanes(c);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(r.Ref);
  EXPECT_FALSE(r.Ref->Render());
  EXPECT_TRUE(errors->ErrorContains("unsupported (at most 6)")) << errors->AllErrors();
}

// ---------------------------------------------------------------------------------------------
// Every method against the reference on the clipped bumpy box.

namespace
{
constexpr int W = 48, H = 40;

/// Renders the viewer's frame with `m` clipped by the planes PlaceCamera sets up for its
/// camera (outside or inside the box); the planes.
vtkSmartPointer<vtkPlaneCollection> RenderClipped(
  vtkTetraGPUVolumeMapper* m, tvtest::Viewer& v, bool inside)
{
  vtkSmartPointer<vtkPlaneCollection> planes = PlaceCamera(v.Renderer->GetActiveCamera(), inside);
  m->SetClippingPlanes(planes);
  v.Window->Render();
  return planes;
}
}

// The CPU kernel: float geometry, 2e-3 per channel in composite (early termination at 0.998)
// and 2e-5 in the other modes, as without planes; camera outside and inside.
TEST(ClipCPURayCaster, MatchesTheReference)
{
  auto g = BumpyBox(6, 0.45);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  for (int inside = 0; inside < 2; ++inside)
  {
    vtkNew<vtkCamera> cam;
    vtkSmartPointer<vtkPlaneCollection> planes = PlaceCamera(cam, inside != 0);
    for (int mode = tv::blend::Composite; mode <= tv::blend::Additive; ++mode)
    {
      const std::string what =
        std::string("cpu ") + (inside ? "inside " : "outside ") + tv::blend::ModeName(mode);
      const std::vector<float> ref = Reference(mesh, prop, cam, W, H, planes, mode);
      tv::CPURayCaster rc;
      rc.SetClipPlanes(ToPlanes(planes));
      tvtest::KernelOptions opt;
      opt.BlendMode = mode;
      std::vector<float> cpu;
      ASSERT_TRUE(tvtest::RenderKernel(rc, mesh, prop, cam, W, H, cpu, opt));
      ExpectClose(cpu, ref, mode == tv::blend::Composite ? 2e-3 : 2e-5, what);
      if (mode == tv::blend::Composite)
      {
        ExpectPartlyClipped(ref, Reference(mesh, prop, cam, W, H, nullptr, mode));
      }
    }
  }
}

// The GPU ray caster, both peel paths, composite, MIP and average, and composite with an
// isosurface (cut by the planes like the volume); camera outside and inside. Tolerances as
// without planes: 2e-3 in composite, 2e-4 in the other modes.
TEST(ClipRayCastMapper, MatchesTheReference)
{
  auto g = BumpyBox(6, 0.45);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  prop->GetIsoSurfaceValues()->SetValue(0, 0.62);
  const int modes[] = { tv::blend::Composite, tv::blend::Maximum, tv::blend::Average, -1 };
  for (int inside = 0; inside < 2; ++inside)
  {
    for (int bvh = 0; bvh < 2; ++bvh)
    {
      for (int mode : modes)
      {
        const int iso = mode < 0 ? vtkOpenGLTetraRayCastMapper::IsoSurfacesWithVolume : 0;
        mode = std::max(mode, 0);
        vtkSmartPointer<vtkOpenGLTetraRayCastMapper> m = tvtest::BumpyRayCaster(g, mode, bvh == 1);
        m->SetIsoSurfaceMode(iso);
        tvtest::Viewer v(m, prop, W, H);
        vtkCamera* cam = v.Renderer->GetActiveCamera();
        vtkSmartPointer<vtkPlaneCollection> planes = RenderClipped(m, v, inside != 0);
        ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
        const std::string what = std::string("ray cast ") + (inside ? "inside " : "outside ") +
          tv::blend::ModeName(mode) + (bvh ? " bvh" : " peel") + (iso ? " iso" : "");
        const std::vector<float> ref = Reference(mesh, prop, cam, W, H, planes, mode, iso);
        ExpectClose(tvtest::Capture(m), ref, mode == tv::blend::Composite ? 2e-3 : 2e-4, what);
        if (iso)
        {
          // The surface shows where the planes keep it.
          EXPECT_GT(tvtest::MaxAbs(ref, Reference(mesh, prop, cam, W, H, planes)), 0.05) << what;
        }
      }
    }
  }
}

// Cell projection (composite, with isosurfaces too, and the other blend modes): each
// fragment's segment is cut in the fragment shader. Float eye-space geometry: 2e-3 per
// channel in composite; 2e-4 for maximum and minimum (the scalars at the segment's ends),
// 1e-3 for average and additive (sums of segment lengths and integrals over every tet of the
// ray; measured up to 4.8e-4 on llvmpipe).
TEST(ClipCellProjection, MatchesTheReference)
{
  auto g = BumpyBox(6, 0.45);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  prop->GetIsoSurfaceValues()->SetValue(0, 0.62);
  for (int inside = 0; inside < 2; ++inside)
  {
    for (int iso = 0; iso < 2; ++iso)
    {
      vtkNew<vtkOpenGLCellProjectionMapper> m;
      m->SetInputData(g);
      m->SetIsoSurfaceMode(iso);
      m->CaptureFloatImageOn();
      tvtest::Viewer v(m, prop, W, H);
      vtkCamera* cam = v.Renderer->GetActiveCamera();
      vtkSmartPointer<vtkPlaneCollection> planes = RenderClipped(m, v, inside != 0);
      ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
      const std::string what =
        std::string("cell projection ") + (inside ? "inside" : "outside") + (iso ? " iso" : "");
      const std::vector<float> ref = Reference(mesh, prop, cam, W, H, planes, 0, iso);
      ExpectClose(tvtest::Capture(m), ref, 2e-3, what);
      if (iso)
      {
        // The surface shows where the planes keep it.
        EXPECT_GT(tvtest::MaxAbs(ref, Reference(mesh, prop, cam, W, H, planes)), 0.05) << what;
      }
    }
  }
  // The other blend modes (no isosurfaces there): the same planes cut the unsorted segments.
  for (int inside = 0; inside < 2; ++inside)
  {
    for (int mode = tv::blend::Maximum; mode <= tv::blend::Additive; ++mode)
    {
      vtkNew<vtkOpenGLCellProjectionMapper> m;
      m->SetInputData(g);
      m->SetBlendMode(mode);
      m->CaptureFloatImageOn();
      tvtest::Viewer v(m, prop, W, H);
      vtkCamera* cam = v.Renderer->GetActiveCamera();
      vtkSmartPointer<vtkPlaneCollection> planes = RenderClipped(m, v, inside != 0);
      ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
      const std::string what = std::string("cell projection ") + (inside ? "inside " : "outside ") +
        tv::blend::ModeName(mode);
      const bool integral = mode == tv::blend::Average || mode == tv::blend::Additive;
      ExpectClose(tvtest::Capture(m), Reference(mesh, prop, cam, W, H, planes, mode),
        integral ? 1e-3 : 2e-4, what);
    }
  }
}

// The CPU ray cast mapper and vtkTetraVolumeMapper pass the planes on (MIP and composite);
// more than six planes draw nothing and say "unsupported".
TEST(ClipTetraVolumeMapper, PassesThePlanesToItsMethod)
{
  auto g = BumpyBox(4, 0.4);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(g));
  auto prop = BumpyProperty();
  const int methods[] = { vtkTetraVolumeMapper::RayCast, vtkTetraVolumeMapper::CPURayCast,
    vtkTetraVolumeMapper::CellProjection };
  for (int method : methods)
  {
    for (int mode : { tv::blend::Composite, tv::blend::Maximum })
    {
      vtkNew<vtkTetraVolumeMapper> m;
      m->SetInputData(g);
      m->SetMethod(method);
      m->SetAllowSoftwareGL(true); // the GPU methods' own rules on this software GL
      m->SetBlendMode(mode);
      m->SetClippingPlanes(MethodPlanes());
      m->CaptureFloatImageOn();
      tvtest::Viewer v(m, prop, W, H);
      vtkCamera* cam = v.Renderer->GetActiveCamera();
      AimAtTheBox(cam);
      v.Window->Render();
      const std::string what =
        "volume mapper method " + std::to_string(method) + " " + tv::blend::ModeName(mode);
      ASSERT_EQ(m->GetLastMethod(), method) << what;
      ExpectClose(tvtest::Capture(m), Reference(mesh, prop, cam, W, H, MethodPlanes(), mode),
        mode == tv::blend::Composite ? 2e-3 : 2e-4, what);
    }
  }
  vtkNew<vtkTetraCPURayCastMapper> cpu;
  cpu->SetInputData(g);
  vtkNew<vtkPlaneCollection> seven;
  for (int k = 0; k < 7; ++k)
  {
    seven->AddItem(MakePlane(0, 0, 0.1 * k, 0, 0, 1));
  }
  cpu->SetClippingPlanes(seven);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(cpu);
  tvtest::Viewer v(cpu, prop, 16, 16);
  v.Window->Render();
  EXPECT_TRUE(errors->ErrorContains("unsupported (at most 6)")) << errors->AllErrors();
}

// Overlapping tets (the stability scene "tangled"): the CPU ray caster starts at the near
// plane and cuts at t_in so that every layer is entered; the GPU ray caster peels every layer
// and cuts. A plane through the scene's centre, facing away from the camera.
TEST(ClipOverlappingMesh, MethodsMatchTheReference)
{
  tv::Scene s;
  std::string e;
  ASSERT_TRUE(tv::MakeScene("tangled", s, e)) << e;
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(s, mesh));
  ASSERT_TRUE(mesh->HasOverlaps());
  const tv::CameraPose pose = s.Pose(0);
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(pose, cam);
  double n[3];
  for (int k = 0; k < 3; ++k)
  {
    n[k] = s.Center[k] - pose.Position[k];
  }
  vtkNew<vtkPlaneCollection> planes;
  planes->AddItem(MakePlane(s.Center[0], s.Center[1], s.Center[2], n[0], n[1] + 0.3, n[2]));
  const std::vector<float> ref = Reference(mesh, s.Property, cam, W, H, planes);
  ExpectPartlyClipped(ref, Reference(mesh, s.Property, cam, W, H, nullptr));
  tv::CPURayCaster rc;
  rc.SetClipPlanes(ToPlanes(planes));
  std::vector<float> cpu;
  ASSERT_TRUE(tvtest::RenderKernel(rc, mesh, s.Property, cam, W, H, cpu));
  ExpectClose(cpu, ref, 2e-3, "cpu tangled");
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  m->SetInputData(s.Grid);
  m->SelectScalarArray(s.Array.c_str());
  m->SetScalarModeToUsePointFieldData();
  m->SetClippingPlanes(planes);
  m->CaptureFloatImageOn();
  tvtest::Viewer v(m, s.Property, W, H);
  tv::ApplyPose(pose, v.Renderer->GetActiveCamera());
  v.Window->Render();
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  ExpectClose(tvtest::Capture(m), ref, 2e-3, "ray cast tangled");
}
