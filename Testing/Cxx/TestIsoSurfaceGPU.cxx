// SPDX-License-Identifier: BSD-3-Clause
// Isosurfaces through the GPU mappers against the exact reference (vtkTetraReferenceRenderer
// with the same isosurface model, tvIsoSurface.h), each test for vtkOpenGLCellProjectionMapper
// and for vtkOpenGLTetraRayCastMapper with both of its walks (re-entry from the BVH in one
// pass, and the per-layer peel): the iso scenes (a translucent and an opaque surface; the
// torus is non-convex, rays re-enter it) in Exact and partial pre-integration, the slab
// against the closed form, the surfaces alone and the mode off, the window's depth buffer
// after an opaque surface, the bound on the number of isovalues, cell scalars (no surfaces);
// then the ray caster's refusal of the other blend modes with isosurfaces, and
// vtkTetraVolumeMapper drawing isosurfaces by ray casting.
#include "tvCPUTestUtils.h"
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"
#include "tvIsoSlab.h"
#include "tvIsoSurface.h"
#include "tvReferenceTestUtils.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkAbstractMapper.h"
#include "vtkActor.h"
#include "vtkCellData.h"
#include "vtkContourValues.h"
#include "vtkDoubleArray.h"
#include "vtkPlaneSource.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

namespace
{
using tvtest::Size;
using Image = std::vector<float>;

using namespace tvtest::gpu;

// Both mappers' IsoSurfaceModes mirror tv::iso::Modes.
void SetIsoSurfaceMode(vtkTetraGPUVolumeMapper* m, int mode)
{
  if (auto* cp = vtkOpenGLCellProjectionMapper::SafeDownCast(m))
  {
    cp->SetIsoSurfaceMode(mode);
  }
  else if (auto* rc = vtkOpenGLTetraRayCastMapper::SafeDownCast(m))
  {
    rc->SetIsoSurfaceMode(mode);
  }
}

int GetLastIsoSurfaces(vtkTetraGPUVolumeMapper* m)
{
  if (auto* cp = vtkOpenGLCellProjectionMapper::SafeDownCast(m))
  {
    return cp->GetLastIsoSurfaces();
  }
  auto* rc = vtkOpenGLTetraRayCastMapper::SafeDownCast(m);
  return rc ? rc->GetLastIsoSurfaces() : -1;
}

Image ReferenceImage(vtkUnstructuredGrid* grid, const std::string& array, vtkVolumeProperty* p,
  vtkCamera* cam, int mode, std::vector<float>* depth = nullptr, bool cells = false)
{
  return tvtest::Reference(grid, array, cells, p, cam, Size, Size, mode, depth);
}

void Shade(vtkVolumeProperty* p)
{
  p->ShadeOn();
  p->SetAmbient(0.3);
  p->SetDiffuse(0.6);
  p->SetSpecular(0.2);
  p->SetSpecularPower(20.0);
}

class IsoSurfaceGPU : public ::testing::TestWithParam<int>
{
protected:
  vtkSmartPointer<vtkTetraGPUVolumeMapper> Make() const
  {
    auto m = MakeMapper(this->GetParam());
    m->CaptureFloatImageOn();
    return m;
  }
  bool RayCast() const { return this->GetParam() != CellProjection; }
};

struct Bound
{
  double RMSE, MaxAbs, Bad;
};

// An iso scene (tvSceneIsoVariants.cxx: a translucent and an opaque surface, shaded) by the
// method against the reference, pose 0, 128 x 128.
void CheckScene(int method, const char* scene, int mode, const Bound& b)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene(scene, s, error)) << error;
  ASSERT_FALSE(s.CellScalars);
  ASSERT_EQ(s.IsoSurfaceMode, tv::iso::WithVolume);
  vtkSmartPointer<vtkTetraGPUVolumeMapper> m = MakeMapper(method);
  m->SetInputData(s.Grid);
  m->SelectScalarArray(s.Array.c_str());
  m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SetIntegrationMode(mode);
  SetIsoSurfaceMode(m, s.IsoSurfaceMode);
  m->CaptureFloatImageOn();
  tvtest::Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  EXPECT_EQ(GetLastIsoSurfaces(m), 2);
  const Image img = tvtest::Capture(m);
  ASSERT_EQ(img.size(), static_cast<size_t>(4 * Size * Size));
  const Image ref = ReferenceImage(s.Grid, s.Array, s.Property, v.Renderer->GetActiveCamera(),
    vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  const std::string what = std::string(scene) + " " + MethodName(method) + " " +
    vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(mode);
  tvtest::Print(what.c_str(), r);
  EXPECT_EQ(r.NaNPixels, 0);
  EXPECT_LE(r.RMSE, b.RMSE) << what;
  EXPECT_LE(r.MaxAbs, b.MaxAbs) << what;
  EXPECT_LE(r.BadPixels, b.Bad) << what;
  // The surfaces are really there: the image differs from the volume alone by far more.
  SetIsoSurfaceMode(m, tv::iso::Off);
  v.Render(s.Pose(0));
  const Image plain = tvtest::Capture(m);
  auto d = vtkTetraImageMetrics::Compare(plain.data(), ref.data(), Size * Size);
  EXPECT_GT(d.RMSE, 10.0 * r.RMSE) << what << ": the surfaces change the image";
}

// Bounds (128 x 128, pose 0), measured on Mesa llvmpipe (GL 4.5), the same for both modes to
// 3 digits (the partial table's psi error is far below the surfaces' float rounding), and for
// the ray caster's two walks to 2 digits:
//   cell projection  grid16   rmse 4.5e-6, max_abs 4.9e-4;  bluntfin rmse 9.7e-6, max_abs 1.8e-3
//                    torus    rmse 2.5e-5, max_abs 4.3e-3, bad_pixels 6.1e-5
//   ray caster       grid16   rmse 1.8e-7, max_abs 7.6e-6;  bluntfin rmse 1.8e-7, max_abs 4.2e-6
//                    torus    rmse 2.0e-7, max_abs 1.1e-5
// Cell projection's max_abs comes from a few pixels where a ray grazes a surface or a tet's
// silhouette (float eye-space planes move the crossing); the ray caster shares each face's
// crossing between its two tets. Bounds: about 3x the measured rmse and 4x max_abs, and
// bad_pixels <= 0.1% (0 for the ray caster).
Bound SceneBound(int method, double cpRMSE, double cpMaxAbs)
{
  return method == CellProjection ? Bound{ cpRMSE, cpMaxAbs, 1e-3 } : Bound{ 1e-6, 5e-5, 0.0 };
}

Bound Grid16Bound(int method)
{
  return SceneBound(method, 1.5e-5, 2e-3);
}

Bound BluntfinBound(int method)
{
  return SceneBound(method, 3e-5, 8e-3);
}

TEST_P(IsoSurfaceGPU, Grid16Exact)
{
  CheckScene(GetParam(), "grid16-iso", vtkTetraGPUVolumeMapper::Exact, Grid16Bound(GetParam()));
}

TEST_P(IsoSurfaceGPU, Grid16PartialPreIntegrated)
{
  CheckScene(GetParam(), "grid16-iso", vtkTetraGPUVolumeMapper::PartialPreIntegrated,
    Grid16Bound(GetParam()));
}

TEST_P(IsoSurfaceGPU, BluntfinExact)
{
  CheckScene(GetParam(), "bluntfin-iso", vtkTetraGPUVolumeMapper::Exact, BluntfinBound(GetParam()));
}

TEST_P(IsoSurfaceGPU, BluntfinPartialPreIntegrated)
{
  CheckScene(GetParam(), "bluntfin-iso", vtkTetraGPUVolumeMapper::PartialPreIntegrated,
    BluntfinBound(GetParam()));
}

// The non-convex torus: rays leave the tube and re-enter it behind the surfaces.
TEST_P(IsoSurfaceGPU, TorusExact)
{
  CheckScene(
    GetParam(), "torus-iso", vtkTetraGPUVolumeMapper::Exact, SceneBound(GetParam(), 1e-4, 2e-2));
}

// The slab of tvIsoSlab.h against its closed form: a translucent shaded surface (the volume
// around it lit too, as the reference lights it), unshaded, alone; an opaque one hiding the
// back. Measured max deviation 1.7e-6 (cell projection) and
// 5.0e-7 (the ray caster): float rounding; bound 1e-5 per channel.
TEST_P(IsoSurfaceGPU, SlabMatchesTheClosedForm)
{
  using namespace tvtest::slab;
  auto grid = Grid();
  auto p = tvtest::ConstantProperty(0.75, Color, 0.4, 2.0); // tau = 0.2, surface opacity 0.4
  ShadeOn(p);
  p->GetIsoSurfaceValues()->SetValue(0, 0.75);
  auto m = this->Make();
  m->SetInputData(grid);
  SetIsoSurfaceMode(m, tv::iso::WithVolume);
  tvtest::Viewer v(m, p, W, H);
  vtkCamera* cam = v.Renderer->GetActiveCamera();
  SetUpCamera(cam);
  auto check = [&](double iso, double tau, double a, bool shade, bool volume, const char* what)
  {
    v.Window->Render();
    ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
    double err = 0.0;
    EXPECT_GT(Check(cam, tvtest::Capture(m), iso, tau, a, shade, volume, err, shade), W * H / 3)
      << what;
    std::cout << MethodName(GetParam()) << " slab, " << what << ": max deviation " << err
              << std::endl;
    EXPECT_LT(err, 1e-5) << what;
  };
  check(0.75, 0.2, 0.4, true, true, "translucent shaded surface");
  p->ShadeOff();
  check(0.75, 0.2, 0.4, false, true, "unshaded surface");
  SetIsoSurfaceMode(m, tv::iso::Only);
  check(0.75, 0.2, 0.4, false, false, "the surface alone");
  // Opacity 1: an opaque surface hides the back volume (tau = 1 / 5).
  auto q = tvtest::ConstantProperty(0.75, Color, 1.0, 5.0);
  ShadeOn(q);
  q->GetIsoSurfaceValues()->SetValue(0, 0.6);
  v.Volume->SetProperty(q);
  SetIsoSurfaceMode(m, tv::iso::WithVolume);
  check(0.6, 0.2, 1.0, true, true, "opaque surface");
}

// A unit cube with s = z + 0.5 x, an opaque surface at 0.6 (z = 0.6 - 0.5 x), a perspective
// camera down -z, and an opaque quad at z = 1.3 (in front of the cube) over x < 0.5.
struct DepthScene
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkSmartPointer<vtkVolumeProperty> Property;
  vtkSmartPointer<vtkTetraGPUVolumeMapper> Mapper;
  vtkNew<vtkPlaneSource> Plane;
  vtkNew<vtkPolyDataMapper> PlaneMapper;
  vtkNew<vtkActor> Quad;
  std::unique_ptr<tvtest::Viewer> V;
  explicit DepthScene(int method)
    : Mapper(MakeMapper(method))
  {
    const double b[6] = { 0, 1, 0, 1, 0, 1 };
    this->Grid = tvtest::Box(b, 4, [](const double* x) { return x[2] + 0.5 * x[0]; });
    const double c[3] = { 0.9, 0.6, 0.3 };
    this->Property = tvtest::ConstantProperty(0.75, c, 1.0, 5.0);
    this->Property->GetIsoSurfaceValues()->SetValue(0, 0.6);
    Shade(this->Property);
    this->Mapper->SetInputData(this->Grid);
    SetIsoSurfaceMode(this->Mapper, tv::iso::WithVolume);
    this->Mapper->CaptureFloatImageOn();
    this->Plane->SetOrigin(-1.0, -1.0, 1.3);
    this->Plane->SetPoint1(0.5, -1.0, 1.3);
    this->Plane->SetPoint2(-1.0, 2.0, 1.3);
    this->PlaneMapper->SetInputConnection(this->Plane->GetOutputPort());
    this->Quad->SetMapper(this->PlaneMapper);
    this->V.reset(new tvtest::Viewer(this->Mapper, this->Property));
    this->V->Renderer->AddActor(this->Quad);
    vtkCamera* cam = this->V->Renderer->GetActiveCamera();
    cam->SetPosition(0.6, 0.45, 3.2);
    cam->SetFocalPoint(0.6, 0.45, 0.5);
    cam->SetViewUp(0, 1, 0);
    cam->SetViewAngle(30.0);
    cam->SetClippingRange(1.0, 6.0);
  }
  std::vector<float> Z()
  {
    this->V->Window->Render();
    std::vector<float> z(Size * Size);
    this->V->Window->GetZbufferData(0, 0, Size - 1, Size - 1, z.data());
    return z;
  }
};

TEST_P(IsoSurfaceGPU, OpaqueSurfaceDepthInTheWindow)
{
  DepthScene s(GetParam());
  s.V->Volume->VisibilityOff();
  const std::vector<float> z0 = s.Z(); // the quad alone
  s.V->Volume->VisibilityOn();
  const std::vector<float> z1 = s.Z();
  ASSERT_TRUE(s.Mapper->GetLastError().empty()) << s.Mapper->GetLastError();
  std::vector<float> zr;
  ReferenceImage(s.Grid, "s", s.Property, s.V->Renderer->GetActiveCamera(),
    vtkTetraReferenceRenderer::IsoSurfacesWithVolume, &zr);
  // Classify each pixel: surface hit (reference) and quad present; check only pixels whose
  // 3x3 neighbourhood is of one class (cell projection's silhouettes are rasterized).
  auto cls = [&](int i, int j)
  { return (zr[j * Size + i] < 1.0f ? 1 : 0) + (z0[j * Size + i] < 1.0f ? 2 : 0); };
  int surface = 0, untouched = 0, hidden = 0;
  double maxErr = 0.0;
  for (int j = 1; j + 1 < Size; ++j)
  {
    for (int i = 1; i + 1 < Size; ++i)
    {
      const int c = cls(i, j);
      bool uniform = true;
      for (int dj = -1; dj <= 1; ++dj)
      {
        for (int di = -1; di <= 1; ++di)
        {
          uniform = uniform && cls(i + di, j + dj) == c;
        }
      }
      if (!uniform)
      {
        continue;
      }
      const int k = j * Size + i;
      if (zr[k] < 1.0f && zr[k] < z0[k])
      {
        maxErr = std::max(maxErr, static_cast<double>(std::fabs(z1[k] - zr[k])));
        ++surface;
      }
      else
      {
        // No surface, or one behind the quad: the depth is the quad's or the clear value.
        EXPECT_EQ(z1[k], z0[k]) << "pixel " << i << " " << j;
        (zr[k] < 1.0f ? hidden : untouched)++;
      }
    }
  }
  std::cout << MethodName(GetParam()) << " depth: " << surface
            << " surface pixels, max |z - z_ref| " << maxErr << "; " << hidden
            << " behind the quad, " << untouched << " without a surface" << std::endl;
  EXPECT_GT(surface, Size * Size / 8);
  EXPECT_GT(hidden, Size * Size / 16);
  EXPECT_GT(untouched, Size * Size / 16);
  // Measured 1.2e-7 by cell projection, 6.0e-8 by the ray caster (a 24-bit depth buffer's
  // step is 6e-8).
  EXPECT_LT(maxErr, 1e-5);

  // Mode off: the volume writes no depth at all.
  SetIsoSurfaceMode(s.Mapper, tv::iso::Off);
  EXPECT_EQ(s.Z(), z0);
}

TEST_P(IsoSurfaceGPU, OnlyTheSurfacesAndOffIsThePlainVolume)
{
  DepthScene s(GetParam());
  s.Quad->VisibilityOff();
  const double c[3] = { 0.9, 0.6, 0.3 };
  auto p = tvtest::ConstantProperty(0.75, c, 0.5, 1.0);
  p->GetIsoSurfaceValues()->SetValue(0, 0.6);
  p->GetIsoSurfaceValues()->SetValue(1, 0.9);
  Shade(p);
  s.V->Volume->SetProperty(p);
  vtkCamera* cam = s.V->Renderer->GetActiveCamera();
  auto run = [&](int mode)
  {
    SetIsoSurfaceMode(s.Mapper, mode);
    s.Z();
    EXPECT_TRUE(s.Mapper->GetLastError().empty()) << s.Mapper->GetLastError();
    return tvtest::Capture(s.Mapper);
  };
  const Image only = run(tv::iso::Only);
  const Image ref = ReferenceImage(s.Grid, "s", p, cam, vtkTetraReferenceRenderer::IsoSurfacesOnly);
  auto r = vtkTetraImageMetrics::Compare(only.data(), ref.data(), Size * Size);
  tvtest::Print("surfaces only", r);
  EXPECT_LE(r.RMSE, 1e-5); // measured 1.4e-7 (cell projection), 3.9e-8 (ray caster)
  // Off: the plain volume even though the property holds isovalues; with the list cleared
  // the isosurface shader adds nothing either.
  const Image off = run(tv::iso::Off);
  const Image plainRef =
    ReferenceImage(s.Grid, "s", p, cam, vtkTetraReferenceRenderer::IsoSurfacesOff);
  auto ro = vtkTetraImageMetrics::Compare(off.data(), plainRef.data(), Size * Size);
  tvtest::Print("isosurfaces off", ro);
  EXPECT_LE(ro.RMSE, 2e-5); // measured 5.0e-6 (cell projection), 3.2e-7 (ray caster)
  p->GetIsoSurfaceValues()->SetNumberOfContours(0);
  const Image none = run(tv::iso::WithVolume);
  auto rn = vtkTetraImageMetrics::Compare(none.data(), off.data(), Size * Size);
  tvtest::Print("no isovalues (isosurface shader) against off", rn);
  EXPECT_LE(rn.MaxAbs, 1e-6); // measured 0 (bit-identical)
}

TEST_P(IsoSurfaceGPU, MoreIsovaluesThanTheBoundIsAnError)
{
  DepthScene s(GetParam());
  s.Property->GetIsoSurfaceValues()->GenerateValues(tv::iso::MaxSurfaces + 1, 0.1, 1.4);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(s.Mapper);
  s.Z();
  EXPECT_TRUE(errors->ErrorContains("9 isovalues")) << errors->AllErrors();
  EXPECT_TRUE(errors->ErrorContains("at most 8")) << errors->AllErrors();
  EXPECT_FALSE(s.Mapper->GetLastError().empty());
  EXPECT_TRUE(tvtest::Capture(s.Mapper).empty()) << "nothing is drawn";
  s.Property->GetIsoSurfaceValues()->GenerateValues(tv::iso::MaxSurfaces, 0.1, 1.4);
  s.Z();
  EXPECT_TRUE(s.Mapper->GetLastError().empty()) << s.Mapper->GetLastError();
  EXPECT_EQ(GetLastIsoSurfaces(s.Mapper), tv::iso::MaxSurfaces);
}

// Cell scalars are constant in a tet and cross no isovalue: the surfaces alone draw nothing,
// and with the volume the image is the plain volume's (as the reference's).
TEST_P(IsoSurfaceGPU, CellScalarsDrawNoSurfaces)
{
  DepthScene s(GetParam());
  s.Quad->VisibilityOff();
  vtkNew<vtkDoubleArray> cs;
  cs->SetName("c");
  for (vtkIdType c = 0; c < s.Grid->GetNumberOfCells(); ++c)
  {
    double b[6];
    s.Grid->GetCell(c)->GetBounds(b);
    cs->InsertNextValue(0.5 * (b[4] + b[5]) + 0.25 * (b[0] + b[1])); // s at the cell's centre
  }
  s.Grid->GetCellData()->AddArray(cs);
  s.Mapper->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_FIELD_DATA);
  s.Mapper->SelectScalarArray("c");
  const double c[3] = { 0.9, 0.6, 0.3 };
  auto p = tvtest::ConstantProperty(0.75, c, 0.5, 1.0);
  p->GetIsoSurfaceValues()->SetValue(0, 0.6);
  s.V->Volume->SetProperty(p);
  auto run = [&](int mode)
  {
    SetIsoSurfaceMode(s.Mapper, mode);
    s.Z();
    EXPECT_TRUE(s.Mapper->GetLastError().empty()) << s.Mapper->GetLastError();
    return tvtest::Capture(s.Mapper);
  };
  const Image only = run(tv::iso::Only);
  ASSERT_EQ(only.size(), static_cast<size_t>(4 * Size * Size));
  const Image none(only.size(), 0.0f);
  EXPECT_EQ(tvtest::MaxAbs(only, none), 0.0) << "no surface in a constant cell";
  const Image with = run(tv::iso::WithVolume);
  const Image off = run(tv::iso::Off);
  EXPECT_GT(tvtest::Coverage(off), 0.2) << "the volume is drawn";
  EXPECT_LE(tvtest::MaxAbs(with, off), 1e-6) << "the surfaces add nothing";
  const Image ref = ReferenceImage(s.Grid, "c", p, s.V->Renderer->GetActiveCamera(),
    vtkTetraReferenceRenderer::IsoSurfacesWithVolume, nullptr, true);
  auto r = vtkTetraImageMetrics::Compare(with.data(), ref.data(), Size * Size);
  tvtest::Print("cell scalars with isosurfaces", r);
  EXPECT_LE(r.RMSE, 2e-5); // measured 5.0e-6 (cell projection), 3.2e-7 (ray caster)
}

INSTANTIATE_TEST_SUITE_P(Methods, IsoSurfaceGPU,
  ::testing::Values(CellProjection, RayCastBVH, RayCastPeel),
  [](const ::testing::TestParamInfo<int>& info) { return std::string(MethodName(info.param)); });

// The ray caster draws isosurfaces in composite only, as the reference: another blend mode
// says "unsupported" and draws nothing.
TEST(IsoSurfaceRayCast, OtherBlendModesAreUnsupported)
{
  DepthScene s(RayCastBVH);
  s.Mapper->SetBlendMode(tv::blend::Maximum);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(s.Mapper);
  s.Z();
  EXPECT_TRUE(errors->ErrorContains("Isosurfaces with the maximum blend mode are unsupported") ||
    errors->ErrorContains("isosurfaces with the maximum blend mode are unsupported"))
    << errors->AllErrors();
  EXPECT_TRUE(tvtest::Capture(s.Mapper).empty()) << "nothing is drawn";
  SetIsoSurfaceMode(s.Mapper, tv::iso::Off);
  s.Z();
  EXPECT_TRUE(s.Mapper->GetLastError().empty()) << s.Mapper->GetLastError();
}

// vtkTetraVolumeMapper (Auto, the GPU methods' rules) draws isosurfaces by ray casting, with no
// fallback; SetMethod(CellProjection) draws the same image.
TEST(IsoSurfaceVolumeMapper, DrawsThemByRayCasting)
{
  const double b[6] = { 0, 1, 0, 1, 0, 1 };
  auto grid = tvtest::Box(b, 4, [](const double* x) { return x[2] + 0.5 * x[0]; });
  const double c[3] = { 0.9, 0.6, 0.3 };
  auto p = tvtest::ConstantProperty(0.75, c, 0.5, 1.0);
  p->GetIsoSurfaceValues()->SetValue(0, 0.6);
  vtkNew<vtkTetraVolumeMapper> m;
  m->SetInputData(grid);
  m->SetAllowSoftwareGL(true); // the GPU methods' own rules on a software GL
  m->CaptureFloatImageOn();
  tvtest::Viewer v(m, p);
  // Off the cube's diagonal planes: a pixel ray lying in a face plane of the Kuhn split
  // (x = y here) is a degenerate case of cell projection with or without isosurfaces.
  const tv::CameraPose pose = tv::LookAt({ 0.6, 0.45, 3.2 }, { 0.6, 0.45, 0.5 }, 1.0, 6.0);
  m->SetIsoSurfaceMode(tv::iso::WithVolume);
  v.Render(pose);
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::RayCast) << m->GetLastFallbackReason();
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::NoFallback);
  EXPECT_EQ(m->GetRayCastMapper()->GetLastIsoSurfaces(), 1);
  const Image img = tvtest::Capture(m);
  ASSERT_EQ(img.size(), static_cast<size_t>(4 * Size * Size));
  const Image ref = ReferenceImage(
    grid, "s", p, v.Renderer->GetActiveCamera(), vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  tvtest::Print("vtkTetraVolumeMapper with an isosurface (ray casting)", r);
  EXPECT_LE(r.RMSE, 2e-5); // measured 1.9e-7 (max_abs 8.0e-7)
  m->SetMethod(vtkTetraVolumeMapper::CellProjection);
  v.Render(pose);
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CellProjection);
  const Image cp = tvtest::Capture(m);
  ASSERT_EQ(cp.size(), img.size());
  auto rc = vtkTetraImageMetrics::Compare(cp.data(), ref.data(), Size * Size);
  tvtest::Print("vtkTetraVolumeMapper with an isosurface (cell projection)", rc);
  EXPECT_LE(rc.RMSE, 2e-5); // measured 3.1e-6 (max_abs 1.2e-4)
}
}
