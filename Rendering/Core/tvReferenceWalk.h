// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvReferenceWalk.h
 * @brief  The ray walk of vtkTetraReferenceRenderer (GL-free, private).
 *
 * Context holds the read-only mesh arrays and search trees shared by the
 * threads; Walker traces one ray: entry through the boundary-face BVH (or
 * the tet that contains the near point), then tet to tet through face
 * adjacency with the exit face chosen by Plücker side tests (tvRayTet.h),
 * re-entry after leaving a non-convex mesh, and the exact integration of
 * every segment with vtkTetraTransferFunction::IntegrateSegment. The tie
 * rules for rays through edges and vertices and for flat tets are in
 * ExitFace; the GPU ray caster can mirror them.
 */
#ifndef tvReferenceWalk_h
#define tvReferenceWalk_h

#include "tvBlendModes.h"
#include "tvBVH.h"
#include "tvIsoSurface.h"
#include "tvRayTet.h"
#include "tvSegmentIntegration.h"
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
constexpr int MaxChain = 96; // tets visited at one ray parameter (around a vertex)

inline double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline double Volume6(const double* a, const double* b, const double* c, const double* d)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
    u[2] * (v[0] * w[1] - v[1] * w[0]);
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
  const tv::iso::Model* Iso = nullptr;           // isosurfaces (null or inactive: none)
  const tv::blend::Params* Blend = nullptr;      // blend mode (null or Composite: composite)
  const vtkTetraMesh* Mesh = nullptr;            // for the tets' gradients (shading)
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
  double Diag = 1.0;
  vtkIdType MaxSteps = 1000;
  // Tets may overlap (vtkTetraMesh::HasOverlaps): re-enter in the order of the layers'
  // entries, (u, tet) lexicographic, instead of after the last exit.
  bool Overlaps = false;

  const double* Pt(int64_t id) const { return this->P + 3 * id; }

  // Barycentric coordinates of x in tet t; false for a degenerate tet.
  bool Barycentric(vtkIdType t, const double x[3], double l[4]) const
  {
    const int32_t* v = this->T + 4 * t;
    const double* p[4] = { Pt(v[0]), Pt(v[1]), Pt(v[2]), Pt(v[3]) };
    const double vol = Volume6(p[0], p[1], p[2], p[3]);
    double e = 0.0;
    for (int i = 0; i < 3; ++i)
    {
      e = std::max(e, std::fabs(p[1][i] - p[0][i]) + std::fabs(p[2][i] - p[0][i]) +
          std::fabs(p[3][i] - p[0][i]));
    }
    if (!(std::fabs(vol) > 1e-12 * e * e * e))
    {
      return false;
    }
    l[0] = Volume6(x, p[1], p[2], p[3]) / vol;
    l[1] = Volume6(p[0], x, p[2], p[3]) / vol;
    l[2] = Volume6(p[0], p[1], x, p[3]) / vol;
    l[3] = Volume6(p[0], p[1], p[2], x) / vol;
    return true;
  }

  vtkIdType Locate(const double x[3], double lambda[4]) const
  {
    if (!this->TetTree || this->TetTree->Empty())
    {
      return -1;
    }
    vtkIdType best = -1;
    double bestMin = -1e-10;
    this->TetTree->Point(x, [&](int64_t t) {
      double l[4];
      if (!this->Barycentric(t, x, l))
      {
        return false;
      }
      const double m = std::min(std::min(l[0], l[1]), std::min(l[2], l[3]));
      if (m > bestMin)
      {
        bestMin = m;
        best = t;
        std::copy(l, l + 4, lambda);
      }
      return m > 1e-9; // well inside: no better answer
    });
    return best;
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

// The walk of one ray; parameters u are relative to the reference point O = origin + tc dir.
struct Walker
{
  const Context& C;
  tv::PluckerRay R;
  double DD = 1.0, Len = 1.0, Tc = 0.0, Eps = 0.0;
  vtkIdType Chain[MaxChain];
  int NChain = 0;
  double OpaqueHit = -1.0; // ray parameter of the first opaque isosurface of the last Trace
  tv::blend::Accumulator Acc;          // the blend mode's per-ray state
  std::vector<tv::LinearPiece> Pieces; // scratch of the blend integrals

  explicit Walker(const Context& c)
    : C(c)
  {
  }

  bool InChain(vtkIdType t) const { return std::find(this->Chain, this->Chain + this->NChain, t) != this->Chain + this->NChain; }

  double U(const double* x) const
  {
    const double d[3] = { x[0] - R.O[0], x[1] - R.O[1], x[2] - R.O[2] };
    return Dot(d, R.D) / this->DD;
  }

  // The nearest boundary face entered through at u >= ulo (not a tet of the chain); when
  // `ordered` (overlaps), the first in (u, tet) order strictly after (ulo, afterTet).
  bool NextEntry(double ulo, double uhi, vtkIdType& tet, int& face, double& u, double& s,
    bool ordered = false, vtkIdType afterTet = -1) const
  {
    double best = uhi + this->Eps;
    bool found = false;
    double thi = best;
    const auto& B = *C.Boundary;
    C.BoundaryTree->Ray(R.O, R.D, ulo - this->Eps, thi, [&](int64_t item, double& hi) {
      const int64_t bf = B[item];
      const vtkIdType t = static_cast<vtkIdType>(bf >> 2);
      const int f = static_cast<int>(bf & 3);
      const int32_t ids[3] = { C.T[4 * t + vtkTetraMesh::FaceVertex[f][0]],
        C.T[4 * t + vtkTetraMesh::FaceVertex[f][1]], C.T[4 * t + vtkTetraMesh::FaceVertex[f][2]] };
      const double* p[3] = { C.Pt(ids[0]), C.Pt(ids[1]), C.Pt(ids[2]) };
      const double sab = tv::Side(R, ids[0], p[0], ids[1], p[1]);
      const double sbc = tv::Side(R, ids[1], p[1], ids[2], p[2]);
      const double sca = tv::Side(R, ids[2], p[2], ids[0], p[0]);
      if (tv::Classify(sab, sbc, sca) != tv::Crossing::Entering)
      {
        return;
      }
      double w[3];
      tv::CrossingWeights(sab, sbc, sca, w);
      const double uf = w[0] * U(p[0]) + w[1] * U(p[1]) + w[2] * U(p[2]);
      if (ordered)
      {
        // Entry order: strictly after (ulo, afterTet), the smallest (u, tet) first.
        if (uf < ulo || (uf == ulo && t <= afterTet) || uf > best ||
          (found && uf == best && t >= tet))
        {
          return;
        }
      }
      else if (uf < ulo - this->Eps || uf >= best || this->InChain(t))
      {
        return;
      }
      best = uf;
      hi = uf + this->Eps;
      tet = t;
      face = f;
      s = C.ScalarAt(t, ids, w, 3);
      found = true;
    });
    u = ordered ? best : std::max(best, ulo);
    return found;
  }

  // Choose the face through which the ray leaves `tet` (entered through `entry`, -1: none).
  // Returns -1 when every way out leads back into the chain.
  int ExitFace(vtkIdType tet, int entry, double w[3], int32_t ids[3]) const
  {
    const int32_t* v = C.T + 4 * tet;
    const double* p[4] = { C.Pt(v[0]), C.Pt(v[1]), C.Pt(v[2]), C.Pt(v[3]) };
    double side[4][4];
    for (int i = 0; i < 4; ++i)
    {
      side[i][i] = 0.0;
      for (int j = i + 1; j < 4; ++j)
      {
        side[i][j] = tv::Side(R, v[i], p[i], v[j], p[j]);
        side[j][i] = -side[i][j];
      }
    }
    // The ray leaves through the other layer of faces than the one it entered by: for a
    // positively oriented tet the entry is Entering and the exit Leaving; a flat or
    // inverted tet has its windings reversed, so the entry face's own class decides.
    tv::Crossing out = tv::Crossing::Leaving;
    if (entry >= 0)
    {
      const int* fv = vtkTetraMesh::FaceVertex[entry];
      if (tv::Classify(side[fv[0]][fv[1]], side[fv[1]][fv[2]], side[fv[2]][fv[0]]) ==
        tv::Crossing::Leaving)
      {
        out = tv::Crossing::Entering;
      }
    }
    int best = -1;
    double bestKey[4] = { 0, 0, 0, 0 };
    double bestE[3] = { 0, 0, 0 };
    for (int f = 0; f < 4; ++f)
    {
      if (f == entry)
      {
        continue;
      }
      const int* fv = vtkTetraMesh::FaceVertex[f];
      const double e[3] = { side[fv[0]][fv[1]], side[fv[1]][fv[2]], side[fv[2]][fv[0]] };
      const tv::Crossing cr = tv::Classify(e[0], e[1], e[2]);
      const int32_t nb = C.N[4 * tet + f];
      if (nb >= 0 && this->InChain(nb))
      {
        continue;
      }
      const double mn = std::min(e[0], std::min(e[1], e[2]));
      const double mx = std::max(e[0], std::max(e[1], e[2]));
      const double sum = e[0] + e[1] + e[2];
      // Lexicographic key, smaller is better: the exit layer, then the entry layer (a
      // zero-length step around an edge or a vertex), then a near miss; a crossing through
      // the face's interior; an interior face; the most frontal face.
      double key[4];
      if (cr != tv::Crossing::None)
      {
        const bool leaving = cr == tv::Crossing::Leaving;
        key[0] = cr == out ? 0 : 1;
        key[1] = (leaving ? mn > 0 : mx < 0) ? 0 : 1;
        key[3] = leaving ? -sum : sum;
      }
      else
      {
        const double a = std::fabs(e[0]) + std::fabs(e[1]) + std::fabs(e[2]);
        key[0] = 2;
        key[1] = 0;
        key[3] = a > 0 ? -std::max(mn, -mx) / a : 1.0; // closest to crossing first
      }
      key[2] = nb >= 0 ? 0 : 1;
      if (best < 0 || std::lexicographical_compare(key, key + 4, bestKey, bestKey + 4))
      {
        best = f;
        std::copy(key, key + 4, bestKey);
        std::copy(e, e + 3, bestE);
      }
    }
    if (best < 0)
    {
      return -1;
    }
    const int* fv = vtkTetraMesh::FaceVertex[best];
    for (int k = 0; k < 3; ++k)
    {
      ids[k] = v[fv[k]];
    }
    double e[3] = { bestE[0], bestE[1], bestE[2] };
    if (bestKey[0] == 2)
    {
      // A near miss (rounding at an edge): the nearest point of the face.
      const double sgn = (e[0] + e[1] + e[2]) >= 0 ? 1.0 : -1.0;
      for (double& x : e)
      {
        x = std::max(sgn * x, 0.0);
      }
      if (e[0] + e[1] + e[2] == 0.0)
      {
        e[0] = e[1] = e[2] = 1.0;
      }
    }
    tv::CrossingWeights(e[0], e[1], e[2], w);
    return best;
  }

  // The segment of tet `cur` from u0 (scalar s0) to u1 (scalar s1): the volume, split at
  // the isosurfaces it crosses (tvIsoSurface.h) when there are any.
  void Integrate(vtkIdType cur, double s0, double s1, double u0, double u1, double piece[4])
  {
    const double L = (u1 - u0) * this->Len;
    if (!C.Iso || !C.Iso->Active())
    {
      C.TF->IntegrateSegment(s0, s1, L, piece);
      return;
    }
    double cosine = 1.0;
    if (C.Iso->Count > 0 && C.PointScalars && C.Mesh)
    {
      double g[3], g0;
      C.Mesh->GetTetGradient(cur, g, g0);
      cosine = tv::iso::HeadlightCosine(g, R.D);
    }
    const double hit = tv::iso::IntegrateWithSurfaces(*C.Iso, s0, s1, L, cosine,
      [this](double a, double b, double l, double out[4]) { C.TF->IntegrateSegment(a, b, l, out); },
      piece);
    if (hit >= 0.0 && this->OpaqueHit < 0.0)
    {
      this->OpaqueHit = this->Tc + u0 + hit / this->Len;
    }
  }

  void Push(vtkIdType t, bool& ok)
  {
    if (this->NChain >= MaxChain)
    {
      ok = false;
      this->NChain = 0;
    }
    this->Chain[this->NChain++] = t;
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
    double center[3], rel[3];
    for (int k = 0; k < 3; ++k)
    {
      center[k] = 0.5 * (C.Bounds[2 * k] + C.Bounds[2 * k + 1]);
      rel[k] = center[k] - origin[k];
    }
    this->Tc = Dot(rel, dir) / this->DD;
    for (int k = 0; k < 3; ++k)
    {
      R.O[k] = origin[k] + this->Tc * dir[k];
      R.D[k] = dir[k];
    }
    this->Eps = 1e-12 * C.Diag / this->Len;
    const double umin = tmin - this->Tc, umax = tmax - this->Tc;
    bool ok = true;
    this->NChain = 0;

    vtkIdType cur = -1;
    int entry = -1;
    double ucur = umin, scur = 0.0;
    // Start: inside the mesh at the near point, or the first boundary face entered.
    double x0[3];
    bool inBox = true;
    for (int k = 0; k < 3; ++k)
    {
      x0[k] = origin[k] + tmin * dir[k];
      const double pad = 1e-9 * C.Diag;
      inBox = inBox && x0[k] >= C.Bounds[2 * k] - pad && x0[k] <= C.Bounds[2 * k + 1] + pad;
    }
    double lambda[4];
    if (inBox && (cur = C.Locate(x0, lambda)) >= 0)
    {
      scur = C.ScalarAt(cur, C.T + 4 * cur, lambda, 4);
    }
    else if (!this->NextEntry(umin, umax, cur, entry, ucur, scur, C.Overlaps))
    {
      return true;
    }
    // The current layer's entry (overlaps: the next layer is the next entry after it).
    double layerU = ucur;
    vtkIdType layerTet = cur;
    int recoveries = 0;
    for (vtkIdType step = 0; step < C.MaxSteps; ++step)
    {
      double w[3];
      int32_t ids[3];
      const int f = this->ExitFace(cur, entry, w, ids);
      if (f < 0)
      {
        // Every way out leads back to a tet already visited here: lost. Recover just ahead.
        ok = false;
        if (++recoveries > 8)
        {
          return false;
        }
        const double u = ucur + 1e3 * this->Eps;
        double x[3];
        for (int k = 0; k < 3; ++k)
        {
          x[k] = R.O[k] + u * R.D[k];
        }
        this->NChain = 0;
        entry = -1;
        cur = C.Locate(x, lambda);
        ucur = u;
        if (cur >= 0)
        {
          scur = C.ScalarAt(cur, C.T + 4 * cur, lambda, 4);
        }
        else if (!this->NextEntry(u, umax, cur, entry, ucur, scur))
        {
          return false;
        }
        continue;
      }
      double ue = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        ue += w[k] * U(C.Pt(ids[k]));
      }
      if (ue <= ucur + this->Eps)
      {
        ue = ucur; // through an edge or a vertex, or a flat tet: a zero-length step
      }
      double se = C.ScalarAt(cur, ids, w, 3);
      const bool last = ue >= umax;
      if (last)
      {
        se = ue > ucur ? scur + (se - scur) * ((umax - ucur) / (ue - ucur)) : scur;
        ue = umax;
      }
      if (ue > ucur)
      {
        if (segs)
        {
          segs->push_back({ cur, this->Tc + ucur, this->Tc + ue, scur, se });
        }
        if (C.TF && this->Blending())
        {
          tv::blend::AccumulateSegment(
            *C.TF, *C.Blend, scur, se, (ue - ucur) * this->Len, this->Acc, this->Pieces);
        }
        else if (C.TF)
        {
          double piece[4];
          this->Integrate(cur, scur, se, ucur, ue, piece);
          tv::CompositeFrontToBack(rgba, piece);
          if (this->OpaqueHit >= 0.0 && !segs)
          {
            return ok; // an opaque isosurface: nothing behind can show
          }
          if (!segs && rgba[3] > 1.0 - 1e-15)
          {
            return ok; // opaque: nothing behind can show
          }
        }
      }
      if (last && !C.Overlaps)
      {
        return ok;
      }
      if (ue > ucur)
      {
        this->NChain = 0;
      }
      this->Push(cur, ok);
      const int32_t nb = last ? -1 : C.N[4 * cur + f];
      if (nb >= 0)
      {
        int back = -1;
        for (int j = 0; j < 4; ++j)
        {
          if (C.N[4 * nb + j] == cur)
          {
            back = j;
            break;
          }
        }
        cur = nb;
        entry = back;
        ucur = ue;
        scur = C.PointScalars ? se : C.S[nb];
        continue;
      }
      // Left the mesh: the next boundary face entered, at the same point or further on;
      // with overlaps, the next entry after this layer's own (it may lie before the exit).
      double un;
      if (C.Overlaps)
      {
        if (!this->NextEntry(layerU, umax, cur, entry, un, scur, true, layerTet))
        {
          return ok;
        }
        this->NChain = 0;
        layerU = un;
        layerTet = cur;
      }
      else if (!this->NextEntry(ue, umax, cur, entry, un, scur))
      {
        return ok;
      }
      if (un > ue + this->Eps)
      {
        this->NChain = 0;
      }
      ucur = un;
    }
    return false; // the step bound
  }
};
} // namespace reference
} // namespace tv

#endif
