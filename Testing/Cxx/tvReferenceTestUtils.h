// SPDX-License-Identifier: BSD-3-Clause
// Helpers of the reference renderer's tests: small meshes, an independent quadrature of the
// emission-absorption integral, the walk's invariants and the camera's pixel rays.
#ifndef tvReferenceTestUtils_h
#define tvReferenceTestUtils_h

#include "tvScenes.h"
#include "tvWalk.h"
#include "vtkStructuredToTetrahedra.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDelaunay3D.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace tvtest
{
using Field = std::function<double(const double*)>;
using Segments = std::vector<vtkTetraReferenceRenderer::RaySegment>;

// A box [b0,b1]x[b2,b3]x[b4,b5] of n^3 cubes, 6 tets each, point scalar "s" = f(x).
inline vtkSmartPointer<vtkUnstructuredGrid> Box(const double b[6], int n, const Field& f)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(n + 1, n + 1, n + 1);
  img->SetOrigin(b[0], b[2], b[4]);
  img->SetSpacing((b[1] - b[0]) / n, (b[3] - b[2]) / n, (b[5] - b[4]) / n);
  tv::SetPointField(img, "s", f);
  return tv::SplitToTetrahedra(img);
}

// Several grids in one, coincident points merged (so shared faces become interior).
inline vtkSmartPointer<vtkUnstructuredGrid> Merge(
  const std::vector<vtkSmartPointer<vtkUnstructuredGrid>>& gs)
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

/// A U in the xz-plane: three unit blocks at the bottom, two on top with a gap in the middle.
inline std::vector<std::array<double, 6>> UBlocks()
{
  return { { 0, 1, 0, 1, 0, 1 }, { 1, 2, 0, 1, 0, 1 }, { 2, 3, 0, 1, 0, 1 }, { 0, 1, 0, 1, 1, 2 },
    { 2, 3, 0, 1, 1, 2 } };
}

/// The boxes as one grid, each of n^3 cubes, coincident points merged.
inline vtkSmartPointer<vtkUnstructuredGrid> MergedBoxes(
  const std::vector<std::array<double, 6>>& boxes, int n, const Field& f)
{
  std::vector<vtkSmartPointer<vtkUnstructuredGrid>> grids;
  for (const auto& b : boxes)
    grids.push_back(Box(b.data(), n, f));
  return Merge(grids);
}

inline vtkSmartPointer<vtkVolumeProperty> ConstantProperty(
  double s, const double c[3], double opacity, double unit)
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
inline double Chord(const double o[3], const double d[3], const double b[6])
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

/// The summed length of a walk's segments (any segment type with T0 and T1) along o + t d.
template <class Segment>
inline double Length(const std::vector<Segment>& segs, const double d[3])
{
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  double sum = 0.0;
  for (auto& s : segs)
    sum += (s.T1 - s.T0) * len;
  return sum;
}

/// What a walk may be off by: the gap between consecutive segments (in t), how far outside
/// its tet a segment's midpoint may lie (barycentric), and the 6x volume of a flat tet. The
/// defaults are the double reference's.
struct WalkTolerance
{
  double Gap = 1e-12;
  double Outside = 1e-9;
  double Flat = 1e-14;
};

// The walk's invariants on one ray: contiguous (when `contiguous`), increasing, no tet twice,
// each segment's midpoint inside its tet.
template <class Segment>
inline void CheckWalk(const vtkTetraMesh* mesh, const std::vector<Segment>& segs, const double o[3],
  const double d[3], bool contiguous, const std::string& what, const WalkTolerance& tol = {})
{
  std::set<vtkIdType> seen;
  for (size_t k = 0; k < segs.size(); ++k)
  {
    const auto& s = segs[k];
    ASSERT_LT(s.T0, s.T1) << what;
    ASSERT_TRUE(seen.insert(s.Tet).second) << what << ": tet " << s.Tet << " twice";
    if (k > 0)
    {
      ASSERT_GE(s.T0, segs[k - 1].T1 - tol.Gap) << what;
      if (contiguous)
      {
        ASSERT_NEAR(s.T0, segs[k - 1].T1, tol.Gap) << what;
      }
    }
    // Midpoint in the tet (barycentric coordinates >= -tol.Outside).
    const double tm = 0.5 * (s.T0 + s.T1);
    const double x[3] = { o[0] + tm * d[0], o[1] + tm * d[1], o[2] + tm * d[2] };
    double p[4][3];
    for (int v = 0; v < 4; ++v)
      mesh->GetTetPoint(s.Tet, v, p[v]);
    using tv::walk::Volume6;
    const double V = Volume6(p[0], p[1], p[2], p[3]);
    if (std::fabs(V) < tol.Flat)
      continue; // a flat tet: its segment has no interior to check
    const double l[4] = { Volume6(x, p[1], p[2], p[3]) / V, Volume6(p[0], x, p[2], p[3]) / V,
      Volume6(p[0], p[1], x, p[3]) / V, Volume6(p[0], p[1], p[2], x) / V };
    for (double li : l)
      ASSERT_GE(li, -tol.Outside) << what << ": segment " << k << " midpoint outside tet " << s.Tet;
  }
}

using Ray = std::pair<std::array<double, 3>, std::array<double, 3>>;

/// Rays (origin, direction) through the unit cube split as an 8^3 grid: 300 random ones, and
/// rays through the grid vertices (i, j, 4) / 8 (for axis rays: along grid edges) and in grid
/// planes (k / 8 with an irrational offset in the other coordinate).
inline std::vector<Ray> WatertightRays()
{
  std::vector<Ray> rays;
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
  return rays;
}

// The full integral along a segment whose scalar goes linearly from sf to sb over L, with
// c(s) and tau(s) given as functions, by RK4 on (T, C) split at the breakpoints (in s).
inline void Along(double sf, double sb, double L,
  const std::function<void(double, double*, double&)>& tf, std::vector<double> nodes, int steps,
  double out[4])
{
  std::vector<double> cuts = { 0.0, 1.0 };
  for (double x : nodes)
    if (sb != sf)
    {
      const double w = (x - sf) / (sb - sf);
      if (w > 0 && w < 1)
        cuts.push_back(w);
    }
  std::sort(cuts.begin(), cuts.end());
  auto rhs = [&](double z, const double* y, double* dy)
  {
    double c[3], tau;
    tf(sf + (sb - sf) * z / L, c, tau);
    dy[0] = -tau * y[0];
    for (int k = 0; k < 3; ++k)
      dy[k + 1] = c[k] * tau * y[0];
  };
  double y[4] = { 1, 0, 0, 0 };
  for (size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    const double za = cuts[p] * L, h = (cuts[p + 1] - cuts[p]) * L / steps;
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

// Independent emission-absorption along a ray: RK4 on (T, C) with the scalar linear from
// s0 to s1 over length L, split where s crosses a node of the VTK functions.
inline void Quadrature(
  double s0, double s1, double L, vtkVolumeProperty* prop, int steps, double out[4])
{
  auto* ctf = prop->GetRGBTransferFunction(0);
  auto* pwf = prop->GetScalarOpacity(0);
  const double u = prop->GetScalarOpacityUnitDistance(0);
  std::vector<double> nodes;
  double v[6];
  for (int i = 0; i < ctf->GetSize(); ++i)
  {
    ctf->GetNodeValue(i, v);
    nodes.push_back(v[0]);
  }
  for (int i = 0; i < pwf->GetSize(); ++i)
  {
    pwf->GetNodeValue(i, v);
    nodes.push_back(v[0]);
  }
  auto tf = [&](double s, double* c, double& tau)
  {
    ctf->GetColor(s, c);
    tau = pwf->GetValue(s) / u;
  };
  Along(s0, s1, L, tf, nodes, steps, out);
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

constexpr double Unit[6] = { 0, 1, 0, 1, 0, 1 };

// Length of the line o + t d inside the union of the tets, tet by tet (no walk).
inline double BruteForceLength(const vtkTetraMesh* mesh, const double o[3], const double d[3])
{
  double sum = 0.0;
  for (vtkIdType t = 0; t < mesh->GetNumberOfTets(); ++t)
  {
    double t0 = -1e300, t1 = 1e300;
    for (int f = 0; f < 4 && t0 < t1; ++f)
    {
      double n[3], off;
      mesh->GetFacePlane(t, f, n, off); // inside: n.x < off
      const double nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
      const double no = n[0] * o[0] + n[1] * o[1] + n[2] * o[2];
      if (nd == 0.0)
      {
        if (no > off)
          t1 = t0;
        continue;
      }
      const double tc = (off - no) / nd;
      if (nd > 0)
        t1 = std::min(t1, tc);
      else
        t0 = std::max(t0, tc);
    }
    if (t1 > t0)
      sum += (t1 - t0);
  }
  return sum * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/// The Delaunay tets of the unit cube's corners and 400 points drawn from `rng` (point scalar
/// "s" = x): irregular tets, slivers included.
inline vtkSmartPointer<vtkUnstructuredGrid> DelaunayCube(std::mt19937& rng)
{
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int c = 0; c < 8; ++c)
    pts->InsertNextPoint(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  for (int i = 0; i < 400; ++i)
    pts->InsertNextPoint(U(rng), U(rng), U(rng));
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(pts);
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i)
    s->InsertNextValue(pts->GetPoint(i)[0]);
  cloud->GetPointData()->SetScalars(s);
  vtkNew<vtkDelaunay3D> del;
  del->SetInputData(cloud);
  del->Update();
  return del->GetOutput();
}

/// Rays through an irregular mesh: through pairs of its vertices (exact zeros in the side
/// tests) and random ones, drawn from `rng`.
class IrregularRays
{
public:
  IrregularRays(const vtkTetraMesh* mesh, std::mt19937& rng)
    : Mesh(mesh)
    , Rng(rng)
    , P(0, mesh->GetNumberOfPoints() - 1)
  {
    // Pairs of vertices of one tet: the line along their edge lies on faces, where a
    // brute-force clip is ambiguous (it lies in the closure of several tets).
    for (vtkIdType t = 0; t < mesh->GetNumberOfTets(); ++t)
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          this->Edges.insert({ mesh->GetTets()[4 * t + i], mesh->GetTets()[4 * t + j] });
  }
  /// Ray `r` (even: through two vertices, odd: random); false for a pair on one edge (skip it).
  bool Make(int r, double o[3], double d[3])
  {
    if (r % 2 == 0)
    {
      const vtkIdType ia = this->P(this->Rng), ib = this->P(this->Rng);
      if (this->Edges.count({ static_cast<int32_t>(ia), static_cast<int32_t>(ib) }))
        return false;
      const double* a = this->Mesh->GetPoints() + 3 * ia;
      const double* b = this->Mesh->GetPoints() + 3 * ib;
      for (int k = 0; k < 3; ++k)
      {
        o[k] = a[k];
        d[k] = b[k] - a[k];
      }
      return true;
    }
    for (int k = 0; k < 3; ++k)
    {
      o[k] = this->U(this->Rng);
      d[k] = this->U(this->Rng) - o[k];
    }
    return true;
  }

  /// f(o, d, what) for each of rays 0 .. count - 1 that Make does not skip, `what` naming it
  /// ("ray N", N counting the rays made); stops after a fatal failure.
  template <class F>
  void ForEach(int count, F f)
  {
    int n = 0;
    for (int r = 0; r < count && !::testing::Test::HasFatalFailure(); ++r)
    {
      double o[3], d[3];
      if (!this->Make(r, o, d))
      {
        continue;
      }
      f(o, d, "ray " + std::to_string(n++));
    }
  }

private:
  const vtkTetraMesh* Mesh;
  std::mt19937& Rng;
  std::uniform_int_distribution<vtkIdType> P;
  std::uniform_real_distribution<double> U{ 0.0, 1.0 };
  std::set<std::pair<int32_t, int32_t>> Edges;
};

// Normalized device coordinates (x, y, z) to world coordinates through the inverse of a
// camera's composite projection at `aspect`: the ends of a pixel's ray as Render casts it.
struct Unprojector
{
  vtkNew<vtkMatrix4x4> Inverse;
  Unprojector(vtkCamera* cam, double aspect)
  {
    vtkMatrix4x4::Invert(
      cam->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0), this->Inverse);
  }
  void operator()(double x, double y, double z, double p[3]) const
  {
    const double in[4] = { x, y, z, 1.0 };
    double q[4];
    this->Inverse->MultiplyPoint(in, q);
    for (int k = 0; k < 3; ++k)
    {
      p[k] = q[k] / q[3];
    }
  }
};

// The ray of pixel (i, j) of a w x h image as the renderers cast it, from the camera's
// matrices: o on the near plane, o + d on the far plane.
inline void NearFarRay(vtkCamera* cam, int w, int h, int i, int j, double o[3], double d[3])
{
  const Unprojector unproject(cam, static_cast<double>(w) / h);
  const double x = 2.0 * (i + 0.5) / w - 1.0, y = 2.0 * (j + 0.5) / h - 1.0;
  double far[3];
  unproject(x, y, -1.0, o);
  unproject(x, y, 1.0, far);
  for (int c = 0; c < 3; ++c)
  {
    d[c] = far[c] - o[c];
  }
}

// The ray of pixel (i, j) from the camera's geometry (not its matrices).
inline void PixelRay(vtkCamera* cam, int w, int h, int i, int j, double o[3], double d[3])
{
  double P[3], F[3], up[3], f[3], r[3], u[3];
  cam->GetPosition(P);
  cam->GetFocalPoint(F);
  cam->GetViewUp(up);
  for (int k = 0; k < 3; ++k)
    f[k] = F[k] - P[k];
  auto norm = [](double* v)
  {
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
inline void CheckImageAgainstRays(
  vtkTetraReferenceRenderer* ref, vtkCamera* cam, int w, int h, bool expectInside)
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
} // namespace tvtest

#endif
