// SPDX-License-Identifier: BSD-3-Clause
// Isosurfaces in the exact reference (vtkTetraReferenceRenderer, tvIsoSurface.h), GL-free:
// a slab with a linear field against the closed form (front volume, shaded surface, back
// volume), an opaque surface hiding the back, the surfaces alone, the depth of the opaque
// surface, the bound on the count, and no isovalues = the plain image, bit for bit.
#include "tvErrorCapture.h"
#include "tvIsoSlab.h"
#include "tvIsoSurface.h"
#include "tvIsoTestUtils.h"
#include "tvReferenceTestUtils.h"
#include "vtkTetraTransferFunction.h"

#include "vtkAbstractMapper.h"
#include "vtkContourValues.h"
#include "vtkMatrix4x4.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
using tvtest::slab::Color;
using tvtest::slab::H;
using tvtest::slab::ShadeOn;
using tvtest::slab::W;

struct Slab
{
  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<vtkCamera> Camera;
  vtkNew<vtkTetraReferenceRenderer> Ref;
  Slab(vtkVolumeProperty* p)
  {
    EXPECT_TRUE(this->Mesh->Build(tvtest::slab::Grid()));
    tvtest::slab::SetUpCamera(this->Camera);
    this->Ref->SetMesh(this->Mesh);
    this->Ref->SetProperty(p);
    this->Ref->SetCamera(this->Camera);
    this->Ref->SetSize(W, H);
    this->Ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  }
  std::vector<float> Render()
  {
    EXPECT_TRUE(this->Ref->Render());
    auto* a = vtkFloatArray::SafeDownCast(this->Ref->GetOutput()->GetPointData()->GetScalars());
    return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * W * H);
  }
};

// Compare every pixel whose ray is well inside the slab with the closed form.
int CheckSlab(Slab& slab, const std::vector<float>& img, double v, double tau, double a, bool shade,
  bool volume, double& maxErr)
{
  // The reference lights the volume too where Shade is on (its ShadeVolume, default on).
  return tvtest::slab::Check(
    slab.Camera, img, v, tau, a, shade, volume, maxErr, slab.Ref->GetShadeVolume());
}
}

TEST(IsoSurfaceReference, TranslucentShadedSurfaceInASlab)
{
  // Opacity 0.4 everywhere: the volume has tau = 0.4 / 2, the surface opacity 0.4.
  auto p = tvtest::ConstantProperty(0.75, Color, 0.4, 2.0);
  ShadeOn(p);
  p->GetIsoSurfaceValues()->SetValue(0, 0.75);
  Slab slab(p);
  const auto img = slab.Render();
  double err = 0.0;
  EXPECT_GT(CheckSlab(slab, img, 0.75, 0.2, 0.4, true, true, err), W * H / 3);
  EXPECT_LT(err, 1e-6) << "max deviation from the closed form";
  // The unshaded surface: the transfer function's colour.
  p->ShadeOff();
  const auto flat = slab.Render();
  EXPECT_GT(CheckSlab(slab, flat, 0.75, 0.2, 0.4, false, true, err), W * H / 3);
  EXPECT_LT(err, 1e-6);
  // The surface alone.
  slab.Ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesOnly);
  const auto only = slab.Render();
  EXPECT_GT(CheckSlab(slab, only, 0.75, 0.2, 0.4, false, false, err), W * H / 3);
  EXPECT_LT(err, 1e-6);
}

TEST(IsoSurfaceReference, OpaqueSurfaceHidesTheBackAndHasItsDepth)
{
  // Opacity 1: an opaque surface; the volume's tau = 1 / 5.
  auto p = tvtest::ConstantProperty(0.75, Color, 1.0, 5.0);
  ShadeOn(p);
  p->GetIsoSurfaceValues()->SetValue(0, 0.6);
  Slab slab(p);
  const auto img = slab.Render();
  double err = 0.0;
  // Expected() with the back volume: it is composited behind alpha 1, so it adds nothing.
  EXPECT_GT(CheckSlab(slab, img, 0.6, 0.2, 1.0, true, true, err), W * H / 3);
  EXPECT_LT(err, 1e-6);
  // Depth: the window depth of z = 0.6 - 0.5 x under the camera's projection where the
  // surface is hit, 1 where the ray misses the slab.
  auto* depth =
    vtkFloatArray::SafeDownCast(slab.Ref->GetDepthOutput()->GetPointData()->GetScalars());
  ASSERT_NE(depth, nullptr);
  vtkMatrix4x4* m = slab.Camera->GetCompositeProjectionTransformMatrix(1.0, -1, 1);
  int hits = 0, misses = 0;
  double derr = 0.0;
  for (int j = 0; j < H; ++j)
  {
    for (int i = 0; i < W; ++i)
    {
      double o[3], d[3];
      tvtest::PixelRay(slab.Camera, W, H, i, j, o, d);
      const float z = depth->GetValue(j * W + i);
      if (o[0] < -0.02 || o[0] > 1.02 || o[1] < -0.02 || o[1] > 1.02)
      {
        EXPECT_EQ(z, 1.0f) << "pixel " << i << " " << j << " misses the slab";
        ++misses;
        continue;
      }
      if (o[0] < 0.02 || o[0] > 0.98 || o[1] < 0.02 || o[1] > 0.98)
      {
        continue;
      }
      double q[4] = { o[0], o[1], 0.6 - 0.5 * o[0], 1.0 };
      m->MultiplyPoint(q, q);
      derr = std::max(derr, std::fabs(z - (0.5 * q[2] / q[3] + 0.5)));
      ++hits;
    }
  }
  EXPECT_GT(hits, W * H / 3);
  EXPECT_GT(misses, 0);
  EXPECT_LT(derr, 1e-6);
}

TEST(IsoSurfaceReference, NoIsovaluesIsThePlainImageBitForBit)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  vtkNew<vtkTetraMesh> mesh;
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName(scene.Array.c_str());
  ASSERT_TRUE(mesh->Build(scene.Grid));
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(scene.Pose(0), cam);
  vtkNew<vtkVolumeProperty> p;
  p->DeepCopy(scene.Property);
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(p);
  ref->SetCamera(cam);
  ref->SetSize(40, 40);
  auto render = [&]()
  {
    EXPECT_TRUE(ref->Render());
    auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
    return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * 40 * 40);
  };
  // Mode off (the default): the property's isovalues are ignored. (A new vtkVolumeProperty
  // holds one, 0; grid16's range is set to hold it below.)
  const double* range = mesh->GetScalarRange();
  const double mid = 0.5 * (range[0] + range[1]);
  p->GetIsoSurfaceValues()->SetValue(0, mid);
  EXPECT_EQ(ref->GetIsoSurfaceMode(), vtkTetraReferenceRenderer::IsoSurfacesOff);
  const auto plain = render();
  // With the volume: an isovalue inside the range changes the image...
  ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  const auto withSurface = render();
  EXPECT_NE(plain, withSurface);
  // ...one outside it is never crossed: the split is not taken, the image is the same;
  p->GetIsoSurfaceValues()->SetValue(0, range[1] + 1.0);
  EXPECT_EQ(plain, render());
  // no isovalue at all: the same.
  p->GetIsoSurfaceValues()->SetNumberOfContours(0);
  EXPECT_EQ(plain, render());
  // Off again with the isovalue back: the plain image.
  p->GetIsoSurfaceValues()->SetValue(0, mid);
  ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesOff);
  EXPECT_EQ(plain, render());
}

TEST(IsoSurfaceReference, MoreIsovaluesThanTheBoundIsAnError)
{
  auto p = tvtest::ConstantProperty(0.75, Color, 0.4, 2.0);
  p->GetIsoSurfaceValues()->GenerateValues(tv::iso::MaxSurfaces + 1, 0.1, 1.4);
  Slab slab(p);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(slab.Ref);
  EXPECT_FALSE(slab.Ref->Render());
  EXPECT_TRUE(errors->ErrorContains("9 isovalues")) << errors->AllErrors();
  EXPECT_TRUE(errors->ErrorContains("at most 8")) << errors->AllErrors();
  // Mode off: the isovalues are not used, no error.
  slab.Ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesOff);
  EXPECT_TRUE(slab.Ref->Render());
  slab.Ref->SetIsoSurfaceMode(vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  // At the bound it renders.
  p->GetIsoSurfaceValues()->GenerateValues(tv::iso::MaxSurfaces, 0.1, 1.4);
  EXPECT_TRUE(slab.Ref->Render());
}

TEST(IsoSurfaceReference, SegmentSplitMatchesTheModel)
{
  // tv::iso::IntegrateWithSurfaces on one segment, both directions: a rising and a falling
  // scalar cross the same surfaces in opposite order, and a crossing on the segment's front
  // end does not count (it belongs to the tet in front).
  tv::iso::Model m;
  m.Count = 2;
  m.Values[0] = 0.3;
  m.Values[1] = 0.6;
  const double c0[4] = { 1, 0, 0, 0.5 }, c1[4] = { 0, 1, 0, 0.25 };
  std::copy(c0, c0 + 4, m.Colors[0]);
  std::copy(c1, c1 + 4, m.Colors[1]);
  auto none = [](double, double, double, double out[4]) { out[0] = out[1] = out[2] = out[3] = 0; };
  double up[4], down[4];
  EXPECT_LT(tv::iso::IntegrateWithSurfaces(m, 0.0, 1.0, 1.0, 1.0, none, up), 0.0);
  EXPECT_LT(tv::iso::IntegrateWithSurfaces(m, 1.0, 0.0, 1.0, 1.0, none, down), 0.0);
  // up: red (0.5) then green (0.25 of the rest): (0.5, 0.125, 0, 0.625)
  EXPECT_NEAR(up[0], 0.5, 1e-15);
  EXPECT_NEAR(up[1], 0.125, 1e-15);
  EXPECT_NEAR(up[3], 0.625, 1e-15);
  // down: green first: (0.375, 0.25, 0, 0.625)
  EXPECT_NEAR(down[0], 0.375, 1e-15);
  EXPECT_NEAR(down[1], 0.25, 1e-15);
  EXPECT_NEAR(down[3], 0.625, 1e-15);
  double front[4];
  tv::iso::IntegrateWithSurfaces(m, 0.3, 0.5, 1.0, 1.0, none, front);
  EXPECT_EQ(front[3], 0.0);
  tv::iso::IntegrateWithSurfaces(m, 0.1, 0.3, 1.0, 1.0, none, front);
  EXPECT_NEAR(front[3], 0.5, 1e-15);
}
