// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvScreenGeometry.h
 * @brief Plain view geometry shared by the visibility sorts and the order checker:
 *        a camera frame in world space, projection of points to the screen plane,
 *        rays through screen points, and convex polygon clipping in 2D.
 *
 * Screen coordinates are those of the plane at unit distance in front of the eye
 * (perspective: (x/z, y/z) in the eye frame) or the view plane itself (parallel:
 * (x, y)). Only the set of rays matters to a visibility order, so the camera's
 * roll and view angle play no part.
 */
#ifndef tvScreenGeometry_h
#define tvScreenGeometry_h

#include <algorithm>
#include <cmath>

namespace tv
{

struct ViewFrame
{
  double Eye[3] = { 0, 0, 0 };
  double Right[3] = { 1, 0, 0 };
  double Up[3] = { 0, 1, 0 };
  double Forward[3] = { 0, 0, -1 }; // direction of projection
  bool Parallel = false;

  /// A frame from an eye, a direction of projection and an up hint (any when null).
  void Set(const double eye[3], const double forward[3], const double* upHint, bool parallel)
  {
    this->Parallel = parallel;
    double f[3] = { forward[0], forward[1], forward[2] };
    Normalize(f);
    double h[3] = { 0, 1, 0 };
    if (upHint)
    {
      h[0] = upHint[0];
      h[1] = upHint[1];
      h[2] = upHint[2];
    }
    double r[3];
    Cross(f, h, r);
    if (!(Normalize(r) > 1e-6))
    {
      const double alt[3] = { std::fabs(f[0]) < 0.9 ? 1.0 : 0.0, std::fabs(f[0]) < 0.9 ? 0.0 : 1.0,
        0.0 };
      Cross(f, alt, r);
      Normalize(r);
    }
    double u[3];
    Cross(r, f, u);
    for (int i = 0; i < 3; ++i)
    {
      this->Eye[i] = eye[i];
      this->Forward[i] = f[i];
      this->Right[i] = r[i];
      this->Up[i] = u[i];
    }
  }

  static void Cross(const double a[3], const double b[3], double c[3])
  {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  }
  static double Normalize(double a[3])
  {
    const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (l > 0.0)
    {
      a[0] /= l;
      a[1] /= l;
      a[2] /= l;
    }
    return l;
  }

  /// Eye-frame coordinates of a world point (z along Forward).
  void ToView(const double x[3], double v[3]) const
  {
    const double d[3] = { x[0] - Eye[0], x[1] - Eye[1], x[2] - Eye[2] };
    v[0] = d[0] * Right[0] + d[1] * Right[1] + d[2] * Right[2];
    v[1] = d[0] * Up[0] + d[1] * Up[1] + d[2] * Up[2];
    v[2] = d[0] * Forward[0] + d[1] * Forward[1] + d[2] * Forward[2];
  }

  /// Screen point of a world point; false when (perspective) it is not in front of the eye.
  bool Project(const double x[3], double s[2], double minDepth) const
  {
    double v[3];
    this->ToView(x, v);
    if (this->Parallel)
    {
      s[0] = v[0];
      s[1] = v[1];
      return true;
    }
    if (!(v[2] > minDepth))
    {
      return false;
    }
    s[0] = v[0] / v[2];
    s[1] = v[1] / v[2];
    return true;
  }

  /// The ray through a screen point: origin o and direction d (world space).
  void Ray(const double s[2], double o[3], double d[3]) const
  {
    for (int i = 0; i < 3; ++i)
    {
      if (this->Parallel)
      {
        o[i] = Eye[i] + s[0] * Right[i] + s[1] * Up[i];
        d[i] = Forward[i];
      }
      else
      {
        o[i] = Eye[i];
        d[i] = Forward[i] + s[0] * Right[i] + s[1] * Up[i];
      }
    }
  }
};

/// Twice the signed area of the 2D polygon p (n points, x y interleaved).
inline double PolygonArea2(const double* p, int n)
{
  double a = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const int j = (i + 1) % n;
    a += p[2 * i] * p[2 * j + 1] - p[2 * j] * p[2 * i + 1];
  }
  return a;
}

/// Area centroid of a 2D polygon of (unsigned) double area a2 != 0.
inline void PolygonCentroid(const double* p, int n, double c[2])
{
  double a = 0.0, cx = 0.0, cy = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const int j = (i + 1) % n;
    const double w = p[2 * i] * p[2 * j + 1] - p[2 * j] * p[2 * i + 1];
    a += w;
    cx += (p[2 * i] + p[2 * j]) * w;
    cy += (p[2 * i + 1] + p[2 * j + 1]) * w;
  }
  if (a == 0.0)
  {
    c[0] = c[1] = 0.0;
    for (int i = 0; i < n; ++i)
    {
      c[0] += p[2 * i] / n;
      c[1] += p[2 * i + 1] / n;
    }
    return;
  }
  c[0] = cx / (3.0 * a);
  c[1] = cy / (3.0 * a);
}

/// Make a 2D polygon counter-clockwise (in place).
inline void MakeCounterClockwise(double* p, int n)
{
  if (PolygonArea2(p, n) < 0.0)
  {
    for (int i = 0, j = n - 1; i < j; ++i, --j)
    {
      std::swap(p[2 * i], p[2 * j]);
      std::swap(p[2 * i + 1], p[2 * j + 1]);
    }
  }
}

/// Convex hull (counter-clockwise) of up to 8 2D points; returns its size (monotone chain).
inline int ConvexHull2D(const double* in, int n, double* out)
{
  n = std::max(0, std::min(n, 8));
  int idx[8];
  for (int i = 0; i < n; ++i)
  {
    idx[i] = i;
  }
  std::sort(idx, idx + n,
    [in](int a, int b)
    { return in[2 * a] < in[2 * b] || (in[2 * a] == in[2 * b] && in[2 * a + 1] < in[2 * b + 1]); });
  auto cross = [in](int o, int a, int b)
  {
    return (in[2 * a] - in[2 * o]) * (in[2 * b + 1] - in[2 * o + 1]) -
      (in[2 * a + 1] - in[2 * o + 1]) * (in[2 * b] - in[2 * o]);
  };
  int h[16];
  int k = 0;
  for (int i = 0; i < n; ++i)
  {
    while (k >= 2 && cross(h[k - 2], h[k - 1], idx[i]) <= 0.0)
    {
      --k;
    }
    h[k++] = idx[i];
  }
  for (int i = n - 2, t = k + 1; i >= 0; --i)
  {
    while (k >= t && cross(h[k - 2], h[k - 1], idx[i]) <= 0.0)
    {
      --k;
    }
    h[k++] = idx[i];
  }
  const int m = std::max(k - 1, 0);
  for (int i = 0; i < m; ++i)
  {
    out[2 * i] = in[2 * h[i]];
    out[2 * i + 1] = in[2 * h[i] + 1];
  }
  return m;
}

/**
 * Clip the convex polygon a (na points) by the counter-clockwise convex polygon b
 * (nb points), Sutherland-Hodgman; out needs room for na + nb points. Returns the
 * size of the intersection (0 when it is empty).
 */
inline int ClipConvex(const double* a, int na, const double* b, int nb, double* out)
{
  double buf[2][2 * 24];
  int n = std::min(na, 12);
  std::copy(a, a + 2 * n, buf[0]);
  int cur = 0;
  for (int e = 0; e < nb && n > 0; ++e)
  {
    const double* p = b + 2 * e;
    const double* q = b + 2 * ((e + 1) % nb);
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    const double* src = buf[cur];
    double* dst = buf[1 - cur];
    int m = 0;
    for (int i = 0; i < n && m < 22; ++i)
    {
      const double* s = src + 2 * i;
      const double* t = src + 2 * ((i + 1) % n);
      const double ds = ex * (s[1] - p[1]) - ey * (s[0] - p[0]);
      const double dt = ex * (t[1] - p[1]) - ey * (t[0] - p[0]);
      if (ds >= 0.0)
      {
        dst[2 * m] = s[0];
        dst[2 * m + 1] = s[1];
        ++m;
      }
      if ((ds >= 0.0) != (dt >= 0.0))
      {
        const double w = ds / (ds - dt);
        dst[2 * m] = s[0] + w * (t[0] - s[0]);
        dst[2 * m + 1] = s[1] + w * (t[1] - s[1]);
        ++m;
      }
    }
    n = m;
    cur = 1 - cur;
  }
  std::copy(buf[cur], buf[cur] + 2 * n, out);
  return n;
}

/// Parameter t where the ray o + t d meets the plane n.x = offset (NaN when parallel to it).
inline double RayPlane(const double o[3], const double d[3], const double n[3], double offset)
{
  const double nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
  if (nd == 0.0)
  {
    return std::nan("");
  }
  return (offset - (n[0] * o[0] + n[1] * o[1] + n[2] * o[2])) / nd;
}

} // namespace tv

#endif
