// SPDX-License-Identifier: BSD-3-Clause
// Isosurfaces through vtkOpenGLCellProjectionMapper against the exact reference
// (vtkTetraReferenceRenderer with the same isosurface model, tvIsoSurface.h): images on
// grid16 and bluntfin with a translucent and an opaque surface (Exact and partial
// pre-integration), the window's depth buffer after an opaque surface, the bound on the
// number of isovalues, and vtkTetraVolumeMapper's fallback to cell projection.
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"
#include "tvIsoSurface.h"
#include "tvReferenceTestUtils.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkAbstractMapper.h"
#include "vtkActor.h"
#include "vtkContourValues.h"
#include "vtkPlaneSource.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace
{
using tvtest::Size;
using Image = std::vector<float>;

Image ReferenceImage(vtkUnstructuredGrid* grid, const std::string& array, vtkVolumeProperty* p,
  vtkCamera* cam, int mode, std::vector<float>* depth = nullptr)
{
  return tvtest::Reference(grid, array, false, p, cam, Size, Size, mode, depth);
}

void Shade(vtkVolumeProperty* p)
{
  p->ShadeOn();
  p->SetAmbient(0.3);
  p->SetDiffuse(0.6);
  p->SetSpecular(0.2);
  p->SetSpecularPower(20.0);
}

// The scene's property with a translucent (opacity 0.35) and an opaque (opacity 1) surface
// at 35% and 65% of the scalar range; the opacity nodes there shape the volume too.
vtkSmartPointer<vtkVolumeProperty> IsoProperty(const tv::Scene& s, const double range[2])
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->DeepCopy(s.Property);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->DeepCopy(s.Property->GetScalarOpacity(0));
  const double v1 = range[0] + 0.35 * (range[1] - range[0]);
  const double v2 = range[0] + 0.65 * (range[1] - range[0]);
  pwf->AddPoint(v1, 0.35);
  pwf->AddPoint(v2, 1.0);
  p->SetScalarOpacity(pwf);
  p->GetIsoSurfaceValues()->SetNumberOfContours(0);
  p->GetIsoSurfaceValues()->SetValue(0, v1);
  p->GetIsoSurfaceValues()->SetValue(1, v2);
  Shade(p);
  return p;
}

struct Bound
{
  const char* Scene;
  int Mode;
  double RMSE, MaxAbs, Bad;
};

void CheckScene(const Bound& b)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene(b.Scene, s, error)) << error;
  ASSERT_FALSE(s.CellScalars);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(s, mesh));
  auto p = IsoProperty(s, mesh->GetScalarRange());
  vtkNew<vtkOpenGLCellProjectionMapper> m;
  m->SetInputData(s.Grid);
  m->SelectScalarArray(s.Array.c_str());
  m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SetIntegrationMode(b.Mode);
  m->SetIsoSurfaceMode(vtkOpenGLCellProjectionMapper::IsoSurfacesWithVolume);
  m->CaptureFloatImageOn();
  tvtest::Viewer v(m, p);
  v.Render(s.Pose(0));
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  EXPECT_EQ(m->GetLastIsoSurfaces(), 2);
  const Image img = tvtest::Capture(m);
  ASSERT_EQ(img.size(), static_cast<size_t>(4 * Size * Size));
  const Image ref = ReferenceImage(s.Grid, s.Array, p, v.Renderer->GetActiveCamera(),
    vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  const std::string what = std::string(b.Scene) + " " +
    vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(b.Mode) + " with isosurfaces";
  tvtest::Print(what.c_str(), r);
  EXPECT_EQ(r.NaNPixels, 0);
  EXPECT_LE(r.RMSE, b.RMSE) << what;
  EXPECT_LE(r.MaxAbs, b.MaxAbs) << what;
  EXPECT_LE(r.BadPixels, b.Bad) << what;
  // The surfaces are really there: the image differs from the volume alone by far more.
  m->SetIsoSurfaceMode(vtkOpenGLCellProjectionMapper::IsoSurfacesOff);
  v.Render(s.Pose(0));
  const Image plain = tvtest::Capture(m);
  auto d = vtkTetraImageMetrics::Compare(plain.data(), ref.data(), Size * Size);
  EXPECT_GT(d.RMSE, 10.0 * r.RMSE) << what << ": the surfaces change the image";
}

// Bounds (128 x 128, pose 0). Measured on Mesa llvmpipe (GL 4.5), the same for both modes
// to 3 digits (the partial table's psi error is far below the surfaces' float rounding):
//   grid16:   rmse 3.67e-6, max_abs 3.77e-4, bad_pixels 0
//   bluntfin: rmse 1.82e-5, max_abs 2.29e-3, bad_pixels 0
// Bounds: about 3x the measured rmse and 4x max_abs (max_abs comes from a few pixels where
// a ray grazes a surface: float rounding moves the crossing), and bad_pixels <= 0.1%.
TEST(IsoSurfaceCellProjection, Grid16Exact)
{
  CheckScene({ "grid16", vtkTetraGPUVolumeMapper::Exact, 1e-5, 1.5e-3, 1e-3 });
}

TEST(IsoSurfaceCellProjection, Grid16PartialPreIntegrated)
{
  CheckScene({ "grid16", vtkTetraGPUVolumeMapper::PartialPreIntegrated, 1e-5, 1.5e-3, 1e-3 });
}

TEST(IsoSurfaceCellProjection, BluntfinExact)
{
  CheckScene({ "bluntfin", vtkTetraGPUVolumeMapper::Exact, 5e-5, 1e-2, 1e-3 });
}

TEST(IsoSurfaceCellProjection, BluntfinPartialPreIntegrated)
{
  CheckScene({ "bluntfin", vtkTetraGPUVolumeMapper::PartialPreIntegrated, 5e-5, 1e-2, 1e-3 });
}

// A unit cube with s = z + 0.5 x, an opaque surface at 0.6 (z = 0.6 - 0.5 x), a perspective
// camera down -z, and an opaque quad at z = 1.3 (in front of the cube) over x < 0.5.
struct DepthScene
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkSmartPointer<vtkVolumeProperty> Property;
  vtkNew<vtkOpenGLCellProjectionMapper> Mapper;
  vtkNew<vtkPlaneSource> Plane;
  vtkNew<vtkPolyDataMapper> PlaneMapper;
  vtkNew<vtkActor> Quad;
  std::unique_ptr<tvtest::Viewer> V;
  DepthScene()
  {
    const double b[6] = { 0, 1, 0, 1, 0, 1 };
    this->Grid = tvtest::Box(b, 4, [](const double* x) { return x[2] + 0.5 * x[0]; });
    const double c[3] = { 0.9, 0.6, 0.3 };
    this->Property = tvtest::ConstantProperty(0.75, c, 1.0, 5.0);
    this->Property->GetIsoSurfaceValues()->SetValue(0, 0.6);
    Shade(this->Property);
    this->Mapper->SetInputData(this->Grid);
    this->Mapper->SetIsoSurfaceMode(vtkOpenGLCellProjectionMapper::IsoSurfacesWithVolume);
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

TEST(IsoSurfaceCellProjection, OpaqueSurfaceDepthInTheWindow)
{
  DepthScene s;
  s.V->Volume->VisibilityOff();
  const std::vector<float> z0 = s.Z(); // the quad alone
  s.V->Volume->VisibilityOn();
  const std::vector<float> z1 = s.Z();
  ASSERT_TRUE(s.Mapper->GetLastError().empty()) << s.Mapper->GetLastError();
  std::vector<float> zr;
  ReferenceImage(s.Grid, "s", s.Property, s.V->Renderer->GetActiveCamera(),
    vtkTetraReferenceRenderer::IsoSurfacesWithVolume, &zr);
  // Classify each pixel: surface hit (reference) and quad present; check only pixels whose
  // 3x3 neighbourhood is of one class (the silhouettes are rasterized, not ray cast).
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
  std::cout << "depth: " << surface << " surface pixels, max |z - z_ref| " << maxErr << "; "
            << hidden << " behind the quad, " << untouched << " without a surface" << std::endl;
  EXPECT_GT(surface, Size * Size / 8);
  EXPECT_GT(hidden, Size * Size / 16);
  EXPECT_GT(untouched, Size * Size / 16);
  // Measured 1.2e-7 (a 24-bit depth buffer's step is 6e-8).
  EXPECT_LT(maxErr, 1e-5);

  // Mode off: the volume writes no depth at all.
  s.Mapper->SetIsoSurfaceMode(vtkOpenGLCellProjectionMapper::IsoSurfacesOff);
  EXPECT_EQ(s.Z(), z0);
}

TEST(IsoSurfaceCellProjection, OnlyTheSurfacesAndOffIsThePlainVolume)
{
  DepthScene s;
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
    s.Mapper->SetIsoSurfaceMode(mode);
    s.Z();
    EXPECT_TRUE(s.Mapper->GetLastError().empty()) << s.Mapper->GetLastError();
    return tvtest::Capture(s.Mapper);
  };
  const Image only = run(vtkOpenGLCellProjectionMapper::IsoSurfacesOnly);
  const Image ref = ReferenceImage(s.Grid, "s", p, cam, vtkTetraReferenceRenderer::IsoSurfacesOnly);
  auto r = vtkTetraImageMetrics::Compare(only.data(), ref.data(), Size * Size);
  tvtest::Print("surfaces only", r);
  EXPECT_LE(r.RMSE, 1e-5); // measured 1.4e-7 (max_abs 1.3e-6)
  // Off: the plain volume even though the property holds isovalues; with the list cleared
  // the isosurface shader adds nothing either.
  const Image off = run(vtkOpenGLCellProjectionMapper::IsoSurfacesOff);
  const Image plainRef =
    ReferenceImage(s.Grid, "s", p, cam, vtkTetraReferenceRenderer::IsoSurfacesOff);
  auto ro = vtkTetraImageMetrics::Compare(off.data(), plainRef.data(), Size * Size);
  tvtest::Print("isosurfaces off", ro);
  EXPECT_LE(ro.RMSE, 2e-5); // measured 5.0e-6 (max_abs 1.2e-4)
  p->GetIsoSurfaceValues()->SetNumberOfContours(0);
  const Image none = run(vtkOpenGLCellProjectionMapper::IsoSurfacesWithVolume);
  auto rn = vtkTetraImageMetrics::Compare(none.data(), off.data(), Size * Size);
  tvtest::Print("no isovalues (isosurface shader) against off", rn);
  EXPECT_LE(rn.MaxAbs, 1e-6); // measured 0 (bit-identical)
}

TEST(IsoSurfaceCellProjection, MoreIsovaluesThanTheBoundIsAnError)
{
  DepthScene s;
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
  EXPECT_EQ(s.Mapper->GetLastIsoSurfaces(), tv::iso::MaxSurfaces);
}

TEST(IsoSurfaceCellProjection, VolumeMapperFallsBackToCellProjection)
{
  const double b[6] = { 0, 1, 0, 1, 0, 1 };
  auto grid = tvtest::Box(b, 4, [](const double* x) { return x[2] + 0.5 * x[0]; });
  const double c[3] = { 0.9, 0.6, 0.3 };
  auto p = tvtest::ConstantProperty(0.75, c, 0.5, 1.0);
  p->GetIsoSurfaceValues()->SetValue(0, 0.6);
  vtkNew<vtkTetraVolumeMapper> m;
  m->SetInputData(grid);
  m->CaptureFloatImageOn();
  vtkNew<tv::ErrorCapture> warnings;
  warnings->Watch(m);
  tvtest::Viewer v(m, p);
  // Off the cube's diagonal planes: a pixel ray lying in a face plane of the Kuhn split
  // (x = y here) is a degenerate case of cell projection with or without isosurfaces.
  const tv::CameraPose pose = tv::LookAt({ 0.6, 0.45, 3.2 }, { 0.6, 0.45, 0.5 }, 1.0, 6.0);
  v.Render(pose);
  EXPECT_NE(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::IsoSurfaces)
    << "mode off: the isovalue the property holds does not force cell projection";
  m->SetIsoSurfaceMode(vtkOpenGLCellProjectionMapper::IsoSurfacesWithVolume);
  v.Render(pose);
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CellProjection);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::IsoSurfaces);
  EXPECT_TRUE(warnings->WarningContains("isosurfaces")) << m->GetLastFallbackReason();
  const size_t warned = warnings->Warnings.size();
  v.Render(pose);
  EXPECT_EQ(warnings->Warnings.size(), warned) << "the reason is logged once";
  const Image img = tvtest::Capture(m);
  ASSERT_EQ(img.size(), static_cast<size_t>(4 * Size * Size));
  const Image ref = ReferenceImage(
    grid, "s", p, v.Renderer->GetActiveCamera(), vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  tvtest::Print("vtkTetraVolumeMapper with an isosurface", r);
  EXPECT_LE(r.RMSE, 2e-5); // measured 3.1e-6 (max_abs 1.2e-4)
}
}
