// SPDX-License-Identifier: BSD-3-Clause
// Cell projection of meshes whose tets overlap (vtkOpenGLCellProjectionMapper's per-pixel
// layers): two interpenetrating tets that some rays enter in one order and some in the other
// (so no order of the two tets is right for the frame) against the layer order in closed
// form; and the fragment pool's overflow paths (a pool grown from a tiny first capacity, and
// an image drawn in bands under a tiny bound) giving the image the default pool gives.
#include "tvGPUTestUtils.h"
#include "tvReferenceTestUtils.h"
#include "tvScenes.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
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

// Tet A: base on z = 0, apex at height 1.6; tet B: base on z = 1, apex below. Seen from
// above, a ray near A's apex enters A first (above z = 1), one farther out enters B first.
const double TetA[4][3] = { { -1, -1, 0 }, { 2, -1, 0 }, { -1, 2, 0 }, { 0.3, 0.3, 1.6 } };
const double TetB[4][3] = { { -0.8, -0.8, 1 }, { 1.8, -0.8, 1 }, { -0.8, 1.8, 1 },
  { 0.4, 0.4, -0.4 } };
constexpr double Tau = 0.8; // attenuation per unit length of both tets

vtkSmartPointer<vtkUnstructuredGrid> TwoTets()
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> s;
  s->SetName("scalar");
  for (int t = 0; t < 2; ++t)
  {
    for (int i = 0; i < 4; ++i)
    {
      pts->InsertNextPoint(t == 0 ? TetA[i] : TetB[i]);
      s->InsertNextValue(t); // A: 0 (red), B: 1 (blue)
    }
  }
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->SetPoints(pts);
  vtkIdType a[4] = { 0, 1, 2, 3 }, b[4] = { 4, 5, 6, 7 };
  g->InsertNextCell(VTK_TETRA, 4, a);
  g->InsertNextCell(VTK_TETRA, 4, b);
  g->GetPointData()->SetScalars(s);
  return g;
}

// The ray o + t d inside tet p: [t0, t1] (false: missed), in double.
bool Clip(const double p[4][3], const double o[3], const double d[3], double& t0, double& t1)
{
  t0 = -1e300;
  t1 = 1e300;
  for (int f = 0; f < 4; ++f)
  {
    const double* a = p[(f + 1) % 4];
    const double* b = p[(f + 2) % 4];
    const double* c = p[(f + 3) % 4];
    const double* q = p[f]; // the opposite vertex: inside
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
      u[0] * v[1] - u[1] * v[0] };
    const double side = n[0] * (q[0] - a[0]) + n[1] * (q[1] - a[1]) + n[2] * (q[2] - a[2]);
    if (side < 0)
    {
      n[0] = -n[0], n[1] = -n[1], n[2] = -n[2]; // n points inside
    }
    const double h = n[0] * (o[0] - a[0]) + n[1] * (o[1] - a[1]) + n[2] * (o[2] - a[2]);
    const double dn = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    if (dn == 0.0)
    {
      if (h < 0)
        return false;
      continue;
    }
    const double t = -h / dn;
    if (dn > 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
  }
  return t1 > t0;
}

vtkSmartPointer<vtkVolumeProperty> RedBlue()
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 1, 0, 0);
  ctf->AddRGBPoint(1.0, 0, 0, 1);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(0.0, Tau);
  pwf->AddPoint(1.0, Tau);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(1.0);
  return p;
}

void Select(vtkOpenGLCellProjectionMapper* m, vtkUnstructuredGrid* g, const char* array)
{
  m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SelectScalarArray(array);
  m->SetInputData(g);
  m->CaptureFloatImageOn();
}
}

TEST(CellProjectionOverlaps, InterpenetratingTetsInLayerOrder)
{
  auto g = TwoTets();
  auto prop = RedBlue();
  vtkNew<vtkOpenGLCellProjectionMapper> layers, sorted;
  Select(layers, g, "scalar");
  Select(sorted, g, "scalar");
  sorted->OverlapLayersOff();
  // Two separate tets share no face, so nothing marks them as overlapping: say so.
  layers->GetMesh()->AssumeOverlapsOn();
  sorted->GetMesh()->AssumeOverlapsOn();
  tv::CameraPose pose;
  pose.Position[0] = 0.4, pose.Position[1] = 0.4, pose.Position[2] = 5.0;
  pose.FocalPoint[0] = 0.4, pose.FocalPoint[1] = 0.4, pose.FocalPoint[2] = 0.5;
  Viewer vl(layers, prop), vs(sorted, prop);
  vl.Render(pose);
  vs.Render(pose);
  ASSERT_TRUE(layers->GetLastLayers()) << layers->GetLayersUnsupportedReason();
  EXPECT_FALSE(sorted->GetLastLayers());
  auto img = Capture(layers);
  auto one = Capture(sorted);
  ASSERT_EQ(img.size(), static_cast<size_t>(4 * Size * Size));
  ASSERT_EQ(one.size(), img.size());
  // Closed form: each tet is a constant medium, alpha_i = 1 - exp(-tau L_i), composited in
  // the order the ray enters them (red over blue where A comes first).
  int aFirst = 0, bFirst = 0;
  double worst = 0.0, worstSorted = 0.0;
  for (int j = 0; j < Size; ++j)
  {
    for (int i = 0; i < Size; ++i)
    {
      double o[3], d[3], a0, a1, b0, b1;
      tvtest::NearFarRay(vl.Renderer->GetActiveCamera(), Size, Size, i, j, o, d);
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const bool inA = Clip(TetA, o, d, a0, a1), inB = Clip(TetB, o, d, b0, b1);
      const double la = inA ? (a1 - a0) * len : 0.0, lb = inB ? (b1 - b0) * len : 0.0;
      const double alA = 1.0 - std::exp(-Tau * la), alB = 1.0 - std::exp(-Tau * lb);
      const bool redFirst = inA && (!inB || a0 < b0);
      const double r = redFirst ? alA : (1.0 - alB) * alA;
      const double b = redFirst ? (1.0 - alA) * alB : alB;
      const double alpha = 1.0 - (1.0 - alA) * (1.0 - alB);
      if (la > 0.05 && lb > 0.05)
      {
        (redFirst ? aFirst : bFirst)++;
      }
      const float* px = img.data() + 4 * (j * Size + i);
      const float* ps = one.data() + 4 * (j * Size + i);
      worst =
        std::max({ worst, std::abs(px[0] - r), std::abs(px[2] - b), std::abs(px[3] - alpha) });
      worstSorted = std::max({ worstSorted, std::abs(ps[0] - r), std::abs(ps[2] - b) });
    }
  }
  std::cout << "rays through both tets: A first " << aFirst << ", B first " << bFirst
            << "; largest error: layers " << worst << ", one order " << worstSorted << std::endl;
  // Both orders occur, so one order of the two tets for the frame is wrong somewhere.
  EXPECT_GT(aFirst, 50);
  EXPECT_GT(bFirst, 50);
  EXPECT_GT(worstSorted, 0.05);
  // Float integration and pixels on an edge of a tet's projection (the rasterizer's tie rule
  // and the double ray test may part there): 1/255.
  EXPECT_LE(worst, 1.0 / 255.0);
}

TEST(CellProjectionOverlaps, PoolOverflowGivesTheSameImage)
{
  // crumpled (about 80,000 fragments at 128x128): the default pool; a first capacity of 1,000
  // fragments (grown, drawn again); and a bound of 20,000 fragments (drawn in bands). The
  // three images are the same: the resolve orders every pixel's fragments by (entry, tet),
  // whatever order the pool holds them in.
  tv::Scene s;
  std::string e;
  ASSERT_TRUE(tv::MakeScene("crumpled", s, e)) << e;
  vtkNew<vtkOpenGLCellProjectionMapper> base, grown, banded;
  for (auto* m : { base.Get(), grown.Get(), banded.Get() })
  {
    Select(m, s.Grid, s.Array.c_str());
  }
  grown->SetFragmentPoolInitialCapacity(1000);
  banded->SetFragmentPoolMaxBytes(20000 * 48);
  Viewer vb(base, s.Property), vg(grown, s.Property), vd(banded, s.Property);
  vb.Render(s.Pose(0));
  vg.Render(s.Pose(0));
  vd.Render(s.Pose(0));
  for (auto* m : { base.Get(), grown.Get(), banded.Get() })
  {
    ASSERT_TRUE(m->GetLastLayers());
    std::cout << "fragments " << m->GetLastFragments() << ", pool "
              << m->GetLastFragmentPoolCapacity() << ", grown " << m->GetLastFragmentPoolGrown()
              << ", bands " << m->GetLastFragmentBands() << std::endl;
  }
  EXPECT_EQ(base->GetLastFragmentPoolGrown(), 0);
  EXPECT_EQ(base->GetLastFragmentBands(), 1);
  EXPECT_GE(grown->GetLastFragmentPoolGrown(), 1);
  EXPECT_GE(banded->GetLastFragmentBands(), 4); // more than 4 x 20,000 fragments
  EXPECT_LE(banded->GetLastFragmentPoolCapacity(), 20000);
  EXPECT_EQ(grown->GetLastFragments(), base->GetLastFragments());
  EXPECT_EQ(banded->GetLastFragments(), base->GetLastFragments());
  auto a = Capture(base);
  for (auto* m : { grown.Get(), banded.Get() })
  {
    auto b = Capture(m);
    ASSERT_EQ(a.size(), b.size());
    auto r = vtkTetraImageMetrics::Compare(b.data(), a.data(), Size * Size);
    Print(m == grown.Get() ? "grown pool vs default" : "bands vs default", r);
    EXPECT_LE(r.MaxAbs, 1e-6);
  }
  // A row that needs more than the pool is an error, not a cut image.
  vtkNew<vtkOpenGLCellProjectionMapper> tiny;
  Select(tiny, s.Grid, s.Array.c_str());
  tiny->SetFragmentPoolMaxBytes(10 * 48);
  Viewer vt(tiny, s.Property);
  vt.Render(s.Pose(0));
  EXPECT_FALSE(tiny->GetLastLayers());
  EXPECT_NE(tiny->GetLastError().find("more than the pool"), std::string::npos)
    << tiny->GetLastError();
}

TEST(CellProjectionOverlaps, IsoSurfacesGoThroughTheLayers)
{
  // crumpled with an isosurface inside its range (with the volume): the list variant of the
  // isosurface shader draws, and the image stays within 1/255 of the reference's.
  tv::Scene s;
  std::string e;
  ASSERT_TRUE(tv::MakeScene("crumpled", s, e)) << e;
  vtkNew<vtkVolumeProperty> p;
  p->DeepCopy(s.Property);
  double range[2];
  s.Grid->GetPointData()->GetArray(s.Array.c_str())->GetRange(range);
  p->GetIsoSurfaceValues()->SetValue(0, 0.5 * (range[0] + range[1]));
  vtkNew<vtkOpenGLCellProjectionMapper> cp;
  Select(cp, s.Grid, s.Array.c_str());
  cp->SetIsoSurfaceMode(vtkOpenGLCellProjectionMapper::IsoSurfacesWithVolume);
  Viewer v(cp, p);
  v.Render(s.Pose(0));
  ASSERT_TRUE(cp->GetLastLayers()) << cp->GetLastError();
  EXPECT_EQ(cp->GetLastIsoSurfaces(), 1);
  auto img = Capture(cp);
  auto ref = tvtest::Reference(s.Grid, s.Array, false, p, v.Renderer->GetActiveCamera(), Size, Size,
    vtkTetraReferenceRenderer::IsoSurfacesWithVolume);
  ASSERT_EQ(img.size(), ref.size());
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("crumpled with an isosurface, layers vs reference", r);
  EXPECT_LE(r.RMSE, 1.0 / 255.0);
  EXPECT_EQ(r.NaNPixels, 0);
  // The surface shows: the image without it is farther from this reference than the bound.
  auto plain = tvtest::Reference(s.Grid, s.Array, false, p, v.Renderer->GetActiveCamera());
  auto q = vtkTetraImageMetrics::Compare(plain.data(), ref.data(), Size * Size);
  Print("  reference without the isosurface vs with it", q);
  EXPECT_GT(q.RMSE, 1.0 / 255.0);
}

TEST(CellProjectionOverlaps, CameraInsideStartsWhereTheReferenceStarts)
{
  // tangled seen from its centre (inside the folded hex block): the first layer starts in the
  // tet that holds the near point, the tets entered before the near plane are left out, as
  // the reference does.
  tv::Scene s;
  std::string e;
  ASSERT_TRUE(tv::MakeScene("tangled", s, e)) << e;
  vtkNew<vtkOpenGLCellProjectionMapper> cp;
  Select(cp, s.Grid, s.Array.c_str());
  tv::CameraPose pose = s.Pose(0);
  for (int i = 0; i < 3; ++i)
  {
    pose.Position[i] = s.Center[i];
    pose.FocalPoint[i] = s.Center[i] + (i == 2 ? 0.1 * s.Radius : 0.0);
  }
  pose.Near = 1e-3 * s.Radius;
  pose.Far = 4.0 * s.Radius;
  Viewer v(cp, s.Property);
  v.Render(pose);
  ASSERT_TRUE(cp->GetLastLayers()) << cp->GetLastError();
  auto img = Capture(cp);
  auto ref = tvtest::Reference(s.Grid, s.Array, false, s.Property, v.Renderer->GetActiveCamera());
  ASSERT_EQ(img.size(), ref.size());
  auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), Size * Size);
  Print("tangled from inside, layers vs reference", r);
  double alpha = 0.0;
  for (size_t k = 3; k < ref.size(); k += 4)
    alpha += ref[k];
  std::cout << "  reference mean alpha " << alpha / (Size * Size) << std::endl;
  EXPECT_GT(alpha / (Size * Size), 0.01); // the view shows volume
  EXPECT_LE(r.RMSE, 1.0 / 255.0);
  EXPECT_EQ(r.NaNPixels, 0);
}
