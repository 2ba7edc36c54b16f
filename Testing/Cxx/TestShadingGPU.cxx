// SPDX-License-Identifier: BSD-3-Clause
// Volume shading (vtkVolumeProperty::ShadeOn, tvShading.h) in the GPU mappers, each test for
// vtkOpenGLCellProjectionMapper and for vtkOpenGLTetraRayCastMapper with both of its walks
// (re-entry from the BVH in one pass, and the per-layer peel): the slab of TestShadingReference
// against its closed form (the renderer's headlight, a coloured directional light at an angle,
// ambient only, specular only), every integration mode shaded (the affine map of its own
// unshaded image), the shaded torus (flat and smooth normals) and coloured scene and camera
// lights on a rotated volume against the reference, a positional light refused,
// and the normals' buffer in the memory report only while shading.
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"
#include "tvIsoSlab.h"
#include "tvReferenceTestUtils.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"

#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkTransform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace
{
using tvtest::slab::Lighting;
using tvtest::slab::Ramp;
using Image = std::vector<float>;

using namespace tvtest::gpu;

// A mapper of `method` that keeps its float image.
vtkSmartPointer<vtkTetraGPUVolumeMapper> CapturingMapper(int method)
{
  vtkSmartPointer<vtkTetraGPUVolumeMapper> m = MakeMapper(method);
  m->CaptureFloatImageOn();
  return m;
}

// Per channel the shaded emission's affine map (A, S) of the slab's constant normal.
struct Affine
{
  double A[3], S[3];
};

// The slab of tvIsoSlab.h (s = z + 0.5 x over the unit cube, gradient (0.5, 0, 1)) seen down
// -z by a parallel camera through a GPU mapper.
class ShadingGPU : public ::testing::TestWithParam<int>
{
protected:
  void SetUp() override
  {
    this->Mapper = CapturingMapper(this->GetParam());
    this->Grid = tvtest::slab::Grid();
    this->Mapper->SetInputData(this->Grid);
    this->V.reset(new tvtest::Viewer(this->Mapper, this->Prop, tvtest::slab::W, tvtest::slab::H));
    tvtest::slab::SetUpCamera(this->V->Renderer->GetActiveCamera());
  }

  Image Render()
  {
    this->V->Window->Render();
    EXPECT_TRUE(this->Mapper->GetLastError().empty()) << this->Mapper->GetLastError();
    return tvtest::Capture(this->Mapper);
  }

  // Every pixel well inside the slab against (A q + S alpha, alpha), q the unshaded slab by an
  // independent quadrature (s from 1 + 0.5 x down to 0.5 x; one per column); the largest
  // deviation, after checking that most of the image was compared.
  double AgainstClosedForm(const Image& img, const Affine& f)
  {
    using namespace tvtest::slab;
    vtkCamera* cam = this->V->Renderer->GetActiveCamera();
    std::map<double, std::vector<double>> unshaded;
    double maxErr = 0.0;
    int checked = 0;
    EXPECT_EQ(img.size(), static_cast<size_t>(4 * W * H));
    for (int j = 0; j < H && img.size() == static_cast<size_t>(4 * W * H); ++j)
    {
      for (int i = 0; i < W; ++i)
      {
        double o[3], d[3];
        tvtest::PixelRay(cam, W, H, i, j, o, d);
        if (o[0] < 0.02 || o[0] > 0.98 || o[1] < 0.02 || o[1] > 0.98)
        {
          continue;
        }
        std::vector<double>& q = unshaded[o[0]];
        if (q.empty())
        {
          q.resize(4);
          tvtest::Quadrature(1.0 + 0.5 * o[0], 0.5 * o[0], 1.0, this->Prop, 4000, q.data());
        }
        const float* px = img.data() + 4 * (j * W + i);
        for (int c = 0; c < 3; ++c)
        {
          maxErr = std::max(maxErr, std::fabs(px[c] - (f.A[c] * q[c] + f.S[c] * q[3])));
        }
        maxErr = std::max(maxErr, std::fabs(px[3] - q[3]));
        ++checked;
      }
    }
    EXPECT_GT(checked, W * H / 3);
    return maxErr;
  }

  vtkSmartPointer<vtkVolumeProperty> Prop = Ramp();
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkSmartPointer<vtkTetraGPUVolumeMapper> Mapper;
  std::unique_ptr<tvtest::Viewer> V;
};

// The closed forms' bound. Measured on Mesa llvmpipe (GL 4.5) at most 8.3e-7 for every
// method and light (float integration and rounding).
constexpr double SlabTolerance = 1e-5;

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
}

TEST_P(ShadingGPU, HeadlightOnASlab)
{
  Lighting(this->Prop, 0.2, 0.7, 0.3, 10.0);
  // The renderer's automatic headlight: l = v = (0, 0, 1); k = |g . d| / |g| = 1 / sqrt(1.25).
  const double k = 1.0 / std::sqrt(1.25);
  Affine f;
  for (int c = 0; c < 3; ++c)
  {
    f.A[c] = 0.2 + 0.7 * k;
    f.S[c] = 0.3 * std::pow(k, 10.0);
  }
  const double err = this->AgainstClosedForm(this->Render(), f);
  std::cout << MethodName(GetParam()) << " headlight slab: max deviation " << err << std::endl;
  EXPECT_LT(err, SlabTolerance);
}

TEST_P(ShadingGPU, ColouredDirectionalLightAtAnAngle)
{
  Lighting(this->Prop, 0.1, 0.8, 0.5, 6.0);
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
  this->V->Renderer->AddLight(light);
  this->V->Renderer->AddLight(off);
  // n = (0.5, 0, 1) / |.| faces the viewer v = (0, 0, 1); l, h = (l + v) / |.|.
  const double gl = std::sqrt(1.25), ll = std::sqrt(1.0 + 0.25 + 2.25);
  const double n[3] = { 0.5 / gl, 0.0, 1.0 / gl };
  const double l[3] = { 1.0 / ll, 0.5 / ll, 1.5 / ll };
  const double h[3] = { l[0], l[1], l[2] + 1.0 };
  const double cd = Dot(n, l), cs = std::pow(Dot(n, h) / std::sqrt(Dot(h, h)), 6.0);
  ASSERT_GT(cd, 0.0);
  const double dc[3] = { 1.0, 0.5, 0.25 }, sc[3] = { 0.5, 1.0, 1.0 };
  Affine f;
  for (int c = 0; c < 3; ++c)
  {
    f.A[c] = 0.1 + 0.8 * 0.8 * dc[c] * cd;
    f.S[c] = 0.5 * 0.8 * sc[c] * cs;
  }
  const double err = this->AgainstClosedForm(this->Render(), f);
  std::cout << MethodName(GetParam()) << " coloured light slab: max deviation " << err << std::endl;
  EXPECT_LT(err, SlabTolerance);
}

TEST_P(ShadingGPU, AmbientOnlyAndSpecularOnly)
{
  Lighting(this->Prop, 0.6, 0.0, 0.0, 1.0);
  const Affine ambient = { { 0.6, 0.6, 0.6 }, { 0.0, 0.0, 0.0 } };
  const double errA = this->AgainstClosedForm(this->Render(), ambient);
  Lighting(this->Prop, 0.0, 0.0, 0.5, 4.0);
  const double s = 0.5 * std::pow(1.0 / std::sqrt(1.25), 4.0);
  const Affine specular = { { 0.0, 0.0, 0.0 }, { s, s, s } };
  const double errS = this->AgainstClosedForm(this->Render(), specular);
  std::cout << MethodName(GetParam()) << " ambient only " << errA << ", specular only " << errS
            << std::endl;
  EXPECT_LT(errA, SlabTolerance);
  EXPECT_LT(errS, SlabTolerance);
}

// Flat normals shade whatever (rgb, alpha) a mode integrates: per mode the shaded image is the
// affine map of the same mode's unshaded image (float rounding: measured at most 1e-7).
TEST_P(ShadingGPU, EveryIntegrationModeShades)
{
  const double k = 1.0 / std::sqrt(1.25);
  const double A = 0.25 + 0.65 * k, S = 0.35 * std::pow(k, 12.0);
  const int modes[4] = { vtkTetraGPUVolumeMapper::Constant, vtkTetraGPUVolumeMapper::PreIntegrated,
    vtkTetraGPUVolumeMapper::PartialPreIntegrated, vtkTetraGPUVolumeMapper::Exact };
  Image plain[4];
  for (int i = 0; i < 4; ++i) // the unshaded images first: one shader program for each pass
  {
    this->Mapper->SetIntegrationMode(modes[i]);
    plain[i] = this->Render();
  }
  Lighting(this->Prop, 0.25, 0.65, 0.35, 12.0);
  for (int i = 0; i < 4; ++i)
  {
    this->Mapper->SetIntegrationMode(modes[i]);
    const Image lit = this->Render();
    EXPECT_EQ(this->Mapper->GetLastIntegrationMode(), modes[i]);
    ASSERT_EQ(plain[i].size(), lit.size());
    double maxErr = 0.0, maxAlpha = 0.0;
    const Image& u = plain[i];
    for (size_t p = 0; p < u.size(); p += 4)
    {
      for (int c = 0; c < 3; ++c)
      {
        maxErr = std::max(maxErr, std::fabs(lit[p + c] - (A * u[p + c] + S * u[p + 3])));
      }
      maxErr = std::max(maxErr, static_cast<double>(std::fabs(lit[p + 3] - u[p + 3])));
      maxAlpha = std::max(maxAlpha, static_cast<double>(u[p + 3]));
    }
    const char* name = vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(modes[i]);
    std::cout << MethodName(GetParam()) << " " << name << ": max deviation " << maxErr << "\n";
    EXPECT_GT(maxAlpha, 0.3) << name; // the slab is in the image
    EXPECT_LT(maxErr, 1e-6) << name;
  }
}

TEST_P(ShadingGPU, PositionalLightIsRefused)
{
  Lighting(this->Prop, 0.2, 0.7, 0.3, 10.0);
  vtkNew<vtkLight> light;
  light->PositionalOn();
  this->V->Renderer->AddLight(light);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(this->Mapper);
  this->V->Window->Render();
  EXPECT_NE(
    this->Mapper->GetLastError().find("positional lights are unsupported"), std::string::npos)
    << this->Mapper->GetLastError();
  EXPECT_TRUE(errors->ErrorContains("cannot shade")) << errors->AllErrors();
  EXPECT_TRUE(tvtest::Capture(this->Mapper).empty()); // nothing drawn
}

TEST_P(ShadingGPU, NormalsOnTheGPUOnlyWhileShading)
{
  this->Render();
  const double plain = this->Mapper->GetGPUBytesPerTet();
  Lighting(this->Prop, 0.2, 0.7, 0.3, 10.0);
  this->Render();
  const double flat = this->Mapper->GetGPUBytesPerTet();
  EXPECT_DOUBLE_EQ(flat - plain, 16.0); // one RGBA32F gradient per tet
  this->Prop->SetInterpolationTypeToLinear();
  this->Render();
  const double np = this->Mapper->GetMesh()->GetNumberOfPoints();
  const double nt = this->Mapper->GetMesh()->GetNumberOfTets();
  EXPECT_NEAR(this->Mapper->GetGPUBytesPerTet() - plain, 16.0 * np / nt, 1e-9); // per point
  this->Prop->ShadeOff();
  this->Render();
  EXPECT_DOUBLE_EQ(this->Mapper->GetGPUBytesPerTet(), plain);
}

namespace
{
// A scene's float image by `method` against `ref`, and against the same mapper's unshaded
// image (shading must change the image by far more than the difference).
void CheckScene(int method, const tv::Scene& s, tvtest::Viewer& v, vtkTetraGPUVolumeMapper* m,
  const Image& ref, const std::string& what, double bound)
{
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  const Image img = tvtest::Capture(m);
  ASSERT_EQ(img.size(), ref.size());
  const int n = tvtest::Size * tvtest::Size;
  const auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), n);
  const std::string name = what + " " + MethodName(method);
  tvtest::Print(name.c_str(), r);
  EXPECT_LE(r.RMSE, bound) << name;
  EXPECT_EQ(r.NaNPixels, 0) << name;
  s.Property->ShadeOff();
  v.Window->Render();
  const Image plain = tvtest::Capture(m);
  s.Property->ShadeOn();
  ASSERT_EQ(plain.size(), ref.size());
  const auto d = vtkTetraImageMetrics::Compare(plain.data(), ref.data(), n);
  EXPECT_GT(d.RMSE, 10.0 * r.RMSE) << name << ": shading changes the image";
}

tv::Scene LoadScene(const char* name)
{
  tv::Scene s;
  std::string error;
  EXPECT_TRUE(tv::MakeScene(name, s, error)) << error;
  EXPECT_TRUE(s.Property->GetShade());
  return s;
}

// A shaded scene variant at 128 x 128, pose 0, with the renderer's headlight; `smooth`: with
// linear interpolation (smooth normals).
void CheckShadedScene(int method, const char* name, bool smooth, double bound)
{
  tv::Scene s = LoadScene(name);
  if (smooth)
  {
    s.Property->SetInterpolationTypeToLinear();
  }
  auto m = CapturingMapper(method);
  m->SetInputData(s.Grid);
  tv::SelectSceneArray(s, m);
  tvtest::Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  const Image ref =
    tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, v.Renderer->GetActiveCamera());
  CheckScene(method, s, v, m, ref, std::string(name) + (smooth ? " smooth" : ""), bound);
}
}

// The shaded torus against the reference, flat (the scene variant) and smooth (the mesh of
// loxpost-shade's kind at a fraction of its reference's cost; loxpost-shade itself is in the
// benchmark: rmse 5.2e-5 by cp-exact and 8.0e-6 by rc-exact at 256 x 256). Required: rmse
// <= 1/255; measured on Mesa llvmpipe (GL 4.5), the ray caster's two walks alike:
//   flat    cell projection rmse 1.4e-5 (max_abs 2.1e-3), ray caster 1.9e-7
//   smooth  cell projection rmse 1.4e-5 (max_abs 2.1e-3), ray caster 1.8e-6
// Cell projection's max_abs is at silhouettes (its float eye-space planes); the ray caster's
// smooth error is the float barycentric interpolation of the vertex gradients (design.md
// section 12). Bounds: about 4x the measured rmse.
TEST_P(ShadingGPU, TorusFlatMatchesTheReference)
{
  CheckShadedScene(GetParam(), "torus-shade", false, GetParam() == CellProjection ? 6e-5 : 1e-6);
}

TEST_P(ShadingGPU, TorusSmoothMatchesTheReference)
{
  CheckShadedScene(GetParam(), "torus-shade", true, GetParam() == CellProjection ? 6e-5 : 1e-5);
}

// Smooth normals on the torus with a coloured scene light and a camera light, the volume
// rotated: the reference sees the mesh from the camera and the scene light moved into its frame.
TEST_P(ShadingGPU, ColouredLightsOnARotatedVolume)
{
  tv::Scene s = LoadScene("torus-shade");
  s.Property->SetInterpolationTypeToLinear();
  auto m = CapturingMapper(GetParam());
  m->SetInputData(s.Grid);
  tv::SelectSceneArray(s, m);
  tvtest::Viewer v(m, s.Property);
  vtkNew<vtkLight> scene, camera;
  scene->SetLightTypeToSceneLight();
  scene->PositionalOff();
  scene->SetPosition(2.0, 3.0, 1.0);
  scene->SetFocalPoint(0.0, 0.0, 0.0);
  scene->SetDiffuseColor(1.0, 0.7, 0.4);
  scene->SetSpecularColor(0.6, 0.8, 1.0);
  scene->SetIntensity(0.7);
  camera->SetLightTypeToCameraLight();
  camera->PositionalOff();
  camera->SetPosition(-1.0, 0.5, 1.0); // in the camera's frame
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetIntensity(0.5);
  v.Renderer->AddLight(scene);
  v.Renderer->AddLight(camera);
  vtkNew<vtkTransform> rot;
  rot->RotateWXYZ(35.0, 0.3, 1.0, 0.2);
  v.Volume->SetUserTransform(rot);
  v.Render(s.Pose(1));
  vtkNew<vtkTransform> inverse;
  inverse->SetMatrix(rot->GetMatrix());
  inverse->Inverse();
  vtkNew<vtkCamera> meshCamera;
  meshCamera->DeepCopy(v.Renderer->GetActiveCamera());
  meshCamera->ApplyTransform(inverse);
  vtkNew<vtkLight> sceneInMesh;
  sceneInMesh->DeepCopy(scene);
  double p[3], f[3];
  inverse->TransformPoint(scene->GetPosition(), p);
  inverse->TransformPoint(scene->GetFocalPoint(), f);
  sceneInMesh->SetPosition(p);
  sceneInMesh->SetFocalPoint(f);
  vtkNew<vtkLightCollection> meshLights;
  meshLights->AddItem(sceneInMesh);
  meshLights->AddItem(camera);
  const Image ref = tvtest::Reference(s.Grid, s.Array, s.CellScalars, s.Property, meshCamera,
    tvtest::Size, tvtest::Size, 0, nullptr, true, meshLights);
  // Measured rmse: cell projection 1.7e-5, the ray caster 1.8e-6 (BVH) and 2.3e-6 (peel).
  CheckScene(GetParam(), s, v, m, ref, "torus, two lights, rotated",
    GetParam() == CellProjection ? 6e-5 : 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Methods, ShadingGPU,
  ::testing::Values(CellProjection, RayCastBVH, RayCastPeel),
  [](const ::testing::TestParamInfo<int>& info) { return std::string(MethodName(info.param)); });
