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
#include <cstdint>

namespace tv
{

struct PluckerRay
{
  double O[3]; // a point of the line (the same for a whole ray)
  double D[3]; // its direction
};

/// D . ((a - O) x (b - O)) as computed for a -> b with a first.
inline double RawSide(const PluckerRay& r, const double* a, const double* b)
{
  const double ax = a[0] - r.O[0], ay = a[1] - r.O[1], az = a[2] - r.O[2];
  const double bx = b[0] - r.O[0], by = b[1] - r.O[1], bz = b[2] - r.O[2];
  return r.D[0] * (ay * bz - az * by) + r.D[1] * (az * bx - ax * bz) +
    r.D[2] * (ax * by - ay * bx);
}

/// side(a -> b), exactly antisymmetric: evaluated with the smaller global id first.
inline double Side(const PluckerRay& r, int64_t ia, const double* a, int64_t ib, const double* b)
{
  return ia <= ib ? RawSide(r, a, b) : -RawSide(r, b, a);
}

/// How the line meets a triangle given its three oriented edge sides.
enum class Crossing
{
  None = 0,  // misses (mixed signs) or lies in its plane (all zero)
  Leaving,   // all >= 0, one > 0: leaves the solid whose outward side the winding gives
  Entering   // all <= 0, one < 0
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
