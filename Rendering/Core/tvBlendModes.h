// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvBlendModes.h
 * @brief  GL-free kernels of the blend modes (vtkVolumeMapper::BlendModes) on tet segments.
 *
 * The meaning is that of vtkGPUVolumeRayCastMapper on image data (VTK 9.2,
 * vtkVolumeShaderComposer.h and vtkOpenGLVolumeOpacityTable.cxx), measured in
 * docs/design.md ("Blend modes"), with VTK's sums over samples replaced by the
 * integrals they approximate. With s the scalar along the ray, n(s) = (s - r0) /
 * (r1 - r0) the scalar normalised over the data's scalar range [r0, r1],
 * otf the scalar opacity, ctf the colour, u the scalar opacity unit distance and
 * L the length of the ray inside the volume:
 *
 * - Maximum:  s* = max s,  RGB = ctf(s*) otf(s*),  alpha = otf(s*)   (premultiplied);
 * - Minimum:  the same with s* = min s;
 * - Average:  g = clamp((1 / L) int otf(s) n(s) dt),  RGBA = (g, g, g, 1);
 * - Additive: g = clamp((1 / u) int otf(s) n(s) dt),  RGBA = (g, g, g, 1).
 *
 * A ray that meets no volume stays transparent. On a tet segment the scalar is
 * linear, so the maximum and minimum are at the segment's ends; between two
 * nodes of the transfer function otf is linear too, so the integrand is a
 * quadratic in t and each piece (tvTransferFunctionPieces.h) is integrated
 * exactly. attenuation tau = otf / u (vtkTetraTransferFunction), so the
 * accumulated integral is int tau n dt and otf = u tau.
 */
#ifndef tvBlendModes_h
#define tvBlendModes_h

#include "tvModes.h"
#include "tvTransferFunctionPieces.h"
#include "vtkTetraTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tv
{
namespace blend
{
// Mode (the values of vtkVolumeMapper::BlendModes that the tet methods implement) and
// NumberOfModes are in tvModes.h.

/// True for the modes of this header (VTK's isosurface and slice blends are not).
inline bool IsSupported(int mode)
{
  return mode >= Composite && mode < NumberOfModes;
}

/// Name of a mode, for messages and the benchmark ("composite", "maximum", ...).
inline const char* ModeName(int mode)
{
  static const char* names[NumberOfModes] = { "composite", "maximum", "minimum", "average",
    "additive" };
  return IsSupported(mode) ? names[mode] : "unknown";
}

/// What the final mapping needs beside the transfer function.
struct Params
{
  int Mode = Composite;
  double UnitDistance = 1.0;            // the property's scalar opacity unit distance
  double ScalarRange[2] = { 0.0, 1.0 }; // the data's scalar range (for n(s))
};

/// Per ray: the extremes, the integral of tau n and the length inside the volume.
struct Accumulator
{
  double SMax = -std::numeric_limits<double>::infinity();
  double SMin = std::numeric_limits<double>::infinity();
  double Integral = 0.0; // int tau(s) n(s) dt
  double Length = 0.0;
  bool Hit = false;
};

/// n(s): s normalised over the scalar range (0 for an empty range).
inline double Normalized(const Params& p, double s)
{
  const double w = p.ScalarRange[1] - p.ScalarRange[0];
  return w > 0.0 ? (s - p.ScalarRange[0]) / w : 0.0;
}

/// int_0^L f g dt for f and g linear on [0, L] (f0, g0 at the front): exact.
inline double LinearProductIntegral(double f0, double f1, double g0, double g1, double length)
{
  return length * (f0 * (2.0 * g0 + g1) + f1 * (g0 + 2.0 * g1)) / 6.0;
}

/**
 * int tau(s(t)) n(s(t)) dt over a segment of length L whose scalar goes linearly
 * from sf to sb, split at the transfer function's nodes (exact).
 */
inline double SegmentIntegral(const vtkTetraTransferFunction& tf, const Params& p, double sf,
  double sb, double length, std::vector<LinearPiece>& pieces)
{
  SplitAtNodes(tf, sf, sb, pieces);
  const double ds = sb - sf;
  double sum = 0.0;
  for (const LinearPiece& q : pieces)
  {
    const double n0 = Normalized(p, sf + q.U0 * ds), n1 = Normalized(p, sf + q.U1 * ds);
    sum += LinearProductIntegral(q.TF, q.TB, n0, n1, (q.U1 - q.U0) * length);
  }
  return sum;
}

/// Add one segment (sf -> sb over L) of a ray; NaN scalars and empty segments are skipped.
inline void AccumulateSegment(const vtkTetraTransferFunction& tf, const Params& p, double sf,
  double sb, double length, Accumulator& acc, std::vector<LinearPiece>& pieces)
{
  if (!(length > 0.0) || std::isnan(sf) || std::isnan(sb))
  {
    return;
  }
  acc.Hit = true;
  acc.SMax = std::max(acc.SMax, std::max(sf, sb));
  acc.SMin = std::min(acc.SMin, std::min(sf, sb));
  acc.Length += length;
  if (p.Mode == Average || p.Mode == Additive)
  {
    acc.Integral += SegmentIntegral(tf, p, sf, sb, length, pieces);
  }
}

inline double Clamp01(double x)
{
  return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
}

/// The pixel (premultiplied RGBA) of a ray from its accumulator (not for Composite).
inline void Resolve(
  const vtkTetraTransferFunction& tf, const Params& p, const Accumulator& acc, double rgba[4])
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  if (!acc.Hit)
  {
    return;
  }
  if (p.Mode == Maximum || p.Mode == Minimum)
  {
    const double s = p.Mode == Maximum ? acc.SMax : acc.SMin;
    double rgb[3], tau;
    tf.Evaluate(s, rgb, tau);
    const double a = Clamp01(tau * p.UnitDistance);
    for (int k = 0; k < 3; ++k)
    {
      rgba[k] = rgb[k] * a;
    }
    rgba[3] = a;
    return;
  }
  double g = 0.0;
  if (p.Mode == Average)
  {
    g = Clamp01(p.UnitDistance * acc.Integral / acc.Length);
  }
  else if (p.Mode == Additive)
  {
    g = Clamp01(acc.Integral);
  }
  else
  {
    return;
  }
  rgba[0] = rgba[1] = rgba[2] = g;
  rgba[3] = 1.0;
}
} // namespace blend
} // namespace tv

#endif
