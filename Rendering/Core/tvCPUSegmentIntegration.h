// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCPUSegmentIntegration.h
 * @brief  Float integration of one ray segment for the CPU ray caster (GL-free, private).
 *
 * The transfer function of vtkTetraTransferFunction copied to float, with the same
 * semantics (linear between nodes, clamped or zero beyond them, NaN transparent), and the
 * three integration modes of tvCPURayCaster.h:
 *
 * - Exact: the segment split at every node it crosses, each piece in closed form
 *   (tvSegmentIntegration.h) with psi by 4-point Gauss-Legendre on [0, 1] where the piece's
 *   optical depth is <= 2 (error bound 5.6e-10 D^8 <= 1.5e-7), a second-order series below
 *   1e-3, tv::Psi (double, adaptive) beyond 2. 1 - psi is summed from 1 - exp (a degree-7
 *   Taylor polynomial where the exponent is <= 0.25, expm1 beyond) so that thin pieces keep
 *   their relative precision.
 * - PartialPreIntegrated: the same split, psi from vtkPartialPreIntegrationTable's shared table
 *   (bilinear, as vtkPartialPreIntegrationTable::Psi).
 * - Constant: colour and attenuation averaged at the segment's ends, no split
 *   (vtkTetraTransferFunction::IntegrateSegmentConstant).
 *
 * Empty space: Transparent(lo, hi) is true only when the attenuation is zero over the whole
 * scalar range [lo, hi] (a 256-bin occupancy of the nodes' range built from
 * vtkTetraTransferFunction::MaxAttenuation, widened by a bin on each side, plus the clamped
 * ends), so a skipped segment never had anything to integrate.
 */
#ifndef tvCPUSegmentIntegration_h
#define tvCPUSegmentIntegration_h

#include "tvModes.h"
#include "tvSegmentIntegration.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkTetraTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <vector>

#if defined(__GNUC__)
#define TV_CPU_INLINE inline __attribute__((always_inline)) // the per-segment hot path
#else
#define TV_CPU_INLINE inline
#endif

namespace tv
{
namespace cpu
{
constexpr int OccupancyBins = 256;

struct TransferFunction
{
  std::vector<float> S, RGB, Tau;
  std::vector<float> Slope; // per interval i: d(r, g, b, tau) / ds (0 on a zero-width interval)
  bool ClampLow = true, ClampHigh = true;
  bool LowOpaque = false, HighOpaque = false;
  float BinScale = 0.0f;
  std::vector<int> Prefix; // OccupancyBins + 1 running counts of bins with attenuation > 0
  const float* PsiTable = nullptr;

  void Build(const vtkTetraTransferFunction& tf)
  {
    const int n = tf.GetNumberOfNodes();
    this->S.assign(tf.GetNodeScalars().begin(), tf.GetNodeScalars().end());
    this->RGB.assign(tf.GetNodeColors().begin(), tf.GetNodeColors().end());
    this->Tau.assign(tf.GetNodeAttenuations().begin(), tf.GetNodeAttenuations().end());
    this->ClampLow = tf.GetClampLow();
    this->ClampHigh = tf.GetClampHigh();
    this->Prefix.assign(OccupancyBins + 1, 0);
    this->Slope.clear();
    if (n == 0)
    {
      return;
    }
    this->LowOpaque = this->ClampLow && this->Tau[0] > 0.0f;
    this->HighOpaque = this->ClampHigh && this->Tau[n - 1] > 0.0f;
    const double lo = tf.GetNodeScalars().front(), hi = tf.GetNodeScalars().back();
    const double width = hi > lo ? (hi - lo) / OccupancyBins : 0.0;
    this->BinScale = width > 0.0 ? static_cast<float>(1.0 / width) : 0.0f;
    for (int b = 0; b < OccupancyBins; ++b)
    {
      const double a = lo + b * width, c = b + 1 == OccupancyBins ? hi : lo + (b + 1) * width;
      this->Prefix[b + 1] = this->Prefix[b] + (tf.MaxAttenuation(a, c) > 0.0 ? 1 : 0);
    }
    this->PsiTable = vtkPartialPreIntegrationTable::GetSharedTable();
    this->Slope.assign(4 * static_cast<size_t>(std::max(n - 1, 0)), 0.0f);
    for (int i = 0; i + 1 < n; ++i)
    {
      const double width = static_cast<double>(this->S[i + 1]) - this->S[i];
      for (int c = 0; c < 4; ++c)
      {
        const double a = c < 3 ? this->RGB[3 * i + c] : this->Tau[i];
        const double b = c < 3 ? this->RGB[3 * i + 3 + c] : this->Tau[i + 1];
        this->Slope[4 * i + c] = width > 0.0 ? static_cast<float>((b - a) / width) : 0.0f;
      }
    }
  }

  /// True when the attenuation is zero over the whole range [lo, hi] (or a scalar is NaN).
  bool Transparent(float lo, float hi) const
  {
    if (std::isnan(lo) || std::isnan(hi) || this->S.empty())
    {
      return true;
    }
    const float front = this->S.front(), back = this->S.back();
    if ((lo < front && this->LowOpaque) || (hi > back && this->HighOpaque))
    {
      return false;
    }
    if (hi < front || lo > back)
    {
      return true; // beyond the nodes: zero (the clamped cases returned above)
    }
    const int last = OccupancyBins - 1;
    const int b0 =
      std::max(static_cast<int>((std::max(lo, front) - front) * this->BinScale) - 1, 0);
    const int b1 =
      std::min(static_cast<int>((std::min(hi, back) - front) * this->BinScale) + 1, last);
    return this->Prefix[b1 + 1] - this->Prefix[b0] == 0;
  }

  int FindInterval(float s) const
  {
    return static_cast<int>(std::upper_bound(this->S.begin(), this->S.end(), s) - this->S.begin()) -
      1;
  }

  /// FindInterval(s), checking first the interval `hint` (the last segment's end along a ray).
  int FindInterval(float s, int hint) const
  {
    const int n = static_cast<int>(this->S.size());
    if (hint >= -1 && hint < n && (hint < 0 || this->S[hint] <= s) &&
      (hint + 1 >= n || s < this->S[hint + 1]))
    {
      return hint;
    }
    return this->FindInterval(s);
  }

  // Colour and attenuation at s on interval i (vtkTetraTransferFunction's semantics).
  void At(int i, float s, float rgb[3], float& tau) const
  {
    const int n = static_cast<int>(this->S.size());
    if (i < 0 || i >= n - 1)
    {
      const int k = i < 0 ? 0 : n - 1;
      const bool keep = i < 0 ? this->ClampLow : this->ClampHigh;
      const bool onNode = (i >= n - 1 && s == this->S[n - 1]);
      for (int c = 0; c < 3; ++c)
      {
        rgb[c] = this->RGB[3 * k + c];
      }
      tau = (keep || onNode) ? this->Tau[k] : 0.0f;
      return;
    }
    if (s == this->S[i + 1] && this->S[i + 1] > this->S[i])
    {
      this->AtNode(i + 1, rgb, tau); // the interval's end exactly (its start: d = 0 below)
      return;
    }
    const float d = s - this->S[i];
    const float* k = this->Slope.data() + 4 * i;
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] = this->RGB[3 * i + c] + d * k[c];
    }
    tau = this->Tau[i] + d * k[3];
  }

  /// At(i, S[node]) for node i or i + 1 of an interior interval i: the node's own values.
  void AtNode(int node, float rgb[3], float& tau) const
  {
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] = this->RGB[3 * node + c];
    }
    tau = this->Tau[node];
  }

  void Evaluate(float s, float rgb[3], float& tau) const
  {
    if (std::isnan(s) || this->S.empty())
    {
      rgb[0] = rgb[1] = rgb[2] = tau = 0.0f;
      return;
    }
    this->At(this->FindInterval(s), s, rgb, tau);
  }

  // psi from the table (bilinear in gamma = D / (1 + D)).
  float TablePsi(float Df, float Db) const
  {
    const int n = vtkPartialPreIntegrationTable::Resolution;
    const float x = Df / (1.0f + Df) * (n - 1), y = Db / (1.0f + Db) * (n - 1);
    const int i = std::min(static_cast<int>(x), n - 2), j = std::min(static_cast<int>(y), n - 2);
    const float wx = x - i, wy = y - j;
    const float* r0 = this->PsiTable + static_cast<size_t>(j) * n;
    const float* r1 = r0 + n;
    return (1 - wy) * ((1 - wx) * r0[i] + wx * r0[i + 1]) +
      wy * ((1 - wx) * r1[i] + wx * r1[i + 1]);
  }
};

/// 1 - exp(-x) for 0 <= x <= 0.25: Taylor to x^7 (relative error < x^7 / 40320 < 1.6e-9),
/// in place of expm1f where optical depths are small (most segments of most scenes). Estrin's
/// scheme: x (c0 + c1 x + ... + c6 x^6) in 4 dependent steps rather than Horner's 7.
inline float OneMinusExpSmall(float x)
{
  const float x2 = x * x, x4 = x2 * x2;
  const float p01 = 1.0f - x * (1.0f / 2), p23 = 1.0f / 6 - x * (1.0f / 24);
  const float p45 = 1.0f / 120 - x * (1.0f / 720);
  const float p = p01 + x2 * p23 + x4 * (p45 + x2 * (1.0f / 5040));
  return x * p;
}

constexpr float SmallDepth = 0.25f; // where OneMinusExpSmall replaces expm1f

/// 1 - exp(-x), x >= 0.
inline float OneMinusExp(float x)
{
  return x <= SmallDepth ? OneMinusExpSmall(x) : -std::expm1(-x);
}

/// 1 - psi(D_f, D_b) (D >= 0).
TV_CPU_INLINE float OneMinusPsi(float Df, float Db)
{
  const float q = Db - Df;
  const float m = std::max(Df, Db);
  if (m < 1e-3f)
  {
    const float m1 = Df / 2.0f + q / 6.0f;
    const float m2 = Df * Df / 3.0f + Df * q / 4.0f + q * q / 20.0f;
    return m1 - 0.5f * m2;
  }
  if (m <= 2.0f)
  {
    // 4-point Gauss-Legendre on [0, 1]: nodes (1 +- x) / 2, weights w / 2.
    static const float u[4] = { 0.0694318442029737f, 0.3300094782075719f, 0.6699905217924281f,
      0.9305681557970263f };
    static const float wt[4] = { 0.1739274225687269f, 0.3260725774312731f, 0.3260725774312731f,
      0.1739274225687269f };
    // The exponent Df u + q u^2 / 2 lies in [0, m] on [0, 1].
    float s = 0.0f;
    if (m <= SmallDepth)
    {
      for (int k = 0; k < 4; ++k)
      {
        s += wt[k] * OneMinusExpSmall(Df * u[k] + 0.5f * q * u[k] * u[k]);
      }
      return s;
    }
    for (int k = 0; k < 4; ++k)
    {
      s -= wt[k] * std::expm1(-(Df * u[k] + 0.5f * q * u[k] * u[k]));
    }
    return s;
  }
  return static_cast<float>(1.0 - tv::Psi(Df, Db));
}

/// One linear piece, premultiplied (front values first).
TV_CPU_INLINE void IntegratePiece(const TransferFunction& tf, bool table, const float cf[3],
  const float cb[3], float tauf, float taub, float length, float out[4])
{
  const float Df = std::max(tauf, 0.0f) * length;
  const float Db = std::max(taub, 0.0f) * length;
  const float x = 0.5f * (Df + Db);
  // 1 - zeta; below 1e-3 (most pieces of thin media) Taylor to x^4 (relative error < 1e-14).
  const float alpha =
    x < 1e-3f ? x * (1.0f - x * (0.5f - x * (1.0f / 6 - x * (1.0f / 24)))) : OneMinusExp(x);
  const float a = table ? 1.0f - tf.TablePsi(Df, Db) : OneMinusPsi(Df, Db);
  const float b = alpha - a; // psi - zeta
  for (int i = 0; i < 3; ++i)
  {
    out[i] = cf[i] * a + cb[i] * b;
  }
  out[3] = alpha;
}

inline void Composite(float acc[4], const float seg[4])
{
  const float t = 1.0f - acc[3];
  for (int i = 0; i < 4; ++i)
  {
    acc[i] += t * seg[i];
  }
}

/**
 * The segment sf -> sb of length L in mode (tv::CPURayCaster::Modes values: 1 Constant,
 * 3 PartialPreIntegrated, 4 Exact). False (out untouched) when it is transparent. hint: the
 * TF interval of sf if known (FindInterval's), updated to that of sb (-2: unknown).
 */
TV_CPU_INLINE bool IntegrateSegment(
  const TransferFunction& tf, int mode, float sf, float sb, float length, float out[4], int& hint)
{
  if (!(length > 0.0f) || tf.Transparent(std::min(sf, sb), std::max(sf, sb)))
  {
    return false;
  }
  if (mode == integration::Constant)
  {
    float cf[3], cb[3], tf0, tb0;
    tf.Evaluate(sf, cf, tf0);
    tf.Evaluate(sb, cb, tb0);
    const float tau = 0.5f * (std::max(tf0, 0.0f) + std::max(tb0, 0.0f));
    const float alpha = OneMinusExp(tau * length);
    for (int i = 0; i < 3; ++i)
    {
      out[i] = 0.5f * (cf[i] + cb[i]) * alpha;
    }
    out[3] = alpha;
    return true;
  }
  const bool table = mode == integration::PartialPreIntegrated;
  out[0] = out[1] = out[2] = out[3] = 0.0f;
  const int n = static_cast<int>(tf.S.size());
  const float ds = sb - sf;
  int i = tf.FindInterval(sf, hint);
  if (ds == 0.0f)
  {
    float c[3], tau;
    tf.At(i, sf, c, tau);
    IntegratePiece(tf, table, c, c, tau, tau, length, out);
    hint = i;
    return true;
  }
  const float perScalar = length / std::fabs(ds);
  const int dir = ds > 0 ? 1 : -1;
  if (dir < 0 && i >= 0 && tf.S[i] == sf)
  {
    --i;
  }
  float s0 = sf;
  for (int guard = 0; guard <= n + 1; ++guard)
  {
    // The piece's end: the interval's node in the walk's direction, or sb.
    const int node = dir > 0 ? i + 1 : i;
    const bool inside = node >= 0 && node < n;
    const float edge =
      !inside ? sb : (dir > 0 ? std::min(tf.S[node], sb) : std::max(tf.S[node], sb));
    const float pieceLength = std::fabs(edge - s0) * perScalar;
    if (pieceLength > 0.0f)
    {
      float cf[3], cb[3], t0, t1, piece[4];
      tf.At(i, s0, cf, t0);
      tf.At(i, edge, cb, t1);
      if (t0 > 0.0f || t1 > 0.0f)
      {
        IntegratePiece(tf, table, cf, cb, t0, t1, pieceLength, piece);
        Composite(out, piece);
      }
    }
    if (edge == sb)
    {
      break;
    }
    s0 = edge;
    i += dir;
  }
  hint = i;
  return true;
}

/// IntegrateSegment with no interval hint.
inline bool IntegrateSegment(
  const TransferFunction& tf, int mode, float sf, float sb, float length, float out[4])
{
  int hint = -2;
  return IntegrateSegment(tf, mode, sf, sb, length, out, hint);
}

/**
 * The segment integrated as IntegrateSegment and composited behind acc (premultiplied,
 * front to back). False (acc untouched) when the segment is transparent.
 */
TV_CPU_INLINE bool IntegrateAndComposite(
  const TransferFunction& tf, int mode, float sf, float sb, float length, float acc[4], int& hint)
{
  float piece[4];
  if (!IntegrateSegment(tf, mode, sf, sb, length, piece, hint))
  {
    return false;
  }
  Composite(acc, piece);
  return true;
}
} // namespace cpu
} // namespace tv

#endif
