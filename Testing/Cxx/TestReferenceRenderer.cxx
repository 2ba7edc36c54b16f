// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraReferenceRenderer against analytic cases, an independent quadrature, and the
// walk's invariants (watertight, contiguous, no tet twice) on rays through vertices and edges.
#include "tvScenes.h"
#include "vtkStructuredToTetrahedra.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>

namespace
{
using Field = std::function<double(const double*)>;
using Segments = std::vector<vtkTetraReferenceRenderer::RaySegment>;

// A box [b0,b1]x[b2,b3]x[b4,b5] of n^3 cubes, 6 tets each, point scalar "s" = f(x).
vtkSmartPointer<vtkUnstructuredGrid> Box(const double b[6], int n, const Field& f)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(n + 1, n + 1, n + 1);
  img->SetOrigin(b[0], b[2], b[4]);
  img->SetSpacing((b[1] - b[0]) / n, (b[3] - b[2]) / n, (b[5] - b[4]) / n);
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (vtkIdType p = 0; p < img->GetNumberOfPoints(); ++p)
  {
    double x[3];
    img->GetPoint(p, x);
    s->InsertNextValue(f(x));
  }
  img->GetPointData()->SetScalars(s);
  vtkNew<vtkStructuredToTetrahedra> split;
  split->SetInputData(img);
  split->Update();
  vtkSmartPointer<vtkUnstructuredGrid> g = split->GetOutput();
  return g;
}

// Several grids in one, coincident points merged (so shared faces become interior).
vtkSmartPointer<vtkUnstructuredGrid> Merge(const std::vector<vtkSmartPointer<vtkUnstructuredGrid>>& gs)
{
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  std::map<std::array<double, 3>, vtkIdType> ids;
  out->Allocate(1000);
  for (auto& g : gs)
  {
    vtkDataArray* gs_ = g->GetPointData()->GetScalars();
    std::vector<vtkIdType> map(g->GetNumberOfPoints());
    for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
    {
      std::array<double, 3> x;
      g->GetPoint(p, x.data());
      auto it = ids.find(x);
      if (it == ids.end())
      {
        it = ids.emplace(x, pts->InsertNextPoint(x.data())).first;
        s->InsertNextValue(gs_->GetTuple1(p));
      }
      map[p] = it->second;
    }
    for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
    {
      vtkIdType npts;
      const vtkIdType* cp;
      g->GetCellPoints(c, npts, cp);
      vtkIdType q[4] = { map[cp[0]], map[cp[1]], map[cp[2]], map[cp[3]] };
      out->InsertNextCell(VTK_TETRA, 4, q);
    }
  }
  out->SetPoints(pts);
  out->GetPointData()->SetScalars(s);
  return out;
}

vtkSmartPointer<vtkVolumeProperty> ConstantProperty(double s, const double c[3], double opacity,
  double unit)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(s - 1.0, c[0], c[1], c[2]);
  ctf->AddRGBPoint(s + 1.0, c[0], c[1], c[2]);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(s - 1.0, opacity);
  pwf->AddPoint(s + 1.0, opacity);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(unit);
  return p;
}

// Chord of the line o + t d through the box b (t in ray units times |d|: a length).
double Chord(const double o[3], const double d[3], const double b[6])
{
  double t0 = -1e300, t1 = 1e300;
  for (int k = 0; k < 3; ++k)
  {
    if (d[k] == 0.0)
    {
      if (o[k] < b[2 * k] || o[k] > b[2 * k + 1])
        return 0.0;
      continue;
    }
    double a = (b[2 * k] - o[k]) / d[k], c = (b[2 * k + 1] - o[k]) / d[k];
    if (a > c)
      std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return t1 > t0 ? (t1 - t0) * len : 0.0;
}

double Length(const Segments& segs, const double d[3])
{
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  double sum = 0.0;
  for (auto& s : segs)
    sum += (s.T1 - s.T0) * len;
  return sum;
}

// The walk's invariants on one ray: contiguous (when `contiguous`), increasing, no tet twice,
// each segment's midpoint inside its tet.
void CheckWalk(const vtkTetraMesh* mesh, const Segments& segs, const double o[3],
  const double d[3], bool contiguous, const std::string& what)
{
  std::set<vtkIdType> seen;
  for (size_t k = 0; k < segs.size(); ++k)
  {
    const auto& s = segs[k];
    ASSERT_LT(s.T0, s.T1) << what;
    ASSERT_TRUE(seen.insert(s.Tet).second) << what << ": tet " << s.Tet << " twice";
    if (k > 0)
    {
      ASSERT_GE(s.T0, segs[k - 1].T1 - 1e-12) << what;
      if (contiguous)
      {
        ASSERT_NEAR(s.T0, segs[k - 1].T1, 1e-12) << what;
      }
    }
    // Midpoint in the tet (barycentric coordinates >= -1e-9).
    const double tm = 0.5 * (s.T0 + s.T1);
    const double x[3] = { o[0] + tm * d[0], o[1] + tm * d[1], o[2] + tm * d[2] };
    double p[4][3];
    for (int v = 0; v < 4; ++v)
      mesh->GetTetPoint(s.Tet, v, p[v]);
    auto vol = [](const double* a, const double* b, const double* c, const double* e) {
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double w[3] = { e[0] - a[0], e[1] - a[1], e[2] - a[2] };
      return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
        u[2] * (v[0] * w[1] - v[1] * w[0]);
    };
    const double V = vol(p[0], p[1], p[2], p[3]);
    if (std::fabs(V) < 1e-14)
      continue; // a flat tet: its segment has no interior to check
    const double l[4] = { vol(x, p[1], p[2], p[3]) / V, vol(p[0], x, p[2], p[3]) / V,
      vol(p[0], p[1], x, p[3]) / V, vol(p[0], p[1], p[2], x) / V };
    for (double li : l)
      ASSERT_GE(li, -1e-9) << what << ": segment " << k << " midpoint outside tet " << s.Tet;
  }
}

// Independent emission-absorption along a ray: RK4 on (T, C) with the scalar linear from
// s0 to s1 over length L, split where s crosses a node of the VTK functions.
void Quadrature(double s0, double s1, double L, vtkVolumeProperty* prop, int steps, double out[4])
{
  auto* ctf = prop->GetRGBTransferFunction(0);
  auto* pwf = prop->GetScalarOpacity(0);
  const double u = prop->GetScalarOpacityUnitDistance(0);
  std::vector<double> cuts = { 0.0, 1.0 };
  auto addNode = [&](double x) {
    if (s1 != s0)
    {
      const double w = (x - s0) / (s1 - s0);
      if (w > 0 && w < 1)
        cuts.push_back(w);
    }
  };
  double v[6];
  for (int i = 0; i < ctf->GetSize(); ++i)
  {
    ctf->GetNodeValue(i, v);
    addNode(v[0]);
  }
  for (int i = 0; i < pwf->GetSize(); ++i)
  {
    pwf->GetNodeValue(i, v);
    addNode(v[0]);
  }
  std::sort(cuts.begin(), cuts.end());
  // y = (T, C0, C1, C2); dT = -tau T, dC = c tau T, along z in [0, L].
  auto rhs = [&](double z, const double* y, double* dy) {
    const double s = s0 + (s1 - s0) * z / L;
    double c[3];
    ctf->GetColor(s, c);
    const double tau = pwf->GetValue(s) / u;
    dy[0] = -tau * y[0];
    for (int k = 0; k < 3; ++k)
      dy[k + 1] = c[k] * tau * y[0];
  };
  double y[4] = { 1, 0, 0, 0 };
  for (size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    // Evaluate strictly inside each piece so that each side of a node uses its own branch.
    const double za = cuts[p] * L, zb = cuts[p + 1] * L, h = (zb - za) / steps;
    for (int i = 0; i < steps; ++i)
    {
      const double z = za + i * h;
      double k1[4], k2[4], k3[4], k4[4], t[4];
      rhs(z + 1e-9 * h, y, k1);
      for (int k = 0; k < 4; ++k)
        t[k] = y[k] + 0.5 * h * k1[k];
      rhs(z + 0.5 * h, t, k2);
      for (int k = 0; k < 4; ++k)
        t[k] = y[k] + 0.5 * h * k2[k];
      rhs(z + 0.5 * h, t, k3);
      for (int k = 0; k < 4; ++k)
        t[k] = y[k] + h * k3[k];
      rhs(z + h - 1e-9 * h, t, k4);
      for (int k = 0; k < 4; ++k)
        y[k] += h / 6.0 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
    }
  }
  out[0] = y[1];
  out[1] = y[2];
  out[2] = y[3];
  out[3] = 1.0 - y[0];
}

struct RefSetup
{
  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<vtkTetraReferenceRenderer> Ref;
  explicit RefSetup(vtkDataSet* g, vtkVolumeProperty* p = nullptr)
  {
    EXPECT_TRUE(this->Mesh->Build(g));
    this->Ref->SetMesh(this->Mesh);
    if (p)
      this->Ref->SetProperty(p);
  }
};

const double Unit[6] = { 0, 1, 0, 1, 0, 1 };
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
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> p;
  p->InsertNextPoint(0, 0, 0);
  p->InsertNextPoint(1, 0, 0);
  p->InsertNextPoint(0, 1, 0);
  p->InsertNextPoint(0, 0, 1);
  g->SetPoints(p);
  vtkIdType ids[4] = { 0, 1, 2, 3 };
  g->InsertNextCell(VTK_TETRA, 4, ids);
  auto f = [](const double* x) { return 0.2 + 0.5 * x[0] + 0.3 * x[1] + 0.6 * x[2]; };
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (int i = 0; i < 4; ++i)
    s->InsertNextValue(f(p->GetPoint(i)));
  g->GetPointData()->SetScalars(s);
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

// (d) Watertight: through a convex grid, segments sum to the chord, contiguous, no tet twice,
// including rays through vertices, along edges and inside faces of the grid.
TEST(ReferenceRenderer, WalkIsWatertight)
{
  RefSetup st(tv::MakeGridMesh(8));
  std::vector<std::pair<std::array<double, 3>, std::array<double, 3>>> rays;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int r = 0; r < 300; ++r)
  {
    std::array<double, 3> a{ U(rng), U(rng), U(rng) }, b{ U(rng), U(rng), U(rng) }, d, o;
    for (int k = 0; k < 3; ++k)
    {
      d[k] = b[k] - a[k];
      o[k] = a[k] - 3.0 * d[k];
    }
    rays.push_back({ o, d });
  }
  const std::array<std::array<double, 3>, 7> dirs = { { { 0, 0, 1 }, { 1, 0, 0 }, { 0, -1, 0 },
    { 1, 1, 1 }, { 1, 1, 0 }, { -1, 0, 1 }, { 1, 2, 3 } } };
  for (int i = 1; i < 8; ++i)
    for (int j = 1; j < 8; ++j)
      for (const auto& d : dirs)
      {
        // Through the grid vertex (i, j, 4) / 8 (for axis rays: along grid edges), and in
        // grid planes (k / 8 with an irrational offset in the other coordinate).
        const std::array<double, 3> v{ i / 8.0, j / 8.0, 0.5 };
        const std::array<double, 3> w{ i / 8.0, j / 8.0 + 0.0317 * M_SQRT2, 0.5 };
        for (const auto& x : { v, w })
        {
          std::array<double, 3> o;
          for (int k = 0; k < 3; ++k)
            o[k] = x[k] - 2.0 * d[k];
          rays.push_back({ o, d });
        }
      }
  int n = 0;
  for (auto& r : rays)
  {
    Segments segs;
    double rgba[4];
    const std::string what = "ray " + std::to_string(n++);
    ASSERT_TRUE(st.Ref->TraceRay(r.first.data(), r.second.data(), 0.0, 10.0, &segs, rgba)) << what;
    const double chord = Chord(r.first.data(), r.second.data(), Unit);
    EXPECT_NEAR(Length(segs, r.second.data()), chord, 1e-9) << what;
    CheckWalk(st.Mesh, segs, r.first.data(), r.second.data(), true, what);
  }
}

// (e) Convergence: on grid16 with the scene's TF, an independent quadrature of every ray's
// segments converges to the reference as its step halves, to < 1e-9.
TEST(ReferenceRenderer, IndependentQuadratureConverges)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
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

// (f) Re-entry: two boxes one behind the other and a U-shaped mesh.
TEST(ReferenceRenderer, ReentersNonConvexMeshes)
{
  auto s = [](const double* x) { return x[0] + x[2]; };
  const double b1[6] = { 0, 1, 0, 1, 0, 1 }, b2[6] = { 0, 1, 0, 1, 2, 2.5 };
  // U in the xz-plane: three blocks at the bottom, two on top with a gap in the middle.
  std::vector<std::array<double, 6>> ublocks = { { 0, 1, 0, 1, 0, 1 }, { 1, 2, 0, 1, 0, 1 },
    { 2, 3, 0, 1, 0, 1 }, { 0, 1, 0, 1, 1, 2 }, { 2, 3, 0, 1, 1, 2 } };
  std::vector<vtkSmartPointer<vtkUnstructuredGrid>> ugrids;
  for (auto& b : ublocks)
    ugrids.push_back(Box(b.data(), 2, s));
  struct Case
  {
    vtkSmartPointer<vtkUnstructuredGrid> Grid;
    std::vector<std::array<double, 6>> Boxes;
  };
  std::vector<Case> cases = { { Merge({ Box(b1, 3, s), Box(b2, 2, s) }),
                                { { 0, 1, 0, 1, 0, 1 }, { 0, 1, 0, 1, 2, 2.5 } } },
    { Merge(ugrids), ublocks } };
  for (auto& c : cases)
  {
    RefSetup st(c.Grid);
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> U(-0.2, 3.2), V(0.05, 0.95);
    int reentries = 0;
    for (int r = 0; r < 300; ++r)
    {
      double o[3], d[3];
      if (r % 3 == 0)
      {
        o[0] = V(rng); o[1] = V(rng); o[2] = -1; d[0] = 0; d[1] = 0; d[2] = 1;
      }
      else if (r % 3 == 1)
      {
        o[0] = -1; o[1] = V(rng); o[2] = 1.0 + V(rng); d[0] = 1; d[1] = 0; d[2] = 0;
      }
      else
      {
        const double a[3] = { U(rng), V(rng), U(rng) }, q[3] = { U(rng), V(rng), U(rng) };
        for (int k = 0; k < 3; ++k)
        {
          d[k] = q[k] - a[k];
          o[k] = a[k] - 5.0 * d[k];
        }
      }
      Segments segs;
      double rgba[4];
      ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 20.0, &segs, rgba));
      double chord = 0.0;
      for (auto& b : c.Boxes)
        chord += Chord(o, d, b.data());
      EXPECT_NEAR(Length(segs, d), chord, 1e-9) << "ray " << r;
      CheckWalk(st.Mesh, segs, o, d, false, "ray " + std::to_string(r));
      for (size_t k = 1; k < segs.size(); ++k)
        reentries += segs[k].T0 > segs[k - 1].T1 + 1e-9 ? 1 : 0;
    }
    EXPECT_GT(reentries, 20) << "the rays should leave and re-enter the mesh";
  }
}

namespace
{
// The ray of pixel (i, j) from the camera's geometry (not its matrices).
void PixelRay(vtkCamera* cam, int w, int h, int i, int j, double o[3], double d[3])
{
  double P[3], F[3], up[3], f[3], r[3], u[3];
  cam->GetPosition(P);
  cam->GetFocalPoint(F);
  cam->GetViewUp(up);
  for (int k = 0; k < 3; ++k)
    f[k] = F[k] - P[k];
  auto norm = [](double* v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k)
      v[k] /= n;
  };
  norm(f);
  r[0] = f[1] * up[2] - f[2] * up[1];
  r[1] = f[2] * up[0] - f[0] * up[2];
  r[2] = f[0] * up[1] - f[1] * up[0];
  norm(r);
  u[0] = r[1] * f[2] - r[2] * f[1];
  u[1] = r[2] * f[0] - r[0] * f[2];
  u[2] = r[0] * f[1] - r[1] * f[0];
  const double x = 2.0 * (i + 0.5) / w - 1.0, y = 2.0 * (j + 0.5) / h - 1.0;
  const double aspect = static_cast<double>(w) / h;
  double cr[2];
  cam->GetClippingRange(cr);
  double e[2][3];
  for (int n = 0; n < 2; ++n)
    for (int k = 0; k < 3; ++k)
    {
      if (cam->GetParallelProjection())
      {
        const double sc = cam->GetParallelScale();
        e[n][k] = P[k] + cr[n] * f[k] + x * sc * aspect * r[k] + y * sc * u[k];
      }
      else
      {
        const double tn = std::tan(0.5 * cam->GetViewAngle() * M_PI / 180.0);
        e[n][k] = P[k] + cr[n] * (f[k] + x * tn * aspect * r[k] + y * tn * u[k]);
      }
    }
  for (int k = 0; k < 3; ++k)
  {
    o[k] = e[0][k];
    d[k] = e[1][k] - e[0][k];
  }
}

// Render and compare every pixel with TraceRay along the geometric pixel ray.
void CheckImageAgainstRays(vtkTetraReferenceRenderer* ref, vtkCamera* cam, int w, int h,
  bool expectInside)
{
  ref->SetCamera(cam);
  ref->SetSize(w, h);
  ASSERT_TRUE(ref->Render());
  EXPECT_EQ(ref->GetBrokenWalks(), 0);
  vtkImageData* img = ref->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  ASSERT_EQ(dims[0], w);
  ASSERT_EQ(dims[1], h);
  auto* a = vtkFloatArray::SafeDownCast(img->GetPointData()->GetScalars());
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->GetNumberOfComponents(), 4);
  int lit = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
    {
      double o[3], d[3], rgba[4];
      Segments segs;
      PixelRay(cam, w, h, i, j, o, d);
      ASSERT_TRUE(ref->TraceRay(o, d, 0.0, 1.0, &segs, rgba));
      if (expectInside)
      {
        ASSERT_FALSE(segs.empty());
        EXPECT_NEAR(segs[0].T0, 0.0, 1e-12) << "the ray should start at the near point";
      }
      const float* px = a->GetPointer(4 * (static_cast<vtkIdType>(j) * w + i));
      for (int k = 0; k < 4; ++k)
      {
        ASSERT_TRUE(std::isfinite(px[k]));
        EXPECT_NEAR(px[k], rgba[k], 2e-6) << "pixel " << i << "," << j;
      }
      lit += rgba[3] > 1e-3 ? 1 : 0;
    }
  EXPECT_GT(lit, w * h / 10);
}
} // namespace

// (g) A perspective camera inside the mesh: rays start in the tet of the near point.
TEST(ReferenceRenderer, CameraInsideMesh)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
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

// (i) A zero-volume tet inside a mesh: walks step through it, never break.
TEST(ReferenceRenderer, DegenerateTetDoesNotBreakWalks)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> p;
  const double P[6][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 0.5, 1 },
    { 0.5, 0.5, -1 } };
  for (auto& x : P)
    p->InsertNextPoint(x);
  g->SetPoints(p);
  // Top split along diagonal 0-2, bottom along 1-3, and the flat tet 0123 between them.
  const vtkIdType cells[5][4] = { { 0, 1, 2, 4 }, { 0, 2, 3, 4 }, { 0, 1, 3, 5 }, { 1, 2, 3, 5 },
    { 0, 1, 2, 3 } };
  for (auto& c : cells)
    g->InsertNextCell(VTK_TETRA, 4, c);
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (auto& x : P)
    s->InsertNextValue(0.4 + 0.2 * x[0] + 0.1 * x[2]);
  g->GetPointData()->SetScalars(s);
  auto prop = tv::MakeRecipeProperty(0.2, 0.8, 0.3);
  RefSetup st(g, prop);
  ASSERT_EQ(st.Mesh->GetReport().DegenerateTets, 1);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(0.02, 0.98), A(-0.3, 0.3);
  for (int r = 0; r < 400; ++r)
  {
    double x = U(rng), y = U(rng);
    if (r % 4 == 1)
      y = x; // on the top diagonal
    if (r % 4 == 2)
      y = 1.0 - x; // on the bottom diagonal
    const double d[3] = { r % 4 == 3 ? A(rng) : 0.0, r % 4 == 3 ? A(rng) : 0.0, 1.0 };
    const double o[3] = { x - 2 * d[0], y - 2 * d[1], -2.0 };
    Segments segs;
    double rgba[4];
    ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 10.0, &segs, rgba)) << "ray " << r;
    for (double v : rgba)
      ASSERT_TRUE(std::isfinite(v));
    if (d[0] == 0.0)
    {
      // Two pyramids of height 1 over the unit square: chord 2 (1 - 2 max|.-0.5|).
      const double m = std::max(std::fabs(x - 0.5), std::fabs(y - 0.5));
      EXPECT_NEAR(Length(segs, d), 2.0 * (1.0 - 2.0 * m), 1e-9) << "ray " << r;
      CheckWalk(st.Mesh, segs, o, d, true, "ray " + std::to_string(r));
    }
  }
  vtkNew<vtkCamera> cam;
  cam->SetPosition(2.0, -2.5, 1.2);
  cam->SetFocalPoint(0.5, 0.5, 0.0);
  cam->SetViewUp(0, 0, 1);
  cam->SetClippingRange(0.5, 10);
  st.Ref->SetCamera(cam);
  st.Ref->SetSize(48, 48);
  ASSERT_TRUE(st.Ref->Render());
  EXPECT_EQ(st.Ref->GetBrokenWalks(), 0);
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
