// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvRayTet.h
 * @brief  GL-free Plücker-coordinate kernels of the ray-tetrahedron walk.
 *
 * Platis & Theoharis, "Fast Ray-Tetrahedron Intersection Using Plücker
 * Coordinates" (JGT 8(4), 2003). For the line L = O + t D and the directed
 * edge a -> b, the permuted inner product of their Plücker coordinates is
 *
 *   side(a, b) = D . ((a - O) x (b - O)),
 *
 * positive when L passes the edge counter-clockwise seen along D. A triangle
 * (a, b, c) wound counter-clockwise seen from outside is crossed by L leaving
 * the solid when its three sides are >= 0 (entering: <= 0), and the crossing
 * point has the barycentric weights (side(b, c), side(c, a), side(a, b)) /
 * their sum (the sum is D . n for the triangle's area normal n).
 *
 * Robustness comes from evaluating each edge once per orientation: Side()
 * always computes the product with the vertex of smaller global id first and
 * negates for the other direction, so the two tets sharing a face see exactly
 * opposite values and a walk can neither skip nor double a segment at an edge
 * or a vertex. Exact zeros (the line through an edge or a vertex) are left to
 * the walk's tie rules (vtkTetraReferenceRenderer). O should be a point of the
 * line near the mesh, for accuracy; every query along one ray must use the
 * same O and D.
 */
#ifndef tvRayTet_h
#define tvRayTet_h

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tv
{

struct PluckerRay
{
  double O[3]; // a point of the line (the same for a whole ray)
  double D[3]; // its direction
};

namespace detail
{
// Exact sign of a sum of doubles: grow a nonoverlapping expansion (Shewchuk, "Adaptive
// Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997) and take
// the sign of its largest component.
inline int ExactSumSign(const double* terms, int n)
{
  double e[128];
  int m = 0;
  for (int i = 0; i < n; ++i)
  {
    double q = terms[i];
    int k = 0;
    for (int j = 0; j < m; ++j)
    {
      const double x = q + e[j];
      const double bv = x - q;
      const double av = x - bv;
      const double y = (q - av) + (e[j] - bv);
      q = x;
      if (y != 0.0)
      {
        e[k++] = y;
      }
    }
    if (q != 0.0)
    {
      e[k++] = q;
    }
    m = k;
  }
  return m == 0 ? 0 : (e[m - 1] > 0.0 ? 1 : -1);
}

// Exact sign of D . ((a - O) x (b - O)) for the doubles O, D, a, b: each difference is
// split exactly into two doubles, each product exactly into two with fma, which gives
// 96 doubles whose exact sum is the determinant.
inline int ExactSideSign(const double* O, const double* D, const double* a, const double* b)
{
  double A[3][2], B[3][2];
  for (int k = 0; k < 3; ++k)
  {
    // two_diff: a - O = A0 + A1 exactly.
    A[k][0] = a[k] - O[k];
    const double x = A[k][0], bv = a[k] - x, av = x + bv;
    A[k][1] = (a[k] - av) + (bv - O[k]);
    const double y = b[k] - O[k], bw = b[k] - y, aw = y + bw;
    B[k][0] = y;
    B[k][1] = (b[k] - aw) + (bw - O[k]);
  }
  double terms[96];
  int n = 0;
  // Levi-Civita: D_i A_j B_k with sign of (i, j, k).
  static const int perm[6][4] = { { 0, 1, 2, 1 }, { 0, 2, 1, -1 }, { 1, 2, 0, 1 }, { 1, 0, 2, -1 },
    { 2, 0, 1, 1 }, { 2, 1, 0, -1 } };
  for (const auto& p : perm)
  {
    const double d = p[3] * D[p[0]];
    for (int u = 0; u < 2; ++u)
    {
      for (int v = 0; v < 2; ++v)
      {
        const double x = A[p[1]][u] * B[p[2]][v];
        const double xe = std::fma(A[p[1]][u], B[p[2]][v], -x);
        const double y0 = x * d, y1 = xe * d;
        terms[n++] = y0;
        terms[n++] = std::fma(x, d, -y0);
        terms[n++] = y1;
        terms[n++] = std::fma(xe, d, -y1);
      }
    }
  }
  return ExactSumSign(terms, n);
}
} // namespace detail

/**
 * D . ((a - O) x (b - O)) as computed for a -> b with a first. The magnitude is the
 * floating-point value; the sign is exact for the line O + t D of the given doubles
 * (exact arithmetic where the floating-point value is within its error bound of zero), so
 * that the signs along a ray are those of a real line and a walk never meets a tet that
 * the ray enters but cannot leave.
 */
inline double RawSide(const PluckerRay& r, const double* a, const double* b)
{
  const double ax = a[0] - r.O[0], ay = a[1] - r.O[1], az = a[2] - r.O[2];
  const double bx = b[0] - r.O[0], by = b[1] - r.O[1], bz = b[2] - r.O[2];
  const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
  const double v = r.D[0] * cx + r.D[1] * cy + r.D[2] * cz;
  const double perm = std::fabs(r.D[0]) * (std::fabs(ay * bz) + std::fabs(az * by)) +
    std::fabs(r.D[1]) * (std::fabs(az * bx) + std::fabs(ax * bz)) +
    std::fabs(r.D[2]) * (std::fabs(ax * by) + std::fabs(ay * bx));
  if (std::fabs(v) > 1e-14 * perm)
  {
    return v;
  }
  const int sign = detail::ExactSideSign(r.O, r.D, a, b);
  if (sign == 0)
  {
    return 0.0;
  }
  const double tiny = 1e-300;
  return (sign > 0 && v > 0.0) || (sign < 0 && v < 0.0) ? v : sign * tiny;
}

/// side(a -> b), exactly antisymmetric: evaluated with the smaller global id first.
inline double Side(const PluckerRay& r, int64_t ia, const double* a, int64_t ib, const double* b)
{
  return ia <= ib ? RawSide(r, a, b) : -RawSide(r, b, a);
}

/// How the line meets a triangle given its three oriented edge sides.
enum class Crossing
{
  None = 0, // misses (mixed signs) or lies in its plane (all zero)
  Leaving,  // all >= 0, one > 0: leaves the solid whose outward side the winding gives
  Entering  // all <= 0, one < 0
};

inline Crossing Classify(double e0, double e1, double e2)
{
  const double mn = std::min(e0, std::min(e1, e2));
  const double mx = std::max(e0, std::max(e1, e2));
  if (mn >= 0.0 && mx > 0.0)
  {
    return Crossing::Leaving;
  }
  if (mx <= 0.0 && mn < 0.0)
  {
    return Crossing::Entering;
  }
  return Crossing::None;
}

/**
 * Barycentric weights of the crossing point of triangle (a, b, c) from the
 * sides of its edges ab, bc, ca (all of one sign): w = (s_bc, s_ca, s_ab) / sum.
 */
inline void CrossingWeights(double sab, double sbc, double sca, double w[3])
{
  const double sum = sab + sbc + sca;
  w[0] = sbc / sum;
  w[1] = sca / sum;
  w[2] = sab / sum;
}

} // namespace tv

#endif
