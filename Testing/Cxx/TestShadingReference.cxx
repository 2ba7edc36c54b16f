// SPDX-License-Identifier: BSD-3-Clause
// Volume shading (vtkVolumeProperty::ShadeOn) in the exact reference (tvShading.h), GL-free:
// a slab with a constant gradient lit by the headlight and by a coloured directional light at
// an angle against the closed form (an independent quadrature of the slab's integral times A
// plus S alpha), ambient only = the unshaded image scaled, specular only = S alpha, smooth =
// flat on a linear field, the smooth split's error against a fine quadrature (O(h^2)), and
// the unsupported inputs (positional light).
#include "tvErrorCapture.h"
#include "tvIsoSlab.h"
#include "tvReferenceTestUtils.h"
#include "tvShading.h"
#include "vtkTetraTransferFunction.h"

#include "vtkLight.h"
#include "vtkLightCollection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace
{
using tvtest::slab::Lighting;
using tvtest::slab::Ramp;
constexpr int W = 40, H = 40;

// s = z + 0.5 x over the unit cube: gradient (0.5, 0, 1) everywhere.
double Field(const double* x)
{
  return x[2] + 0.5 * x[0];
}

struct Slab
{
  vtkSmartPointer<vtkVolumeProperty> Prop = Ramp();
  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<vtkCamera> Camera;
  vtkNew<vtkTetraReferenceRenderer> Ref;
  explicit Slab(tvtest::Field f = Field, int n = 3)
  {
    auto grid = tvtest::Box(tvtest::Unit, n, f);
    EXPECT_TRUE(this->Mesh->Build(grid));
    tvtest::slab::SetUpCamera(this->Camera);
    this->Ref->SetMesh(this->Mesh);
    this->Ref->SetProperty(this->Prop);
    this->Ref->SetCamera(this->Camera);
    this->Ref->SetSize(W, H);
  }
  std::vector<float> Render()
  {
    EXPECT_TRUE(this->Ref->Render());
    auto* a = vtkFloatArray::SafeDownCast(this->Ref->GetOutput()->GetPointData()->GetScalars());
    return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * W * H);
  }
  // The ray down -z at (x, y) through the slab (z from 1 to 0).
  void Trace(double x, double y, double rgba[4])
  {
    const double o[3] = { x, y, 2.0 }, d[3] = { 0.0, 0.0, -1.0 };
    EXPECT_TRUE(this->Ref->TraceRay(o, d, 0.0, 4.0, nullptr, rgba));
  }
};

// The unshaded slab at x by an independent quadrature: s from 1 + 0.5 x down to 0.5 x.
void Unshaded(vtkVolumeProperty* p, double x, double q[4])
{
  tvtest::Quadrature(1.0 + 0.5 * x, 0.5 * x, 1.0, p, 4000, q);
}

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
}

TEST(ShadingReference, HeadlightOnASlabIsTheAffineMapOfItsIntegral)
{
  Slab slab;
  Lighting(slab.Prop, 0.2, 0.7, 0.3, 10.0);
  // Headlight: l = v = (0, 0, 1); k = |g . d| / |g| = 1 / sqrt(1.25).
  const double k = 1.0 / std::sqrt(1.25);
  const double A = 0.2 + 0.7 * k, S = 0.3 * std::pow(k, 10.0);
  double maxErr = 0.0;
  for (double x : { 0.1, 0.37, 0.5, 0.83 })
  {
    double got[4], q[4];
    slab.Trace(x, 0.41, got);
    Unshaded(slab.Prop, x, q);
    for (int c = 0; c < 3; ++c)
    {
      maxErr = std::max(maxErr, std::fabs(got[c] - (A * q[c] + S * q[3])));
    }
    maxErr = std::max(maxErr, std::fabs(got[3] - q[3]));
  }
  EXPECT_LT(maxErr, 1e-7);
}

TEST(ShadingReference, ColouredDirectionalLightAtAnAngle)
{
  Slab slab;
  Lighting(slab.Prop, 0.1, 0.8, 0.5, 6.0);
  vtkNew<vtkLight> light;
  light->SetLightTypeToSceneLight();
  light->PositionalOff();
  light->SetPosition(1.0, 0.5, 1.5); // towards the light: (1, 0.5, 1.5) from the origin
  light->SetFocalPoint(0.0, 0.0, 0.0);
  light->SetDiffuseColor(1.0, 0.5, 0.25);
  light->SetSpecularColor(0.5, 1.0, 1.0);
  light->SetIntensity(0.8);
  vtkNew<vtkLight> off; // switched off: no contribution
  off->SetLightTypeToSceneLight();
  off->SwitchOff();
  vtkNew<vtkLightCollection> lights;
  lights->AddItem(light);
  lights->AddItem(off);
  slab.Ref->SetLights(lights);
  // Closed form: n = (0.5, 0, 1) / |.| faces the viewer v = (0, 0, 1); l, h = (l + v) / |.|.
  const double gl = std::sqrt(1.25), ll = std::sqrt(1.0 + 0.25 + 2.25);
  const double n[3] = { 0.5 / gl, 0.0, 1.0 / gl };
  const double l[3] = { 1.0 / ll, 0.5 / ll, 1.5 / ll };
  double h[3] = { l[0], l[1], l[2] + 1.0 };
  const double hl = std::sqrt(Dot(h, h));
  const double cd = Dot(n, l), cs = std::pow(Dot(n, h) / hl, 6.0);
  ASSERT_GT(cd, 0.0);
  const double dc[3] = { 1.0, 0.5, 0.25 }, sc[3] = { 0.5, 1.0, 1.0 };
  double maxErr = 0.0;
  for (double x : { 0.2, 0.6 })
  {
    double got[4], q[4];
    slab.Trace(x, 0.55, got);
    Unshaded(slab.Prop, x, q);
    for (int c = 0; c < 3; ++c)
    {
      const double A = 0.1 + 0.8 * 0.8 * dc[c] * cd, S = 0.5 * 0.8 * sc[c] * cs;
      maxErr = std::max(maxErr, std::fabs(got[c] - (A * q[c] + S * q[3])));
    }
  }
  EXPECT_LT(maxErr, 1e-7);
}

TEST(ShadingReference, AmbientOnlyIsTheUnshadedImageScaled)
{
  Slab slab;
  const std::vector<float> plain = slab.Render();
  Lighting(slab.Prop, 0.6, 0.0, 0.0, 1.0);
  const std::vector<float> lit = slab.Render();
  double maxErr = 0.0, maxAlpha = 0.0;
  for (size_t p = 0; p < plain.size(); p += 4)
  {
    for (int c = 0; c < 3; ++c)
    {
      maxErr = std::max(maxErr, std::fabs(lit[p + c] - 0.6 * plain[p + c]));
    }
    maxErr = std::max(maxErr, std::fabs(static_cast<double>(lit[p + 3]) - plain[p + 3]));
    maxAlpha = std::max(maxAlpha, static_cast<double>(plain[p + 3]));
  }
  EXPECT_GT(maxAlpha, 0.3); // the slab is in the image
  EXPECT_LT(maxErr, 1e-6);
}

TEST(ShadingReference, SpecularOnlyIsSTimesAlpha)
{
  Slab slab;
  Lighting(slab.Prop, 0.0, 0.0, 0.5, 4.0);
  const std::vector<float> img = slab.Render();
  const double S = 0.5 * std::pow(1.0 / std::sqrt(1.25), 4.0);
  double maxErr = 0.0;
  for (size_t p = 0; p < img.size(); p += 4)
  {
    for (int c = 0; c < 3; ++c)
    {
      maxErr = std::max(maxErr, std::fabs(img[p + c] - S * img[p + 3]));
    }
  }
  EXPECT_LT(maxErr, 1e-6);
}

TEST(ShadingReference, SmoothEqualsFlatOnALinearField)
{
  Slab slab;
  Lighting(slab.Prop, 0.2, 0.6, 0.4, 8.0);
  const std::vector<float> flat = slab.Render();
  slab.Prop->SetInterpolationTypeToLinear();
  const std::vector<float> smooth = slab.Render();
  double maxErr = 0.0, maxShift = 0.0;
  Lighting(slab.Prop, 0.2, 0.6, 0.4, 8.0);
  slab.Prop->ShadeOff();
  const std::vector<float> plain = slab.Render();
  for (size_t p = 0; p < flat.size(); ++p)
  {
    maxErr = std::max(maxErr, static_cast<double>(std::fabs(flat[p] - smooth[p])));
    maxShift = std::max(maxShift, static_cast<double>(std::fabs(flat[p] - plain[p])));
  }
  EXPECT_GT(maxShift, 0.01); // shading changes the image
  EXPECT_LT(maxErr, 1e-6);
}

TEST(ShadingReference, SmoothSplitErrorIsSecondOrder)
{
  // One segment, the normal turning from n0 to n1 (a quarter turn), the scalar from 0.1 to
  // 1.8 over L = 1.5, a directional light at an angle and the headlight.
  auto prop = Ramp();
  tv::shade::Model m;
  m.Active = m.Smooth = true;
  m.Ambient = 0.15;
  m.Diffuse = 0.7;
  m.Specular = 0.4;
  m.SpecularPower = 5.0;
  m.Count = 2;
  m.Lights[1].Headlight = false;
  const double l = std::sqrt(0.5);
  m.Lights[1].Direction[0] = l;
  m.Lights[1].Direction[2] = l;
  const double n0[3] = { 0.0, 0.3, 1.0 }, n1[3] = { 1.0, 0.0, 0.2 }, d[3] = { 0.0, 0.0, -1.0 };
  const double s0 = 0.1, s1 = 1.8, L = 1.5;
  vtkNew<vtkTetraTransferFunction> tf;
  ASSERT_TRUE(tf->Build(prop, prop->GetRGBTransferFunction(0)->GetRange()));
  auto integrate = [&](double a, double b, double len, double o[4])
  { tf->IntegrateSegment(a, b, len, o); };
  // The fine quadrature: RK4 with the shaded emission A(n(z)) c(s) + S(n(z)) at every point.
  auto* ctf = prop->GetRGBTransferFunction(0);
  auto* pwf = prop->GetScalarOpacity(0);
  auto emission = [&](double s, double* c, double& tau)
  {
    const double f = (s - s0) / (s1 - s0);
    const double n[3] = { n0[0] + f * (n1[0] - n0[0]), n0[1] + f * (n1[1] - n0[1]),
      n0[2] + f * (n1[2] - n0[2]) };
    double A[3], S[3], rgb[3];
    tv::shade::Terms(m, n, d, A, S);
    ctf->GetColor(s, rgb);
    for (int k = 0; k < 3; ++k)
    {
      c[k] = A[k] * rgb[k] + S[k];
    }
    tau = pwf->GetValue(s);
  };
  double fine[4];
  tvtest::Along(s0, s1, L, emission, { -0.5, 2.0 }, 20000, fine);
  double err[3] = { 0, 0, 0 };
  const int counts[3] = { 8, 16, 32 };
  for (int i = 0; i < 3; ++i)
  {
    m.Subdivisions = counts[i];
    double got[4];
    tv::shade::ShadeSegment(m, n0, n1, d, s0, s1, L, integrate, got);
    for (int c = 0; c < 4; ++c)
    {
      err[i] = std::max(err[i], std::fabs(got[c] - fine[c]));
    }
  }
  std::cout << "smooth split error, N = 8, 16, 32: " << err[0] << " " << err[1] << " " << err[2]
            << "\n";
  // The stated order: halving h divides the error by about 4; the default N = 8 is within
  // 2e-3 on this strongly turning normal.
  EXPECT_LT(err[0], 2e-3);
  EXPECT_GT(err[0] / err[1], 3.0);
  EXPECT_GT(err[1] / err[2], 3.0);
  EXPECT_LT(err[1] / err[2], 5.0);
}

TEST(ShadingReference, PositionalLightIsUnsupported)
{
  Slab slab;
  Lighting(slab.Prop, 0.2, 0.7, 0.3, 10.0);
  vtkNew<vtkLight> light;
  light->PositionalOn();
  vtkNew<vtkLightCollection> lights;
  lights->AddItem(light);
  slab.Ref->SetLights(lights);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(slab.Ref);
  EXPECT_FALSE(slab.Ref->Render());
  EXPECT_TRUE(errors->ErrorContains("positional lights are unsupported")) << errors->AllErrors();
}
