// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraReferenceRenderer against analytic cases and an independent quadrature; cameras
// (perspective, parallel, inside the mesh), cell scalars, NaN scalars, bad input.
#include "tvMeshTestUtils.h"
#include "tvReferenceTestUtils.h"

#include <random>

using namespace tvtest;

namespace
{
// The grid16 scene, or a failure that says why it could not be made.
::testing::AssertionResult Grid16(tv::Scene& scene)
{
  std::string error;
  if (tv::MakeScene("grid16", scene, error))
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "grid16: " << error;
}
} // namespace

// (a) Constant TF over a slab: I = c (1 - exp(-tau h)) for point and cell scalars.
TEST(ReferenceRenderer, ConstantSlabIsClosedForm)
{
  const double h = 0.37, c[3] = { 0.2, 0.5, 0.8 }, opacity = 0.7, unit = 0.25;
  const double b[6] = { 0, 1, 0, 1, 0, h };
  auto g = Box(b, 3, [](const double*) { return 0.5; });
  auto prop = ConstantProperty(0.5, c, opacity, unit);
  for (int cells = 0; cells < 2; ++cells)
  {
    if (cells)
    {
      vtkNew<vtkDoubleArray> cs;
      cs->SetName("cs");
      cs->SetNumberOfTuples(g->GetNumberOfCells());
      cs->Fill(0.5);
      g->GetPointData()->SetScalars(nullptr);
      g->GetCellData()->SetScalars(cs);
    }
    RefSetup st(g, prop);
    ASSERT_EQ(st.Mesh->HasPointScalars(), cells == 0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(0.01, 0.99), A(-0.6, 0.6);
    for (int r = 0; r < 200; ++r)
    {
      // Rays from below, tilted, that leave through the top.
      const double d[3] = { r % 2 ? A(rng) * 0.3 : 0.0, r % 2 ? A(rng) * 0.3 : 0.0, 1.0 };
      const double x[2] = { 0.2 + 0.6 * U(rng), 0.2 + 0.6 * U(rng) };
      const double o[3] = { x[0] - d[0], x[1] - d[1], -1.0 };
      double rgba[4];
      Segments segs;
      ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 10.0, &segs, rgba));
      const double L = h * std::sqrt(d[0] * d[0] + d[1] * d[1] + 1.0);
      const double alpha = -std::expm1(-opacity / unit * L);
      EXPECT_NEAR(rgba[3], alpha, 1e-12);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(rgba[k], c[k] * alpha, 1e-12);
      EXPECT_NEAR(Length(segs, d), L, 1e-12);
    }
  }
}

// (b) A single tet with a linear scalar along an axis, against an independent quadrature.
TEST(ReferenceRenderer, SingleTetMatchesQuadrature)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = tvtest::CornerTets();
  auto f = [](const double* x) { return 0.2 + 0.5 * x[0] + 0.3 * x[1] + 0.6 * x[2]; };
  tv::SetPointField(g, "s", f);
  auto prop = tv::MakeRecipeProperty(0.2, 0.8, 0.2);
  RefSetup st(g, prop);
  for (int i = 1; i < 10; ++i)
    for (int j = 1; i + j < 10; ++j)
    {
      const double x = i / 10.0 + 0.0123, y = j / 10.0 - 0.0071;
      const double o[3] = { x, y, -1.0 }, d[3] = { 0, 0, 1 };
      double rgba[4], q[4];
      Segments segs;
      ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 5.0, &segs, rgba));
      const double L = 1.0 - x - y;
      ASSERT_EQ(segs.size(), 1u);
      EXPECT_NEAR(segs[0].T1 - segs[0].T0, L, 1e-13);
      const double x0[3] = { x, y, 0 }, x1[3] = { x, y, L };
      EXPECT_NEAR(segs[0].S0, f(x0), 1e-13);
      EXPECT_NEAR(segs[0].S1, f(x1), 1e-13);
      Quadrature(f(x0), f(x1), L, prop, 400, q);
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(rgba[k], q[k], 1e-10) << "ray " << i << "," << j << " channel " << k;
    }
}

// (c) A linear ramp: s = z, tau = s / u, constant colour: alpha = 1 - exp(-dz L^2 / (2 u)).
TEST(ReferenceRenderer, LinearRampIsClosedForm)
{
  auto g = Box(Unit, 4, [](const double* x) { return x[2]; });
  const double c[3] = { 0.9, 0.4, 0.1 }, unit = 0.3;
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0, c[0], c[1], c[2]);
  ctf->AddRGBPoint(1, c[0], c[1], c[2]);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(0, 0);
  pwf->AddPoint(1, 1);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(ctf);
  prop->SetScalarOpacity(pwf);
  prop->SetScalarOpacityUnitDistance(unit);
  RefSetup st(g, prop);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.25, 0.75), A(-0.2, 0.2);
  for (int r = 0; r < 100; ++r)
  {
    double d[3] = { A(rng), A(rng), 1.0 };
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + 1.0);
    const double o[3] = { U(rng), U(rng), 0.0 };
    double rgba[4];
    ASSERT_TRUE(st.Ref->TraceRay(o, d, -1.0, 2.0, nullptr, rgba));
    // Along the unit direction dz = 1/n, z = dz l; depth = int_0^n z / u dl = n / (2 u).
    const double alpha = -std::expm1(-n / (2.0 * unit));
    EXPECT_NEAR(rgba[3], alpha, 1e-12);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(rgba[k], c[k] * alpha, 1e-12);
  }
}

// (e) Convergence: on grid16 with the scene's TF, an independent quadrature of every ray's
// segments converges to the reference as its step halves, to < 1e-9.
TEST(ReferenceRenderer, IndependentQuadratureConverges)
{
  tv::Scene scene;
  ASSERT_TRUE(Grid16(scene));
  RefSetup st(scene.Grid, scene.Property);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.05, 0.95);
  double worst[2] = { 0, 0 };
  for (int r = 0; r < 20; ++r)
  {
    const double o[3] = { U(rng), U(rng), -0.5 }, q[3] = { U(rng), U(rng), 1.5 };
    const double d[3] = { q[0] - o[0], q[1] - o[1], q[2] - o[2] };
    Segments segs;
    double rgba[4];
    ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 1.0, &segs, rgba));
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int level = 0; level < 2; ++level)
    {
      double acc[4] = { 0, 0, 0, 0 };
      for (auto& s : segs)
      {
        double piece[4];
        Quadrature(s.S0, s.S1, (s.T1 - s.T0) * len, scene.Property, level ? 16 : 8, piece);
        const double t = 1.0 - acc[3];
        for (int k = 0; k < 4; ++k)
          acc[k] += t * piece[k];
      }
      for (int k = 0; k < 4; ++k)
        worst[level] = std::max(worst[level], std::fabs(acc[k] - rgba[k]));
    }
  }
  EXPECT_LT(worst[1], worst[0]) << "the quadrature does not converge to the reference";
  EXPECT_LT(worst[1], 1e-9);
}

// (g) A perspective camera inside the mesh: rays start in the tet of the near point.
TEST(ReferenceRenderer, CameraInsideMesh)
{
  tv::Scene scene;
  ASSERT_TRUE(Grid16(scene));
  RefSetup st(scene.Grid, scene.Property);
  vtkNew<vtkCamera> cam;
  cam->SetPosition(0.5, 0.45, 0.55);
  cam->SetFocalPoint(0.9, 0.6, 0.3);
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(60);
  cam->SetClippingRange(0.01, 3.0);
  EXPECT_GE(st.Ref->FindContainingTet(cam->GetPosition()), 0);
  const double outside[3] = { 1.5, 0.5, 0.5 };
  EXPECT_EQ(st.Ref->FindContainingTet(outside), -1);
  CheckImageAgainstRays(st.Ref, cam, 24, 20, true);
}

// (h) Parallel projection: the slab seen along z is the closed form inside its footprint.
TEST(ReferenceRenderer, ParallelProjection)
{
  const double c[3] = { 0.3, 0.6, 0.9 }, h = 0.5;
  const double b[6] = { 0, 1, 0, 1, 0, h };
  auto prop = ConstantProperty(0.5, c, 0.4, 0.5);
  RefSetup st(Box(b, 2, [](const double*) { return 0.5; }), prop);
  vtkNew<vtkCamera> cam;
  cam->ParallelProjectionOn();
  cam->SetPosition(0.5, 0.5, 3.0);
  cam->SetFocalPoint(0.5, 0.5, 0.0);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(0.8);
  cam->SetClippingRange(1.0, 5.0);
  const int w = 40, hh = 30;
  CheckImageAgainstRays(st.Ref, cam, w, hh, false);
  auto* a = vtkFloatArray::SafeDownCast(st.Ref->GetOutput()->GetPointData()->GetScalars());
  const double alpha = -std::expm1(-0.4 / 0.5 * h);
  for (int j = 0; j < hh; ++j)
    for (int i = 0; i < w; ++i)
    {
      // World x, y of the pixel centre; row 0 is the bottom (y grows with j).
      const double x = 0.5 + (2.0 * (i + 0.5) / w - 1.0) * 0.8 * w / hh;
      const double y = 0.5 + (2.0 * (j + 0.5) / hh - 1.0) * 0.8;
      const bool in = x > 0 && x < 1 && y > 0 && y < 1;
      const float* px = a->GetPointer(4 * (j * w + i));
      EXPECT_NEAR(px[3], in ? alpha : 0.0, 1e-6) << i << "," << j;
      EXPECT_NEAR(px[0], in ? c[0] * alpha : 0.0, 1e-6) << i << "," << j;
    }
}

// NaN point scalars make the tets around the point transparent, and only those.
TEST(ReferenceRenderer, NaNScalarsAreTransparent)
{
  const double c[3] = { 0.5, 0.5, 0.5 }, h = 1.0;
  auto g = Box(Unit, 4, [](const double*) { return 0.5; });
  vtkIdType nanPoint = -1;
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i)
  {
    double x[3];
    g->GetPoint(i, x);
    if (x[0] == 0.5 && x[1] == 0.5 && x[2] == 0.5)
      nanPoint = i;
  }
  ASSERT_GE(nanPoint, 0);
  g->GetPointData()->GetScalars()->SetTuple1(nanPoint, std::nan(""));
  auto prop = ConstantProperty(0.5, c, 0.6, 0.5);
  RefSetup st(g, prop);
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> U(0.3, 0.7);
  for (int r = 0; r < 50; ++r)
  {
    const double o[3] = { U(rng), U(rng), -1.0 }, d[3] = { 0.05, -0.03, 1.0 };
    Segments segs;
    double rgba[4];
    ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 10.0, &segs, rgba));
    double visible = 0.0;
    for (auto& s : segs)
      if (!std::isnan(s.S0) && !std::isnan(s.S1))
        visible += (s.T1 - s.T0) * std::sqrt(1.0 + 0.05 * 0.05 + 0.03 * 0.03);
    EXPECT_NEAR(rgba[3], -std::expm1(-0.6 / 0.5 * visible), 1e-12);
    EXPECT_NEAR(Length(segs, d), h * std::sqrt(1.0 + 0.05 * 0.05 + 0.03 * 0.03), 1e-9);
  }
}

// Bad input is an error, not a crash; a rebuilt mesh rebuilds the search structures.
TEST(ReferenceRenderer, BadInputAndRebuild)
{
  vtkNew<vtkTetraReferenceRenderer> ref;
  EXPECT_FALSE(ref->Render());
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(tv::MakeGridMesh(2)));
  ref->SetMesh(mesh);
  EXPECT_FALSE(ref->Render()); // no property, no camera
  const double far[3] = { 1.5, 0.5, 0.5 }, mid[3] = { 1.5, 1.5, 1.5 };
  EXPECT_EQ(ref->FindContainingTet(far), -1);
  const double b[6] = { 0, 2, 0, 2, 0, 2 };
  ASSERT_TRUE(mesh->Build(Box(b, 2, [](const double*) { return 0.0; })));
  EXPECT_GE(ref->FindContainingTet(far), 0);
  EXPECT_GE(ref->FindContainingTet(mid), 0);
}

// A perspective camera outside (the scene's first pose): every pixel is the ray through its
// centre from the near to the far plane; two renders are identical.
TEST(ReferenceRenderer, PerspectivePixelsAreCameraRays)
{
  tv::Scene scene;
  ASSERT_TRUE(Grid16(scene));
  RefSetup st(scene.Grid, scene.Property);
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(scene.Pose(0), cam);
  CheckImageAgainstRays(st.Ref, cam, 32, 24, false);
  vtkNew<vtkFloatArray> first;
  first->DeepCopy(st.Ref->GetOutput()->GetPointData()->GetScalars());
  ASSERT_TRUE(st.Ref->Render());
  auto* second = vtkFloatArray::SafeDownCast(st.Ref->GetOutput()->GetPointData()->GetScalars());
  ASSERT_EQ(first->GetNumberOfValues(), second->GetNumberOfValues());
  for (vtkIdType i = 0; i < first->GetNumberOfValues(); ++i)
    ASSERT_EQ(first->GetValue(i), second->GetValue(i)) << "value " << i;
}

// Cell scalars: each segment is homogeneous, alpha_i = 1 - exp(-tau(s) L_i), composited.
TEST(ReferenceRenderer, CellScalarsAreHomogeneousSegments)
{
  auto g = tv::MakeGridMesh(4);
  vtkNew<vtkDoubleArray> cs;
  cs->SetName("cs");
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
    cs->InsertNextValue(0.05 + 0.9 * std::fmod(0.618034 * c, 1.0));
  g->GetPointData()->SetScalars(nullptr);
  g->GetCellData()->SetScalars(cs);
  auto prop = tv::MakeRecipeProperty(0.0, 1.0, 0.2);
  RefSetup st(g, prop);
  ASSERT_FALSE(st.Mesh->HasPointScalars());
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> U(0.05, 0.95);
  auto* ctf = prop->GetRGBTransferFunction(0);
  auto* pwf = prop->GetScalarOpacity(0);
  for (int r = 0; r < 50; ++r)
  {
    const double o[3] = { U(rng), U(rng), -0.5 }, q[3] = { U(rng), U(rng), 1.5 };
    const double d[3] = { q[0] - o[0], q[1] - o[1], q[2] - o[2] };
    Segments segs;
    double rgba[4], acc[4] = { 0, 0, 0, 0 };
    ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 1.0, &segs, rgba));
    ASSERT_FALSE(segs.empty());
    for (auto& s : segs)
    {
      ASSERT_EQ(s.S0, s.S1);
      ASSERT_EQ(s.S0, cs->GetValue(s.Tet));
      double c[3];
      ctf->GetColor(s.S0, c);
      const double L = (s.T1 - s.T0) * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double a = -std::expm1(-pwf->GetValue(s.S0) / 0.2 * L);
      const double t = 1.0 - acc[3];
      for (int k = 0; k < 3; ++k)
        acc[k] += t * c[k] * a;
      acc[3] += t * a;
    }
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(rgba[k], acc[k], 1e-13);
  }
}
