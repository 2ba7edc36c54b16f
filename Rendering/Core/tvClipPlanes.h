// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvClipPlanes.h
 * @brief  GL-free kernel of the clipping planes (vtkAbstractMapper::SetClippingPlanes) on rays
 *         and tet segments (docs/design.md section 10).
 *
 * VTK's convention (vtkGPUVolumeRayCastMapper, VTK 9.2 vtkVolumeShaderComposer.h): a vtkPlane
 * with origin o and normal n keeps the points x with (x - o) . n >= 0; its normal points to
 * the kept side. With several planes the kept region is the intersection of their half-spaces,
 * a convex set, so a ray origin + t dir keeps one interval [t_in, t_out] of its parameter.
 * A plane is stored as the 4 coefficients (n, -n . o) of a(x) = n . x + d, kept where a >= 0,
 * in the frame the rays of a method are expressed in (Transform moves them from the world).
 * Along a ray a(t) = A + B t: B > 0 bounds the interval from below (t >= -A / B), B < 0 from
 * above, and a plane parallel to the ray (B = 0) keeps the whole ray when A >= 0, nothing
 * otherwise. A tet segment (t0, t1, s0, s1) is cut to its overlap with [t_in, t_out], the
 * scalar interpolated linearly (it is linear along the segment), so the cut is exact.
 */
#ifndef tvClipPlanes_h
#define tvClipPlanes_h

#include "vtkPlane.h"
#include "vtkPlaneCollection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tv
{
namespace clip
{
/// The most planes a method takes (vtkGPUVolumeRayCastMapper's limit, and VTK's for actors).
constexpr int MaxPlanes = 6;

/// Up to MaxPlanes half-spaces P[k][0..2] . x + P[k][3] >= 0.
struct Planes
{
  int Count = 0;
  double P[MaxPlanes][4] = {};

  bool Active() const { return this->Count > 0; }

  /// Add the plane through `origin` with normal `normal` (pointing to the kept side).
  bool Add(const double origin[3], const double normal[3])
  {
    if (this->Count >= MaxPlanes)
    {
      return false;
    }
    double* p = this->P[this->Count++];
    p[0] = normal[0];
    p[1] = normal[1];
    p[2] = normal[2];
    p[3] = -(normal[0] * origin[0] + normal[1] * origin[1] + normal[2] * origin[2]);
    return true;
  }
};

/**
 * The planes of a collection (null: none). False with `error` when it holds more than
 * MaxPlanes planes or a plane with a zero or non-finite normal or origin.
 */
inline bool FromCollection(vtkPlaneCollection* collection, Planes& planes, std::string& error)
{
  planes = Planes();
  error.clear();
  if (!collection)
  {
    return true;
  }
  const int n = collection->GetNumberOfItems();
  if (n > MaxPlanes)
  {
    error = std::to_string(n) + " clipping planes are unsupported (at most " +
      std::to_string(MaxPlanes) + ")";
    return false;
  }
  for (int k = 0; k < n; ++k)
  {
    vtkPlane* p = collection->GetItem(k);
    double o[3], nv[3];
    p->GetOrigin(o);
    p->GetNormal(nv);
    const double nn = nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2];
    if (!(nn > 0.0) || !std::isfinite(nn) || !std::isfinite(o[0] + o[1] + o[2]))
    {
      error = "clipping plane " + std::to_string(k) + " has a zero or non-finite normal or origin";
      planes = Planes();
      return false;
    }
    planes.Add(o, nv);
  }
  return true;
}

/**
 * The planes in another frame: m (row-major 4x4) maps that frame's points to the planes'
 * frame (x = m y), so the plane a(x) = p . (x, 1) is p m . (y, 1) there.
 */
inline Planes Transform(const Planes& in, const double m[16])
{
  Planes out;
  out.Count = in.Count;
  for (int k = 0; k < in.Count; ++k)
  {
    for (int j = 0; j < 4; ++j)
    {
      double s = 0.0;
      for (int i = 0; i < 4; ++i)
      {
        s += in.P[k][i] * m[4 * i + j];
      }
      out.P[k][j] = s;
    }
  }
  return out;
}

/// Whether point x is kept by every plane.
inline bool Keeps(const Planes& pl, const double x[3])
{
  for (int k = 0; k < pl.Count; ++k)
  {
    const double* p = pl.P[k];
    if (p[0] * x[0] + p[1] * x[1] + p[2] * x[2] + p[3] < 0.0)
    {
      return false;
    }
  }
  return true;
}

/**
 * Intersect [t0, t1] with the kept interval of the ray origin + t dir (dir need not be unit).
 * Returns false when nothing of it is kept (t1 <= t0 after the cut); [t0, t1] is unchanged
 * without planes.
 */
inline bool ClipRay(
  const Planes& pl, const double origin[3], const double dir[3], double& t0, double& t1)
{
  for (int k = 0; k < pl.Count; ++k)
  {
    const double* p = pl.P[k];
    const double a = p[0] * origin[0] + p[1] * origin[1] + p[2] * origin[2] + p[3];
    const double b = p[0] * dir[0] + p[1] * dir[1] + p[2] * dir[2];
    if (b > 0.0)
    {
      t0 = std::max(t0, -a / b);
    }
    else if (b < 0.0)
    {
      t1 = std::min(t1, -a / b);
    }
    else if (a < 0.0)
    {
      return false; // parallel to the plane, on its clipped side
    }
  }
  return t1 > t0;
}

/**
 * The range a ray walk covers under the planes: [tmin, tmax] becomes [tmin or t_in, t_out]
 * and keepFrom = t_in, the parameter before which its segments are cut. With startAtNear the
 * walk still starts at tmin (it then enters every layer of overlapping tets, and its
 * segments before t_in are cut); otherwise it starts at t_in. False when nothing is kept.
 */
inline bool WalkRange(const Planes& pl, const double origin[3], const double dir[3],
  bool startAtNear, double& tmin, double& tmax, double& keepFrom)
{
  keepFrom = tmin;
  if (!ClipRay(pl, origin, dir, keepFrom, tmax))
  {
    return false;
  }
  if (!startAtNear)
  {
    tmin = keepFrom;
  }
  return true;
}

/**
 * Cut the segment (t0, t1) with scalars (s0, s1) at its ends to its overlap with [tin, tout];
 * the scalars at the new ends are interpolated linearly. Returns false when nothing remains.
 */
template <class S>
inline bool CutSegment(double tin, double tout, double& t0, double& t1, S& s0, S& s1)
{
  const double a = std::max(t0, tin), b = std::min(t1, tout);
  if (!(b > a))
  {
    return false;
  }
  const double len = t1 - t0;
  if (len > 0.0 && (a > t0 || b < t1))
  {
    const S ds = s1 - s0;
    const S f = s0;
    s0 = f + static_cast<S>((a - t0) / len) * ds;
    s1 = f + static_cast<S>((b - t0) / len) * ds;
  }
  t0 = a;
  t1 = b;
  return true;
}
} // namespace clip
} // namespace tv

#endif
