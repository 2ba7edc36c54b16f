// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvReferenceWalk.h
 * @brief  The ray walk of vtkTetraReferenceRenderer (GL-free, private).
 *
 * Context holds the read-only mesh arrays and search trees shared by the
 * threads; Walker traces one ray with the walk of tvWalk.h in double: entry
 * through the boundary-face BVH (or the tet that contains the near point),
 * then tet to tet through face adjacency with the exit face chosen by
 * Plücker side tests (tvRayTet.h, the sides ordered by global vertex id),
 * re-entry after leaving a non-convex mesh, and the exact integration of
 * every segment with vtkTetraTransferFunction::IntegrateSegment. The tie
 * rules for rays through edges and vertices and for flat tets are in
 * tv::walk::ExitFace; the CPU and GPU ray casters mirror them.
 */
#ifndef tvReferenceWalk_h
#define tvReferenceWalk_h

#include "tvBVH.h"
#include "tvBlendModes.h"
#include "tvClipPlanes.h"
#include "tvIsoSurface.h"
#include "tvRayTet.h"
#include "tvSegmentIntegration.h"
#include "tvShading.h"
#include "tvWalk.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"
#include "vtkTetraTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tv
{
namespace reference
{
using tv::walk::Volume6;

inline double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Everything one ray needs, read-only and shared by the threads.
struct Context
{
  const double* P = nullptr;
  const int32_t* T = nullptr;
  const int32_t* N = nullptr;
  const double* S = nullptr;
  bool PointScalars = true;
  const std::vector<int64_t>* Boundary = nullptr;
  const tv::BVH* BoundaryTree = nullptr;
  const tv::BVH* TetTree = nullptr;
  const vtkTetraTransferFunction* TF = nullptr; // null: walk only
  const tv::iso::Model* Iso = nullptr;          // isosurfaces (null or inactive: none)
  const tv::blend::Params* Blend = nullptr;     // blend mode (null or Composite: composite)
  const tv::clip::Planes* Clip = nullptr;       // clipping planes (null or none: no clipping)
  const vtkTetraMesh* Mesh = nullptr;           // for the tets' gradients (shading)
  const tv::shade::Model* Shade = nullptr;      // volume shading (null or inactive: none)
  const std::vector<double>* VertexGradients = nullptr; // smooth shading's normals
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
  double Diag = 1.0;
  vtkIdType MaxSteps = 1000;
  // Tets may overlap (vtkTetraMesh::HasOverlaps): re-enter in the order of the layers'
  // entries, (u, tet) lexicographic, instead of after the last exit.
  bool Overlaps = false;

  const double* Pt(int64_t id) const { return this->P + 3 * id; }

  vtkIdType Locate(const double x[3], double lambda[4]) const
  {
    if (!this->TetTree)
    {
      return -1;
    }
    return tv::walk::Locate(
      *this->TetTree, x, -1e-10, 1e-9,
      [this](int64_t t, double p[4][3])
      {
        for (int i = 0; i < 4; ++i)
        {
          std::copy(this->Pt(this->T[4 * t + i]), this->Pt(this->T[4 * t + i]) + 3, p[i]);
        }
      },
      lambda);
  }

  double ScalarAt(vtkIdType tet, const int32_t* ids, const double* w, int n) const
  {
    if (!this->PointScalars)
    {
      return this->S[tet];
    }
    double s = 0.0;
    for (int k = 0; k < n; ++k)
    {
      s += w[k] * this->S[ids[k]];
    }
    return s;
  }
};

// The walk of one ray (the geometry of tv::walk::Walk in double); parameters u are relative
// to the reference point O = origin + tc dir.
struct Walker
{
  using Real = double;
  const Context& C;
  tv::PluckerRay R;
  double DD = 1.0, Len = 1.0, Tc = 0.0, Eps = 0.0, ZeroStep = 0.0, RecoverStep = 0.0;
  bool Overlaps = false, PointScalars = true;
  vtkIdType MaxSteps = 0;
  double X0[3] = { 0, 0, 0 }; // the ray's near point
  tv::walk::Chain Chain;
  double OpaqueHit = -1.0;    // ray parameter of the first opaque isosurface of the last Trace
  tv::blend::Accumulator Acc; // the blend mode's per-ray state
  std::vector<tv::LinearPiece> Pieces; // scratch of the blend integrals

  explicit Walker(const Context& c)
    : C(c)
    , Overlaps(c.Overlaps)
    , PointScalars(c.PointScalars)
    , MaxSteps(c.MaxSteps)
  {
  }

  double U(const double* x) const
  {
    const double d[3] = { x[0] - R.O[0], x[1] - R.O[1], x[2] - R.O[2] };
    return tv::reference::Dot(d, R.D) / this->DD;
  }

  // tv::walk geometry.
  const int32_t* Vertices(vtkIdType t) const { return C.T + 4 * t; }
  double ScalarAt(vtkIdType t, const int32_t* ids, const double* w, int n) const
  {
    return C.ScalarAt(t, ids, w, n);
  }
  double CellScalar(vtkIdType t) const { return C.S[t]; }
  int Back(vtkIdType t, int f) const
  {
    const int32_t nb = C.N[4 * t + f];
    for (int j = 0; j < 4; ++j)
    {
      if (C.N[4 * nb + j] == t)
      {
        return j;
      }
    }
    return -1;
  }

  unsigned LoadTet(vtkIdType t, double fs[4][3], double z[4], int32_t nb[4]) const
  {
    const int32_t* v = C.T + 4 * t;
    const double* p[4] = { C.Pt(v[0]), C.Pt(v[1]), C.Pt(v[2]), C.Pt(v[3]) };
    double s[6];
    int e = 0;
    for (int i = 0; i < 4; ++i)
    {
      for (int j = i + 1; j < 4; ++j)
      {
        s[e++] = tv::Side(R, v[i], p[i], v[j], p[j]);
      }
      z[i] = this->U(p[i]);
      nb[i] = C.N[4 * t + i];
    }
    tv::walk::FaceSides(s, fs);
    return tv::walk::FaceClasses(s);
  }

  vtkIdType Locate(double u, bool start, double& s) const
  {
    double x[3], lambda[4];
    bool inBox = true;
    for (int k = 0; k < 3; ++k)
    {
      x[k] = start ? this->X0[k] : R.O[k] + u * R.D[k];
      const double pad = 1e-9 * C.Diag;
      inBox = inBox && x[k] >= C.Bounds[2 * k] - pad && x[k] <= C.Bounds[2 * k + 1] + pad;
    }
    const vtkIdType t = (!start || inBox) ? C.Locate(x, lambda) : -1;
    if (t >= 0)
    {
      s = C.ScalarAt(t, C.T + 4 * t, lambda, 4);
    }
    return t;
  }

  template <class Leaf>
  void BoundaryFaces(double lo, double& hi, Leaf&& leaf) const
  {
    const auto& B = *C.Boundary;
    C.BoundaryTree->Ray(R.O, R.D, lo, hi,
      [&](int64_t item, double& h)
      {
        const int64_t bf = B[item];
        const vtkIdType t = static_cast<vtkIdType>(bf >> 2);
        const int f = static_cast<int>(bf & 3);
        const int* fv = vtkTetraMesh::FaceVertex[f];
        const int32_t ids[3] = { C.T[4 * t + fv[0]], C.T[4 * t + fv[1]], C.T[4 * t + fv[2]] };
        const double* p[3] = { C.Pt(ids[0]), C.Pt(ids[1]), C.Pt(ids[2]) };
        const double e[3] = { tv::Side(R, ids[0], p[0], ids[1], p[1]),
          tv::Side(R, ids[1], p[1], ids[2], p[2]), tv::Side(R, ids[2], p[2], ids[0], p[0]) };
        const double z[3] = { this->U(p[0]), this->U(p[1]), this->U(p[2]) };
        leaf(t, f, ids, e, z, h);
      });
  }

  // The normals of tet `cur` at ray parameters u0 and u1 (tvShading.h): its gradient when
  // flat, the interpolated vertex gradients when smooth.
  void Normals(vtkIdType cur, double u0, double u1, double n0[3], double n1[3]) const
  {
    if (!C.Shade->Smooth || !C.VertexGradients)
    {
      double g0;
      C.Mesh->GetTetGradient(cur, n0, g0);
      std::copy(n0, n0 + 3, n1);
      return;
    }
    double p[4][3];
    const double* g[4];
    for (int i = 0; i < 4; ++i)
    {
      const int32_t v = C.T[4 * cur + i];
      std::copy(C.Pt(v), C.Pt(v) + 3, p[i]);
      g[i] = C.VertexGradients->data() + 3 * static_cast<size_t>(v);
    }
    const double x0[3] = { R.O[0] + u0 * R.D[0], R.O[1] + u0 * R.D[1], R.O[2] + u0 * R.D[2] };
    const double x1[3] = { R.O[0] + u1 * R.D[0], R.O[1] + u1 * R.D[1], R.O[2] + u1 * R.D[2] };
    tv::shade::SmoothNormal(p, g, x0, n0);
    tv::shade::SmoothNormal(p, g, x1, n1);
  }

  // The volume of the segment (s0, s1) of tet `cur`, from scalar a to b over length l: the
  // exact integral, shaded when the property's Shade is on (composite only).
  void Volume(vtkIdType cur, double s0, double s1, double u0, double u1, double a, double b,
    double l, double out[4]) const
  {
    if (!C.Shade || !C.Shade->Active || !C.Mesh)
    {
      C.TF->IntegrateSegment(a, b, l, out);
      return;
    }
    // The piece's ends as fractions of the segment (isosurfaces split it where s crosses).
    const double ds = s1 - s0;
    const double fa = ds != 0.0 ? (a - s0) / ds : 0.0, fb = ds != 0.0 ? (b - s0) / ds : 1.0;
    const double ua = u0 + fa * (u1 - u0), ub = u0 + fb * (u1 - u0);
    double n0[3], n1[3];
    this->Normals(cur, ua, ub, n0, n1);
    tv::shade::ShadeSegment(
      *C.Shade, n0, n1, R.D, a, b, l,
      [this](double x, double y, double len, double o[4]) { C.TF->IntegrateSegment(x, y, len, o); },
      out);
  }

  // The segment of tet `cur` from u0 (scalar s0) to u1 (scalar s1): the volume, split at
  // the isosurfaces it crosses (tvIsoSurface.h) when there are any.
  void Integrate(vtkIdType cur, double s0, double s1, double u0, double u1, double piece[4])
  {
    const double L = (u1 - u0) * this->Len;
    if (!C.Iso || !C.Iso->Active())
    {
      this->Volume(cur, s0, s1, u0, u1, s0, s1, L, piece);
      return;
    }
    double cosine = 1.0;
    if (C.Iso->Count > 0 && C.PointScalars && C.Mesh)
    {
      double g[3], g0;
      C.Mesh->GetTetGradient(cur, g, g0);
      cosine = tv::iso::HeadlightCosine(g, R.D);
    }
    const double hit = tv::iso::IntegrateWithSurfaces(
      *C.Iso, s0, s1, L, cosine,
      [&](double a, double b, double l, double out[4])
      { this->Volume(cur, s0, s1, u0, u1, a, b, l, out); },
      piece);
    if (hit >= 0.0 && this->OpaqueHit < 0.0)
    {
      this->OpaqueHit = this->Tc + u0 + hit / this->Len;
    }
  }

  bool Blending() const { return C.Blend && C.Blend->Mode != tv::blend::Composite; }

  /// The ray's pixel: composited, or the blend mode's mapping of what the walk accumulated.
  bool Trace(const double origin[3], const double dir[3], double tmin, double tmax,
    std::vector<vtkTetraReferenceRenderer::RaySegment>* segs, double rgba[4])
  {
    this->Acc = tv::blend::Accumulator();
    const bool ok = this->Walk(origin, dir, tmin, tmax, segs, rgba);
    if (C.TF && this->Blending())
    {
      tv::blend::Resolve(*C.TF, *C.Blend, this->Acc, rgba);
    }
    return ok;
  }

  bool Walk(const double origin[3], const double dir[3], double tmin, double tmax,
    std::vector<vtkTetraReferenceRenderer::RaySegment>* segs, double rgba[4])
  {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
    this->OpaqueHit = -1.0;
    this->DD = Dot(dir, dir);
    if (!(tmax > tmin) || !(this->DD > 0.0) || !std::isfinite(this->DD))
    {
      return true;
    }
    this->Len = std::sqrt(this->DD);
    double rel[3];
    for (int k = 0; k < 3; ++k)
    {
      rel[k] = 0.5 * (C.Bounds[2 * k] + C.Bounds[2 * k + 1]) - origin[k];
    }
    this->Tc = Dot(rel, dir) / this->DD;
    for (int k = 0; k < 3; ++k)
    {
      R.O[k] = origin[k] + this->Tc * dir[k];
      R.D[k] = dir[k];
      this->X0[k] = origin[k] + tmin * dir[k];
    }
    this->Eps = this->ZeroStep = 1e-12 * C.Diag / this->Len;
    this->RecoverStep = 1e3 * this->Eps;
    // Clipping planes: the walk ends at t_out, and each segment is cut to [t_in, t_out].
    const bool clipping = C.Clip && C.Clip->Active();
    double keep = tmin;
    if (clipping && !tv::clip::WalkRange(*C.Clip, origin, dir, true, tmin, tmax, keep))
    {
      return true; // nothing of the ray is kept
    }
    const double uIn = keep - this->Tc;
    return tv::walk::Walk(*this, this->Chain, tmin - this->Tc, tmax - this->Tc,
      [&](vtkIdType cur, double u0, double u1, double s0, double s1)
      {
        if (clipping && !tv::clip::CutSegment(uIn, HUGE_VAL, u0, u1, s0, s1))
        {
          return false; // before t_in
        }
        if (segs)
        {
          segs->push_back({ cur, this->Tc + u0, this->Tc + u1, s0, s1 });
        }
        if (!C.TF)
        {
          return false;
        }
        if (this->Blending())
        {
          tv::blend::AccumulateSegment(
            *C.TF, *C.Blend, s0, s1, (u1 - u0) * this->Len, this->Acc, this->Pieces);
          return false; // every segment counts
        }
        double piece[4];
        this->Integrate(cur, s0, s1, u0, u1, piece);
        tv::CompositeFrontToBack(rgba, piece);
        // An opaque isosurface, or opaque: nothing behind can show.
        return !segs && (this->OpaqueHit >= 0.0 || rgba[3] > 1.0 - 1e-15);
      });
  }
};
} // namespace reference
} // namespace tv

#endif
