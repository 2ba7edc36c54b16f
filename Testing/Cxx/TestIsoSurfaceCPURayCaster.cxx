// SPDX-License-Identifier: BSD-3-Clause
// Isosurfaces in the CPU ray caster (tvCPURayCaster.h, vtkTetraCPURayCastMapper), the model of
// tvIsoSurface.h: the slab against the closed form (translucent and shaded surface, the surface
// alone), an opaque surface ending the ray at its closed-form parameter with nothing behind it
// showing, scenes against the reference (Exact and partial pre-integration, with and without
// empty-space skipping), cell scalars drawing none, no isovalue giving the plain image bit for
// bit, and the mapper: its image against the reference, the bound on the count and the blend
// modes it refuses with isosurfaces.
#include "tvCPUTestUtils.h"
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"
#include "tvIsoTestUtils.h"
#include "tvReferenceTestUtils.h"
#include "vtkTetraCPURayCastMapper.h"

#include "vtkAbstractMapper.h"
#include "vtkCellData.h"
#include "vtkContourValues.h"
#include "vtkPointDataToCellData.h"
#include "vtkVolumeMapper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

using namespace tvtest;

namespace
{
using tvtest::slab::H;
using tvtest::slab::W;
using Image = std::vector<float>;

// The slab of tvIsoSlab.h under its parallel view down -z (near plane z = 3, far z = -2).
struct Slab
{
  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<vtkCamera> Camera;
  vtkVolumeProperty* Property;
  explicit Slab(vtkVolumeProperty* p)
    : Property(p)
  {
    EXPECT_TRUE(this->Mesh->Build(slab::Grid()));
    slab::SetUpCamera(this->Camera);
  }
  Image Render(int isoMode, float* surfaceT = nullptr)
  {
    tv::CPURayCaster rc;
    KernelOptions opt;
    opt.IsoMode = isoMode;
    opt.SurfaceT = surfaceT;
    Image img;
    EXPECT_TRUE(RenderKernel(rc, this->Mesh, this->Property, this->Camera, W, H, img, opt));
    return img;
  }
  // The largest deviation from the closed form over the pixels well inside the slab.
  double Deviation(
    const Image& img, double v, double tau, double a, bool shade, bool volume, int& checked) const
  {
    double err = 0.0;
    checked = slab::Check(this->Camera, img, v, tau, a, shade, volume, err);
    std::cout << "slab: max deviation from the closed form " << err << " over " << checked
              << " pixels\n";
    return err;
  }
};

// Measured on the slab (float walk and integration against the double closed form): max
// deviation 7e-9 to 1.03e-7 in the cases below. Bound: 1e-6 (10x).
constexpr double SlabBound = 1e-6;
}

TEST(IsoSurfaceCPURayCaster, TranslucentShadedSurfaceInASlab)
{
  // Opacity 0.4 everywhere: the volume has tau = 0.4 / 2, the surface opacity 0.4.
  auto p = tvtest::ConstantProperty(0.75, slab::Color, 0.4, 2.0);
  slab::ShadeOn(p);
  p->GetIsoSurfaceValues()->SetValue(0, 0.75);
  Slab s(p);
  int n = 0;
  EXPECT_LT(s.Deviation(s.Render(tv::iso::WithVolume), 0.75, 0.2, 0.4, true, true, n), SlabBound);
  EXPECT_GT(n, W * H / 3);
  p->ShadeOff(); // the transfer function's colour
  EXPECT_LT(s.Deviation(s.Render(tv::iso::WithVolume), 0.75, 0.2, 0.4, false, true, n), SlabBound);
  // The surface alone.
  EXPECT_LT(s.Deviation(s.Render(tv::iso::Only), 0.75, 0.2, 0.4, false, false, n), SlabBound);
  EXPECT_GT(n, W * H / 3);
}

TEST(IsoSurfaceCPURayCaster, OpaqueSurfaceEndsTheRay)
{
  // Opacity 1: an opaque surface at s = 0.6 (z = 0.6 - 0.5 x); the volume's tau = 1 / 5.
  auto p = tvtest::ConstantProperty(0.75, slab::Color, 1.0, 5.0);
  slab::ShadeOn(p);
  p->GetIsoSurfaceValues()->SetValue(0, 0.6);
  Slab s(p);
  std::vector<float> t(W * H, 2.0f);
  const Image img = s.Render(tv::iso::WithVolume, t.data());
  int n = 0;
  EXPECT_LT(s.Deviation(img, 0.6, 0.2, 1.0, true, true, n), SlabBound);
  // Where the ray ends: the parameter of z = 0.6 - 0.5 x from the near plane (z = 3) to the
  // far one (z = -2); -1 where the ray misses the slab.
  int hits = 0, misses = 0;
  double terr = 0.0;
  for (int j = 0; j < H; ++j)
  {
    for (int i = 0; i < W; ++i)
    {
      double o[3], d[3];
      tvtest::PixelRay(s.Camera, W, H, i, j, o, d);
      const float ti = t[j * W + i];
      if (o[0] < -0.02 || o[0] > 1.02 || o[1] < -0.02 || o[1] > 1.02)
      {
        EXPECT_EQ(ti, -1.0f) << "pixel " << i << " " << j << " misses the slab";
        ++misses;
      }
      else if (o[0] > 0.02 && o[0] < 0.98 && o[1] > 0.02 && o[1] < 0.98)
      {
        terr = std::max(terr, std::fabs(ti - (3.0 - (0.6 - 0.5 * o[0])) / 5.0));
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, W * H / 3);
  EXPECT_GT(misses, 0);
  std::cout << "opaque surface: max deviation of its ray parameter " << terr << "\n";
  EXPECT_LT(terr, 4e-7); // measured 3.9e-8 (the float ray frame)
  // Nothing behind the surface shows: a red volume there (s < 0.6) leaves the image as it is,
  // and without the surface the red shows.
  const Image plain = s.Render(tv::iso::Off);
  vtkColorTransferFunction* ctf = p->GetRGBTransferFunction(0);
  ctf->AddRGBPoint(0.5, 1.0, 0.0, 0.0);
  ctf->AddRGBPoint(0.59, 1.0, 0.0, 0.0);
  ctf->AddRGBPoint(0.5999, slab::Color[0], slab::Color[1], slab::Color[2]);
  EXPECT_LT(tvtest::MaxAbs(img, s.Render(tv::iso::WithVolume)), 1e-7);
  EXPECT_GT(tvtest::MaxAbs(plain, s.Render(tv::iso::Off)), 0.05);
}

namespace
{
struct SceneBound
{
  const char* Scene;
  int Mode;
  double RMSE, MaxAbs;
};

// The kernel against the reference on a scene with IsoProperty's two surfaces (pose 0,
// 96 x 96), with and without empty-space skipping (the same image), and the surfaces alone.
void CheckScene(const SceneBound& b)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene(b.Scene, s, error)) << error;
  ASSERT_FALSE(s.CellScalars);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(s, mesh));
  auto p = IsoProperty(s, mesh->GetScalarRange());
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(s.Pose(0), cam);
  const int n = 96;
  for (int iso : { tv::iso::WithVolume, tv::iso::Only })
  {
    const std::string what = std::string(b.Scene) + " " + tv::integration::ModeName(b.Mode) +
      (iso == tv::iso::Only ? ", surfaces only" : ", with the volume");
    tv::CPURayCaster rc;
    KernelOptions opt;
    opt.Mode = b.Mode;
    opt.IsoMode = iso;
    Image img, walked, ref, plain;
    ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, n, n, img, opt));
    opt.EmptySpaceSkipping = false;
    ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, n, n, walked, opt));
    ASSERT_TRUE(RenderReference(mesh, p, cam, n, n, ref, 0, iso, false));
    ASSERT_TRUE(RenderReference(mesh, p, cam, n, n, plain, 0, tv::iso::Off, false));
    const auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), n * n);
    tvtest::Print(what.c_str(), r);
    EXPECT_EQ(r.NaNPixels, 0) << what;
    EXPECT_LE(r.RMSE, b.RMSE) << what;
    EXPECT_LE(r.MaxAbs, b.MaxAbs) << what;
    EXPECT_LT(tvtest::MaxAbs(img, walked), 1e-6) << what << ": empty-space skipping";
    // The surfaces are really there.
    const auto d = vtkTetraImageMetrics::Compare(plain.data(), ref.data(), n * n);
    EXPECT_GT(d.RMSE, 10.0 * r.RMSE) << what << ": the surfaces change the image";
  }
}
}

// Bounds (96 x 96, pose 0), measured against the double reference (rmse, max_abs; the
// surfaces alone in parentheses):
//   grid16   Exact   8.3e-8, 2.0e-6 (5.0e-9, 6.0e-8)   Partial 9.5e-8, 2.0e-6 (the same)
//   bluntfin Exact   3.5e-8, 1.1e-6 (7.3e-10, 3.0e-8) Partial 3.7e-8, 1.1e-6 (the same)
//   torus    Exact   6.0e-8, 2.8e-6 (5.3e-9, 6.0e-8)
// Bounds: 1e-6 rmse and 3e-5 max_abs (about 10x), far below 1/255.
TEST(IsoSurfaceCPURayCaster, Grid16Exact)
{
  CheckScene({ "grid16", tv::CPURayCaster::Exact, 1e-6, 3e-5 });
}

TEST(IsoSurfaceCPURayCaster, Grid16PartialPreIntegrated)
{
  CheckScene({ "grid16", tv::CPURayCaster::PartialPreIntegrated, 1e-6, 3e-5 });
}

TEST(IsoSurfaceCPURayCaster, BluntfinExact)
{
  CheckScene({ "bluntfin", tv::CPURayCaster::Exact, 1e-6, 3e-5 });
}

TEST(IsoSurfaceCPURayCaster, BluntfinPartialPreIntegrated)
{
  CheckScene({ "bluntfin", tv::CPURayCaster::PartialPreIntegrated, 1e-6, 3e-5 });
}

TEST(IsoSurfaceCPURayCaster, TorusExact)
{
  CheckScene({ "torus", tv::CPURayCaster::Exact, 1e-6, 3e-5 });
}

TEST(IsoSurfaceCPURayCaster, CellScalarsDrawNone)
{
  // s = z + 0.5 x as cell scalars (the cells' means): constant in each tet, no crossing.
  const double b[6] = { 0, 1, 0, 1, 0, 1 };
  auto grid = tvtest::Box(b, 4, slab::Field);
  vtkNew<vtkPointDataToCellData> p2c;
  p2c->SetInputData(grid);
  p2c->Update();
  vtkNew<vtkTetraMesh> mesh;
  mesh->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_DATA);
  ASSERT_TRUE(mesh->Build(p2c->GetOutput()));
  ASSERT_FALSE(mesh->HasPointScalars());
  auto p = tvtest::ConstantProperty(0.75, slab::Color, 0.4, 2.0);
  p->GetIsoSurfaceValues()->SetValue(0, 0.75);
  Slab s(p);
  vtkNew<vtkCamera> cam;
  cam->DeepCopy(s.Camera);
  cam->SetPosition(0.6, 0.45, 3.2); // off the diagonal planes of the Kuhn split
  cam->SetFocalPoint(0.6, 0.45, 0.5);
  tv::CPURayCaster rc;
  Image off, with, only;
  KernelOptions opt;
  ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, W, H, off, opt));
  opt.IsoMode = tv::iso::WithVolume;
  ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, W, H, with, opt));
  opt.IsoMode = tv::iso::Only;
  ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, W, H, only, opt));
  EXPECT_GT(Coverage(off), 0.3);
  EXPECT_EQ(off, with) << "no surface is drawn: the plain image, bit for bit";
  EXPECT_EQ(Coverage(only), 0.0) << "the surfaces alone: nothing";
  // The reference agrees.
  Image ref;
  ASSERT_TRUE(RenderReference(mesh, p, cam, W, H, ref, 0, tv::iso::WithVolume, false));
  EXPECT_LT(tvtest::MaxAbs(with, ref), 1e-5);
}

TEST(IsoSurfaceCPURayCaster, NoIsovalueCrossedIsThePlainImageBitForBit)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(scene, mesh));
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(scene.Pose(0), cam);
  vtkNew<vtkVolumeProperty> p;
  p->DeepCopy(scene.Property);
  const double* range = mesh->GetScalarRange();
  p->GetIsoSurfaceValues()->SetValue(0, 0.5 * (range[0] + range[1]));
  tv::CPURayCaster rc;
  KernelOptions opt;
  Image plain, img;
  ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, 40, 40, plain, opt)); // mode off: ignored
  opt.IsoMode = tv::iso::WithVolume;
  ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, 40, 40, img, opt));
  EXPECT_NE(plain, img) << "an isovalue inside the range changes the image";
  p->GetIsoSurfaceValues()->SetValue(0, range[1] + 1.0);
  ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, 40, 40, img, opt));
  EXPECT_EQ(plain, img) << "an isovalue outside the range is never crossed";
  p->GetIsoSurfaceValues()->SetNumberOfContours(0);
  ASSERT_TRUE(RenderKernel(rc, mesh, p, cam, 40, 40, img, opt));
  EXPECT_EQ(plain, img) << "no isovalue";
}

TEST(IsoSurfaceCPURayCastMapper, MatchesTheReferenceAndRefusesOtherBlendModes)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("bluntfin", s, error)) << error;
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(s, mesh));
  auto p = IsoProperty(s, mesh->GetScalarRange());
  vtkNew<vtkTetraCPURayCastMapper> m;
  m->SetInputData(s.Grid);
  m->SelectScalarArray(s.Array.c_str());
  m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SetIsoSurfaceMode(vtkTetraCPURayCastMapper::IsoSurfacesWithVolume);
  m->CaptureFloatImageOn();
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(m);
  tvtest::Viewer v(m, p);
  v.Render(s.Pose(0));
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  EXPECT_EQ(m->GetLastIsoSurfaces(), 2);
  const Image img = tvtest::Capture(m);
  const Image ref = tvtest::Reference(s.Grid, s.Array, false, p, v.Renderer->GetActiveCamera(),
    Size, Size, vtkTetraReferenceRenderer::IsoSurfacesWithVolume, nullptr, true);
  ASSERT_EQ(img.size(), ref.size());
  const auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  tvtest::Print("mapper, bluntfin with isosurfaces", r);
  EXPECT_LE(r.RMSE, 1e-6); // measured 3.4e-8 (max_abs 1.1e-6)
  EXPECT_EQ(r.NaNPixels, 0);
  // Another blend mode with isosurfaces: unsupported, as in the reference; nothing drawn.
  m->SetBlendMode(vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
  m->CaptureFloatImageOn();
  v.Render(s.Pose(0));
  EXPECT_TRUE(errors->ErrorContains("Isosurfaces with the maximum blend mode are unsupported"))
    << errors->AllErrors();
  EXPECT_TRUE(tvtest::Capture(m).empty()) << "nothing is drawn";
  m->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
  // More isovalues than the bound: an error naming the count and the limit.
  p->GetIsoSurfaceValues()->GenerateValues(tv::iso::MaxSurfaces + 1, 0.1, 1.4);
  v.Render(s.Pose(0));
  EXPECT_TRUE(errors->ErrorContains("9 isovalues")) << errors->AllErrors();
  EXPECT_TRUE(errors->ErrorContains("at most 8")) << errors->AllErrors();
}
