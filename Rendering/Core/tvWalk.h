// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvWalk.h
 * @brief  The tet-to-tet ray walk shared by vtkTetraReferenceRenderer (double, tvReferenceWalk.h)
 *         and the CPU ray caster (float, tvCPUWalk.h) (GL-free, private).
 *
 * Platis & Theoharis, "Fast Ray-Tetrahedron Intersection Using Plücker Coordinates" (JGT
 * 8(4), 2003): the exit face of a tet is chosen from the Plücker sides of its six edges.
 * The walk is written once here, templated on a geometry G that supplies the sides of a
 * tet's edges and the ray parameters of its vertices in its own precision:
 *
 * - `using Real`: the scalar type of the mesh's scalars (float or double);
 * - `Eps`, `ZeroStep`, `RecoverStep` (ray-parameter tolerances), `Overlaps`, `MaxSteps`,
 *   `PointScalars`;
 * - `LoadTet(t, fs[4][3], z[4], nb[4])`: the sides of each face's edges in its winding
 *   (FaceSides: from the six edge sides, one evaluation per edge), the ray parameters of its
 *   vertices and its neighbours' tet ids (-1: boundary); it returns the faces' classes
 *   (FaceClasses of the six edge sides);
 * - `Vertices(t)`, `Back(t, f)` (the neighbour's face back to t), `ScalarAt(t, ids, w, n)`,
 *   `CellScalar(t)`;
 * - `Locate(z, boxCheck, tet, s)`: the tet containing the ray's point at z (-1: none);
 * - `BoundaryFaces(lo, hi, leaf)`: the boundary faces the ray may cross in [lo, hi], each
 *   as leaf(t, f, ids[3], sides[3], z[3], hi&).
 *
 * The tie rules (rays through edges and vertices, flat and inverted tets, the chain of
 * tets visited at one parameter, re-entry of non-convex meshes and the entry-order re-entry
 * of overlapping meshes) live in ExitFace, NextEntry and Walk, so both precisions follow
 * them identically.
 */
#ifndef tvWalk_h
#define tvWalk_h

#include "tvBVH.h"
#include "tvRayTet.h"
#include "vtkTetraMesh.h"
#include "vtkType.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__GNUC__)
#define TV_WALK_INLINE inline __attribute__((always_inline)) // once per step
#else
#define TV_WALK_INLINE inline
#endif

namespace tv
{
namespace walk
{
constexpr int MaxChain = 96; // tets visited at one ray parameter (around a vertex)

constexpr int RecentTets = 16; // the last tets walked, never re-entered from the boundary

/**
 * The tets visited at the current ray parameter (zero-length steps around an edge or vertex),
 * and the last RecentTets tets walked whatever their segments' lengths: a line meets a convex
 * tet in one interval, so NextEntry never re-enters one of those through a face that its
 * tolerance (Eps) accepts just behind the exit, such as the face that tet was entered by.
 */
struct Chain
{
  vtkIdType T[MaxChain];
  int N = 0;
  vtkIdType Recent[RecentTets]; // a ring, -1 in the slots not yet used (ClearRecent)
  unsigned NextRecent = 0;      // the slot of the next tet pushed (wraps harmlessly)

  void ClearRecent() { std::fill(this->Recent, this->Recent + RecentTets, vtkIdType(-1)); }

  bool WalkedRecently(vtkIdType t) const
  {
    for (int i = 0; i < RecentTets; ++i)
    {
      if (this->Recent[i] == t)
      {
        return true;
      }
    }
    return false;
  }

  bool Has(vtkIdType t) const
  {
    for (int i = 0; i < this->N; ++i)
    {
      if (this->T[i] == t)
      {
        return true;
      }
    }
    return false;
  }

  void Push(vtkIdType t, bool& ok)
  {
    if (this->N >= MaxChain)
    {
      ok = false;
      this->N = 0;
    }
    this->T[this->N++] = t;
    this->Recent[this->NextRecent++ % RecentTets] = t;
  }
};

/// Six times the signed volume of the tet (a, b, c, d).
inline double Volume6(const double* a, const double* b, const double* c, const double* d)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
    u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/// Barycentric coordinates of x in the tet p; false for a degenerate tet.
inline bool Barycentric(const double p[4][3], const double x[3], double l[4])
{
  const double vol = Volume6(p[0], p[1], p[2], p[3]);
  double e = 0.0;
  for (int i = 0; i < 3; ++i)
  {
    e = std::max(e,
      std::fabs(p[1][i] - p[0][i]) + std::fabs(p[2][i] - p[0][i]) + std::fabs(p[3][i] - p[0][i]));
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

/**
 * The tet of `tree` containing x, with its barycentric coordinates: the one whose smallest
 * coordinate is largest and above `floor`, searched until one is above `good` (well inside).
 * corners(t, p): tet t's vertices in double. -1 when none.
 */
template <class Corners>
vtkIdType Locate(const tv::BVH& tree, const double x[3], double floor, double good,
  Corners&& corners, double lambda[4])
{
  if (tree.Empty())
  {
    return -1;
  }
  vtkIdType best = -1;
  double bestMin = floor;
  tree.Point(x,
    [&](int64_t t)
    {
      double p[4][3], l[4];
      corners(t, p);
      if (!Barycentric(p, x, l))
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
      return m > good; // well inside: no better answer
    });
  return best;
}

/// The windings of FaceVertex (face 0 is (1, 2, 3), 1 is (0, 3, 2), 2 is (0, 1, 3), 3 is
/// (0, 2, 1)) over the six edge sides s = (01, 02, 03, 12, 13, 23): face f's k-th side is
/// s[FaceEdge[f][k]], negated where FaceEdgeNegated[f][k] (the edge run backwards).
constexpr int FaceEdge[4][3] = { { 3, 5, 4 }, { 2, 5, 1 }, { 0, 4, 2 }, { 1, 3, 0 } };
constexpr bool FaceEdgeNegated[4][3] = { { false, false, true }, { false, true, true },
  { false, false, true }, { false, true, true } };

/**
 * The sides of each face's edges in its winding from the six edge sides, each edge evaluated
 * once: the reverse direction is its exact negation.
 */
TV_WALK_INLINE void FaceSides(const double s[6], double fs[4][3])
{
  for (int f = 0; f < 4; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const double e = s[FaceEdge[f][k]];
      fs[f][k] = FaceEdgeNegated[f][k] ? -e : e;
    }
  }
}

/**
 * The classes of the four faces from the signs of the six edge sides (bit e of pos: s[e] > 0;
 * of neg: s[e] < 0; FaceSides' order): bit f (0 to 3) when face f's three sides in its winding
 * are all > 0 (left through its interior), bit 4 + f when Classify finds it Leaving (all >= 0,
 * one > 0).
 */
constexpr unsigned FaceClassesOf(unsigned pos, unsigned neg)
{
  unsigned code = 0;
  for (int f = 0; f < 4; ++f)
  {
    bool allPositive = true, noneNegative = true, onePositive = false;
    for (int k = 0; k < 3; ++k)
    {
      const unsigned e = static_cast<unsigned>(FaceEdge[f][k]);
      const bool positive = ((FaceEdgeNegated[f][k] ? neg : pos) >> e) & 1u;
      const bool negative = ((FaceEdgeNegated[f][k] ? pos : neg) >> e) & 1u;
      allPositive = allPositive && positive;
      noneNegative = noneNegative && !negative;
      onePositive = onePositive || positive;
    }
    code |= (allPositive ? 1u : 0u) << f;
    code |= (noneNegative && onePositive ? 1u : 0u) << (4 + f);
  }
  return code;
}

/// FaceClassesOf for every (pos, neg), indexed by pos | neg << 6 (4 KiB: one load per step).
struct FaceClassTable
{
  unsigned char Code[4096] = {};
  constexpr FaceClassTable()
  {
    for (unsigned i = 0; i < 4096; ++i)
    {
      this->Code[i] = static_cast<unsigned char>(FaceClassesOf(i & 63u, i >> 6));
    }
  }
};
inline constexpr FaceClassTable FaceClassCodes{};

/// FaceClassesOf(pos, neg) from the table.
TV_WALK_INLINE unsigned FaceClasses(unsigned pos, unsigned neg)
{
  return FaceClassCodes.Code[pos | (neg << 6)];
}

/// The same from the six edge sides.
TV_WALK_INLINE unsigned FaceClasses(const double s[6])
{
  unsigned pos = 0, neg = 0;
  for (int e = 0; e < 6; ++e)
  {
    pos |= static_cast<unsigned>(s[e] > 0.0) << e;
    neg |= static_cast<unsigned>(s[e] < 0.0) << e;
  }
  return FaceClasses(pos, neg);
}

/**
 * The face through which the ray leaves a tet entered through `entry` (-1: none), with the
 * crossing's barycentric weights w (of the face's vertices in FaceVertex order); -1 when
 * every way out leads back into the chain. fs: the faces' sides (FaceSides); classes: their
 * classes (FaceClasses); nb: the neighbours' tet ids (-1: boundary).
 */
TV_WALK_INLINE int ExitFace(const double fs[4][3], unsigned classes, int entry, const int32_t nb[4],
  const Chain& chain, double w[3])
{
  // The ray leaves through the other layer of faces than the one it entered by: for a
  // positively oriented tet the entry is Entering and the exit Leaving; a flat or inverted
  // tet has its windings reversed, so the entry face's own class (Classify's) decides.
  tv::Crossing out = tv::Crossing::Leaving;
  if (entry >= 0 && ((classes >> (4 + entry)) & 1u))
  {
    out = tv::Crossing::Entering;
  }
  // Fast path: one face whose interior the ray leaves through, into a tet not in the chain
  // (the unique best key of the rules below).
  if (out == tv::Crossing::Leaving)
  {
    // The faces left through their interior, as a bit mask (no data-dependent branches).
    unsigned mask = classes & 15u;
    if (entry >= 0)
    {
      mask &= ~(1u << entry);
    }
    // The lowest face of the mask (3 for none), without a branch on which face it is.
#if defined(__GNUC__)
    const int only = __builtin_ctz(mask | 8u);
#else
    const int only = (mask & 1u) ? 0 : ((mask & 2u) ? 1 : ((mask & 4u) ? 2 : 3));
#endif
    if (mask != 0 && (mask & (mask - 1)) == 0 && (nb[only] < 0 || !chain.Has(nb[only])))
    {
      const double* e = fs[only];
      tv::CrossingWeights(e[0], e[1], e[2], w);
      return only;
    }
  }
  int best = -1;
  double bestKey[4] = { 0, 0, 0, 0 };
  double bestE[3] = { 0, 0, 0 };
  for (int f = 0; f < 4; ++f)
  {
    if (f == entry || (nb[f] >= 0 && chain.Has(nb[f])))
    {
      continue;
    }
    const double* e = fs[f];
    const tv::Crossing cr = tv::Classify(e[0], e[1], e[2]);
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
    key[2] = nb[f] >= 0 ? 0 : 1;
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
  if (bestKey[0] == 2)
  {
    // A near miss (rounding at an edge): the nearest point of the face.
    const double sgn = (bestE[0] + bestE[1] + bestE[2]) >= 0 ? 1.0 : -1.0;
    for (double& x : bestE)
    {
      x = std::max(sgn * x, 0.0);
    }
    if (bestE[0] + bestE[1] + bestE[2] == 0.0)
    {
      bestE[0] = bestE[1] = bestE[2] = 1.0;
    }
  }
  tv::CrossingWeights(bestE[0], bestE[1], bestE[2], w);
  return best;
}

/**
 * The nearest boundary face entered through at z >= zlo (not a tet of the chain); when
 * `ordered` (overlaps), the first in (z, tet) order strictly after (zlo, afterTet).
 */
template <class G>
bool NextEntry(const G& g, const Chain& chain, double zlo, double zhi, vtkIdType& tet, int& face,
  double& z, typename G::Real& s, bool ordered = false, vtkIdType afterTet = -1)
{
  double best = zhi + g.Eps;
  bool found = false;
  double thi = best;
  g.BoundaryFaces(zlo - g.Eps, thi,
    [&](vtkIdType t, int f, const int32_t ids[3], const double e[3], const double zv[3], double& hi)
    {
      if (tv::Classify(e[0], e[1], e[2]) != tv::Crossing::Entering)
      {
        return;
      }
      double w[3];
      tv::CrossingWeights(e[0], e[1], e[2], w);
      const double zf = w[0] * zv[0] + w[1] * zv[1] + w[2] * zv[2];
      if (ordered)
      {
        // Entry order: strictly after (zlo, afterTet), the smallest (z, tet) first.
        if (zf < zlo || (zf == zlo && t <= afterTet) || zf > best ||
          (found && zf == best && t >= tet))
        {
          return;
        }
      }
      else if (zf < zlo - g.Eps || zf >= best || chain.Has(t) || chain.WalkedRecently(t))
      {
        return;
      }
      best = zf;
      hi = zf + g.Eps;
      tet = t;
      face = f;
      s = g.ScalarAt(t, ids, w, 3);
      found = true;
    });
  z = ordered ? best : std::max(best, zlo);
  return found;
}

/// Where the walk is: the current tet, the face it entered by, the ray parameter and scalar.
template <class Real>
struct State
{
  vtkIdType Tet = -1;
  int Entry = -1;
  double Z = 0.0;
  Real S = 0;
};

/**
 * One step out of st.Tet: the exit face f and its crossing (z, scalar se) clipped to zmax.
 * Returns f, or -1 when lost (every way out leads back into the chain).
 */
template <class G>
TV_WALK_INLINE int Step(const G& g, const Chain& chain, const State<typename G::Real>& st,
  double zmax, double& ze, typename G::Real& se, bool& last, int32_t nb[4])
{
  using Real = typename G::Real;
  double fs[4][3], zv[4], w[3];
  const unsigned classes = g.LoadTet(st.Tet, fs, zv, nb);
  const int f = ExitFace(fs, classes, st.Entry, nb, chain, w);
  if (f < 0)
  {
    return -1;
  }
  const int* fv = vtkTetraMesh::FaceVertex[f];
  ze = w[0] * zv[fv[0]] + w[1] * zv[fv[1]] + w[2] * zv[fv[2]];
  if (ze <= st.Z + g.ZeroStep)
  {
    ze = st.Z; // through an edge or a vertex, or a flat tet: a zero-length step
  }
  const int32_t* v = g.Vertices(st.Tet);
  const int32_t ids[3] = { v[fv[0]], v[fv[1]], v[fv[2]] };
  se = g.ScalarAt(st.Tet, ids, w, 3);
  last = ze >= zmax;
  if (last)
  {
    se = ze > st.Z ? st.S + (se - st.S) * static_cast<Real>((zmax - st.Z) / (ze - st.Z)) : st.S;
    ze = zmax;
  }
  return f;
}

/**
 * One ray's walk over [zmin, zmax] as a state machine: Start, then Advance until it returns
 * false; Result is then Walk's return. A caller may advance several rays' walks in turn (their
 * steps are independent chains of dependent loads, which the processor overlaps).
 */
template <class G>
struct Walker
{
  using Real = typename G::Real;
  const G& g;
  Chain& chain;
  double zmax;
  State<Real> st;
  double layerZ = 0.0;     // the current layer's entry (overlaps: the next layer is the next
  vtkIdType layerTet = -1; // entry after it)
  int recoveries = 0;
  vtkIdType step = 0;
  bool ok = true;
  bool Result = true; // Walk's return once Advance returned false

  Walker(const G& geometry, Chain& c, double zhi)
    : g(geometry)
    , chain(c)
    , zmax(zhi)
  {
  }

  /// Start inside the mesh at the near point, or at the first boundary face entered; false
  /// (Result true) when the ray meets nothing.
  bool Start(double zmin)
  {
    this->chain.N = 0;
    this->chain.ClearRecent();
    this->st.Z = zmin;
    if ((this->st.Tet = g.Locate(zmin, true, this->st.S)) < 0 &&
      !NextEntry(g, this->chain, zmin, this->zmax, this->st.Tet, this->st.Entry, this->st.Z,
        this->st.S, g.Overlaps))
    {
      this->Result = true;
      return false;
    }
    this->layerZ = this->st.Z;
    this->layerTet = this->st.Tet;
    return true;
  }

  /// The walk's end: Result set, false returned.
  bool End(bool result)
  {
    this->Result = result;
    return false;
  }

  /**
   * One step: visit(tet, z0, z1, s0, s1) for its segment if of positive length (true: stop).
   * False when the walk is over (Result: false when it broke, lost or at the step bound).
   */
  template <class Visit>
  TV_WALK_INLINE bool Advance(Visit&& visit)
  {
    if (this->step >= g.MaxSteps)
    {
      return this->End(false); // the step bound
    }
    ++this->step;
    State<Real>& s = this->st;
    double ze;
    Real se;
    bool last;
    int32_t nb[4];
    const int f = Step(g, this->chain, s, this->zmax, ze, se, last, nb);
    if (f < 0)
    {
      // Lost: recover just ahead.
      this->ok = false;
      if (++this->recoveries > 8)
      {
        return this->End(false);
      }
      this->chain.N = 0;
      s.Entry = -1;
      s.Z += g.RecoverStep;
      if ((s.Tet = g.Locate(s.Z, false, s.S)) < 0 &&
        !NextEntry(g, this->chain, s.Z, this->zmax, s.Tet, s.Entry, s.Z, s.S))
      {
        return this->End(false);
      }
      return true;
    }
    if (ze > s.Z)
    {
      if (visit(s.Tet, s.Z, ze, s.S, se))
      {
        return this->End(this->ok);
      }
      this->chain.N = 0;
    }
    if (last && !g.Overlaps)
    {
      return this->End(this->ok);
    }
    this->chain.Push(s.Tet, this->ok);
    const int32_t next = last ? -1 : nb[f];
    if (next >= 0)
    {
      s.Entry = g.Back(s.Tet, f);
      s.Tet = next;
      s.Z = ze;
      s.S = g.PointScalars ? se : g.CellScalar(next);
      return true;
    }
    // Left the mesh: the next boundary face entered, at the same point or further on;
    // with overlaps, the next entry after this layer's own (it may lie before the exit).
    double zn;
    if (g.Overlaps)
    {
      if (!NextEntry(g, this->chain, this->layerZ, this->zmax, s.Tet, s.Entry, zn, s.S, true,
            this->layerTet))
      {
        return this->End(this->ok);
      }
      this->chain.N = 0;
      this->layerZ = zn;
      this->layerTet = s.Tet;
    }
    else if (!NextEntry(g, this->chain, ze, this->zmax, s.Tet, s.Entry, zn, s.S))
    {
      return this->End(this->ok);
    }
    if (zn > ze + g.Eps)
    {
      this->chain.N = 0;
    }
    s.Z = zn;
    return true;
  }
};

/**
 * Walk the ray over [zmin, zmax]: visit(tet, z0, z1, s0, s1) for every segment of positive
 * length in order (true: stop). Returns false when the walk broke (lost, step bound).
 */
template <class G, class Visit>
bool Walk(const G& g, Chain& chain, double zmin, double zmax, Visit&& visit)
{
  Walker<G> w(g, chain, zmax);
  if (w.Start(zmin))
  {
    while (w.Advance(visit))
    {
    }
  }
  return w.Result;
}
} // namespace walk
} // namespace tv

#endif
