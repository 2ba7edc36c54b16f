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
 *   optical depth is <= 2 (error bound 5.6e-10 D^8 <= 1.5e-7), tv::Psi (double, adaptive)
 *   beyond 2. 1 - psi is summed from 1 - exp (a degree-7 Taylor polynomial where the exponent
 *   is <= 0.25, expm1 beyond) so that thin pieces keep their relative precision.
 * - PartialPreIntegrated: the same split, psi from vtkPartialPreIntegrationTable's shared table
 *   (bilinear, as vtkPartialPreIntegrationTable::Psi).
 * - Constant: colour and attenuation averaged at the segment's ends, no split
 *   (vtkTetraTransferFunction::IntegrateSegmentConstant).
 *
 * The TF is read through one record per interval (its values at the start, their slopes and
 * its end node's values, in a Float4 of colour and attenuation), so a lookup is one
 * multiply-add with no branch on the interval's kind. Each piece is composited behind the
 * ray's colour as it is integrated; a piece with zero attenuation at both ends is skipped, and
 * a segment that integrated nothing reports it (the walk's early termination needs no test).
 * The 4 Gauss-Legendre nodes are evaluated as one vector.
 *
 * Empty space: Transparent(lo, hi) is true only when the attenuation is zero over the whole
 * scalar range [lo, hi] (a 256-bin occupancy of the nodes' range built from
 * vtkTetraTransferFunction::MaxAttenuation, widened by a bin on each side, plus the clamped
 * ends), so a skipped segment never had anything to integrate (empty-space skipping, and the
 * Constant mode's test before it averages the ends).
 */
#ifndef tvCPUSegmentIntegration_h
#define tvCPUSegmentIntegration_h

#include "tvModes.h"
#include "tvSegmentIntegration.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkTetraTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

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

#if defined(__GNUC__)
/// Four floats as one vector (GCC's and Clang's vector extension: SSE on x86-64, NEON on ARM):
/// colour and attenuation, or the four nodes of a quadrature.
typedef float Float4 __attribute__((vector_size(16)));
#else
struct Float4
{
  float V[4];
  float& operator[](int i) { return this->V[i]; }
  float operator[](int i) const { return this->V[i]; }
};
inline Float4 operator+(Float4 a, Float4 b)
{
  return { { a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3] } };
}
inline Float4 operator-(Float4 a, Float4 b)
{
  return { { a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3] } };
}
inline Float4 operator*(Float4 a, Float4 b)
{
  return { { a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3] } };
}
inline Float4 operator+(Float4 a, float b)
{
  return a + Float4{ { b, b, b, b } };
}
inline Float4 operator-(Float4 a, float b)
{
  return a - Float4{ { b, b, b, b } };
}
inline Float4 operator*(Float4 a, float b)
{
  return a * Float4{ { b, b, b, b } };
}
inline Float4 operator+(float a, Float4 b)
{
  return Float4{ { a, a, a, a } } + b;
}
inline Float4 operator-(float a, Float4 b)
{
  return Float4{ { a, a, a, a } } - b;
}
inline Float4 operator*(float a, Float4 b)
{
  return Float4{ { a, a, a, a } } * b;
}
#endif

/// (a, a, a, a).
inline Float4 Splat(float a)
{
  return Float4{ a, a, a, a };
}

struct TransferFunction
{
  std::vector<float> S, RGB, Tau;
  /// Per interval i = -1 .. n - 1 (at i + 1; -1 and n - 1 the clamped or zero ends): the values
  /// (r, g, b, tau) at its start S0 and their slope, and the node values End where s == SEnd
  /// (its end node; NaN, never equal, on a zero-width interval and below the nodes). Its open
  /// range (OpenLo, OpenHi): S[i] to S[i + 1], infinite beyond the nodes, empty when the nodes
  /// coincide.
  struct Interval
  {
    Float4 Start, Slope, End;
    float S0, SEnd;
    float OpenLo, OpenHi;
  };
  std::vector<Interval> Intervals;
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
    this->Intervals.clear();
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
    this->BuildIntervals();
  }

  /// The interval records (At's semantics written out per interval: no branch per lookup).
  void BuildIntervals()
  {
    const int n = static_cast<int>(this->S.size());
    const float never = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    this->Intervals.assign(static_cast<size_t>(n) + 1, Interval());
    for (int i = -1; i < n; ++i)
    {
      Interval& r = this->Intervals[i + 1];
      r.OpenLo = i < 0 ? -inf : this->S[i];
      r.OpenHi = i + 1 < n ? this->S[i + 1] : inf;
    }
    auto node = [this](int k, bool keep)
    {
      return Float4{ this->RGB[3 * k], this->RGB[3 * k + 1], this->RGB[3 * k + 2],
        keep ? this->Tau[k] : 0.0f };
    };
    Interval& low = this->Intervals[0];
    low.Start = node(0, this->ClampLow);
    low.Slope = Splat(0.0f);
    low.End = low.Start;
    low.S0 = this->S[0];
    low.SEnd = never; // below the first node: s < S[0]
    for (int i = 0; i + 1 < n; ++i)
    {
      Interval& r = this->Intervals[i + 1];
      r.Start = node(i, true);
      r.End = node(i + 1, true);
      const double width = static_cast<double>(this->S[i + 1]) - this->S[i];
      for (int c = 0; c < 4; ++c)
      {
        r.Slope[c] = width > 0.0
          ? static_cast<float>((static_cast<double>(r.End[c]) - r.Start[c]) / width)
          : 0.0f;
      }
      r.S0 = this->S[i];
      r.SEnd = width > 0.0 ? this->S[i + 1] : never;
    }
    Interval& high = this->Intervals[n];
    high.Start = node(n - 1, this->ClampHigh);
    high.Slope = Splat(0.0f);
    high.End = node(n - 1, true); // on the last node its own values, clamped or not
    high.S0 = this->S[n - 1];
    high.SEnd = this->S[n - 1];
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

  /// Colour and attenuation (r, g, b, tau) at s on interval i (FindInterval's, -1 .. n - 1),
  /// vtkTetraTransferFunction's semantics: linear between nodes, a node's own values on it,
  /// clamped or zero beyond the nodes.
  Float4 At(int i, float s) const
  {
    const Interval& r = this->Intervals[i + 1];
    return s == r.SEnd ? r.End : r.Start + (s - r.S0) * r.Slope;
  }

  /// Colour and attenuation at s (zero for NaN or no nodes).
  Float4 Evaluate(float s) const
  {
    if (std::isnan(s) || this->S.empty())
    {
      return Splat(0.0f);
    }
    return this->At(this->FindInterval(s), s);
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
/// scheme: x (c0 + c1 x + ... + c6 x^6) in 4 dependent steps rather than Horner's 7. T is
/// float or a vector of floats (the 4 nodes of OneMinusPsi at once).
template <class T>
inline T OneMinusExpSmall(T x)
{
  const T x2 = x * x, x4 = x2 * x2;
  const T p01 = 1.0f - x * (1.0f / 2), p23 = 1.0f / 6 - x * (1.0f / 24);
  const T p45 = 1.0f / 120 - x * (1.0f / 720);
  const T p = p01 + x2 * p23 + x4 * (p45 + x2 * (1.0f / 5040));
  return x * p;
}

constexpr float SmallDepth = 0.25f; // where OneMinusExpSmall replaces expm1f

/// 1 - exp(-x), x >= 0.
inline float OneMinusExp(float x)
{
  return x <= SmallDepth ? OneMinusExpSmall(x) : -std::expm1(-x);
}

/// 4-point Gauss-Legendre on [0, 1]: nodes (1 +- x) / 2, weights w / 2 (OneMinusPsi's
/// quadrature, OneMinusPsi4's the same).
constexpr float GaussNodes[4] = { 0.0694318442029737f, 0.3300094782075719f, 0.6699905217924281f,
  0.9305681557970263f };
constexpr float GaussWeights[4] = { 0.1739274225687269f, 0.3260725774312731f, 0.3260725774312731f,
  0.1739274225687269f };

/// 1 - psi(D_f, D_b) (D >= 0).
TV_CPU_INLINE float OneMinusPsi(float Df, float Db)
{
  const float q = Db - Df;
  const float m = std::max(Df, Db);
  if (m <= 2.0f)
  {
    const float* u = GaussNodes;
    const float* wt = GaussWeights;
    // The exponent Df u + q u^2 / 2 lies in [0, m] on [0, 1].
    if (m <= SmallDepth)
    {
      // The four nodes in one vector.
      const Float4 uv = { u[0], u[1], u[2], u[3] }, wv = { wt[0], wt[1], wt[2], wt[3] };
      const Float4 x = Df * uv + (0.5f * q) * (uv * uv);
      const Float4 p = wv * OneMinusExpSmall(x);
      return (p[0] + p[3]) + (p[1] + p[2]);
    }
    float s = 0.0f;
    for (int k = 0; k < 4; ++k)
    {
      s -= wt[k] * std::expm1(-(Df * u[k] + 0.5f * q * u[k] * u[k]));
    }
    return s;
  }
  return static_cast<float>(1.0 - tv::Psi(Df, Db));
}

/// One linear piece, premultiplied: front and back (r, g, b, tau).
TV_CPU_INLINE Float4 IntegratePiece(
  const TransferFunction& tf, bool table, Float4 front, Float4 back, float length)
{
  const float Df = std::max(front[3], 0.0f) * length;
  const float Db = std::max(back[3], 0.0f) * length;
  const float x = 0.5f * (Df + Db);
  // 1 - zeta. Thin pieces take the same polynomial as the others (no branch on the depth's
  // size: a mispredicted branch costs more than the polynomial).
  const float alpha = OneMinusExp(x);
  const float a = table ? 1.0f - tf.TablePsi(Df, Db) : OneMinusPsi(Df, Db);
  const float b = alpha - a; // psi - zeta
  Float4 out = front * a + back * b;
  out[3] = alpha;
  return out;
}

/// Four floats from memory.
inline Float4 Load4(const float* p)
{
  Float4 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

/// std::max(x, 0.0f) lane by lane (x itself unless x < 0).
inline Float4 Max0(Float4 x)
{
#if defined(__GNUC__)
  typedef int Int4 __attribute__((vector_size(16)));
  return reinterpret_cast<Float4>(reinterpret_cast<Int4>(x) & ~(x < Splat(0.0f)));
#else
  for (int k = 0; k < 4; ++k)
  {
    x[k] = std::max(x[k], 0.0f);
  }
  return x;
#endif
}

/// Whether a lane of a or of b is > c (max(a, b) > c for numbers).
inline bool AnyAbove(Float4 a, Float4 b, float c)
{
#if defined(__SSE__)
  return _mm_movemask_ps(
           _mm_or_ps(_mm_cmpgt_ps(a, _mm_set1_ps(c)), _mm_cmpgt_ps(b, _mm_set1_ps(c)))) != 0;
#else
  bool any = false;
  for (int k = 0; k < 4; ++k)
  {
    any = any || a[k] > c || b[k] > c;
  }
  return any;
#endif
}

/// OneMinusPsi of four pieces at once (lane k: Df[k], Db[k]), bit for bit for numbers: where
/// every lane is in OneMinusPsi's vector case its operations transposed (one vector per
/// quadrature node, the same float operations per lane in the same order), else OneMinusPsi
/// lane by lane for the lanes beyond it.
TV_CPU_INLINE Float4 OneMinusPsi4(Float4 Df, Float4 Db)
{
  const float* u = GaussNodes;
  const float* wt = GaussWeights;
  const Float4 hq = 0.5f * (Db - Df);
  Float4 p[4];
  for (int k = 0; k < 4; ++k)
  {
    p[k] = wt[k] * OneMinusExpSmall(Df * u[k] + hq * (u[k] * u[k]));
  }
  Float4 r = (p[0] + p[3]) + (p[1] + p[2]);
  if (AnyAbove(Df, Db, SmallDepth))
  {
    for (int l = 0; l < 4; ++l)
    {
      if (std::max(Df[l], Db[l]) > SmallDepth)
      {
        r[l] = OneMinusPsi(Df[l], Db[l]);
      }
    }
  }
  return r;
}

/// IntegratePiece of four pieces at once, bit for bit for numbers: out[k] for front[k],
/// back[k] and length[k]; tauFront and tauBack hold the four fronts' and backs' attenuations
/// (lane 3 of front and back).
TV_CPU_INLINE void IntegratePieces4(const TransferFunction& tf, bool table, const Float4 front[4],
  const Float4 back[4], Float4 tauFront, Float4 tauBack, Float4 length, Float4 out[4])
{
  const Float4 Df = Max0(tauFront) * length;
  const Float4 Db = Max0(tauBack) * length;
  const Float4 x = 0.5f * (Df + Db);
  Float4 alpha = OneMinusExpSmall(x);
  if (AnyAbove(x, x, SmallDepth))
  {
    for (int k = 0; k < 4; ++k)
    {
      if (!(x[k] <= SmallDepth))
      {
        alpha[k] = OneMinusExp(x[k]);
      }
    }
  }
  Float4 a;
  if (table)
  {
    for (int k = 0; k < 4; ++k)
    {
      a[k] = 1.0f - tf.TablePsi(Df[k], Db[k]);
    }
  }
  else
  {
    a = OneMinusPsi4(Df, Db);
  }
  const Float4 b = alpha - a;
  for (int k = 0; k < 4; ++k)
  {
    out[k] = front[k] * a[k] + back[k] * b[k];
    out[k][3] = alpha[k];
  }
}

/// piece composited behind acc (premultiplied, front to back), lane by lane: acc is stored
/// and read back float by float.
TV_CPU_INLINE void Composite(float acc[4], Float4 piece)
{
  const float t = 1.0f - acc[3];
  for (int i = 0; i < 4; ++i)
  {
    acc[i] += t * piece[i];
  }
}

/// piece composited behind acc held as a vector (in registers along a ray's walk).
TV_CPU_INLINE void Composite(Float4& acc, Float4 piece)
{
  acc = acc + Splat(1.0f - acc[3]) * piece;
}

/// The same with the piece as four floats.
inline void Composite(float acc[4], const float piece[4])
{
  Composite(acc, Float4{ piece[0], piece[1], piece[2], piece[3] });
}

/**
 * The linear pieces of the segment sf -> sb of length L (sf != NaN, sb != NaN, L > 0): the
 * segment split at every TF node it crosses, visit(front, back, pieceLength) called for each
 * piece with attenuation at either end, in order along the ray (front and back: the TF's
 * (r, g, b, tau) at the piece's ends). False when no piece had any. hint as
 * IntegrateAndComposite's.
 */
template <class Visit>
TV_CPU_INLINE bool ForEachPiece(
  const TransferFunction& tf, float sf, float sb, float length, int& hint, Visit&& visit)
{
  const int n = static_cast<int>(tf.S.size());
  const float ds = sb - sf;
  if (hint >= -1 && hint < n)
  {
    // Both ends inside the open range of the last segment's interval (most segments): one
    // piece, At's values off the end node, the general path's arithmetic.
    const TransferFunction::Interval& r = tf.Intervals[hint + 1];
    if (r.OpenLo < std::min(sf, sb) && std::max(sf, sb) < r.OpenHi)
    {
      const Float4 f = r.Start + (sf - r.S0) * r.Slope;
      if (ds == 0.0f)
      {
        if (!(f[3] > 0.0f))
        {
          return false;
        }
        visit(f, f, length);
        return true;
      }
      const float pieceLength = std::fabs(ds) * (length / std::fabs(ds));
      const Float4 b = r.Start + (sb - r.S0) * r.Slope;
      if (pieceLength > 0.0f && (f[3] > 0.0f || b[3] > 0.0f))
      {
        visit(f, b, pieceLength);
        return true;
      }
      return false;
    }
  }
  int i = tf.FindInterval(sf, hint);
  if (ds == 0.0f)
  {
    const Float4 c = tf.At(i, sf);
    hint = i;
    if (!(c[3] > 0.0f))
    {
      return false;
    }
    visit(c, c, length);
    return true;
  }
  const float perScalar = length / std::fabs(ds);
  const int dir = ds > 0 ? 1 : -1;
  if (dir < 0 && i >= 0 && tf.S[i] == sf)
  {
    --i;
  }
  bool any = false;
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
      const Float4 f = tf.At(i, s0), b = tf.At(i, edge);
      if (f[3] > 0.0f || b[3] > 0.0f)
      {
        visit(f, b, pieceLength);
        any = true;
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
  return any;
}

/**
 * The segment sf -> sb of length L in mode (tv::CPURayCaster::Modes values: 1 Constant,
 * 3 PartialPreIntegrated, 4 Exact) composited behind acc (premultiplied, front to back; four
 * floats in memory, or a Float4), its pieces one by one. False (acc untouched) when nothing was
 * integrated: the attenuation is zero over the segment, or a scalar is NaN. hint: the TF
 * interval of sf if known (FindInterval's), updated to that of sb (-2: unknown).
 */
/// Whether the segment sf -> sb of length L may integrate anything: L > 0, no NaN scalar, a TF
/// with nodes (IntegrateAndComposite's first test, ForEachPiece's precondition).
inline bool Integrable(const TransferFunction& tf, float sf, float sb, float length)
{
  return length > 0.0f && !std::isnan(sf) && !std::isnan(sb) && !tf.S.empty();
}

template <class Acc>
TV_CPU_INLINE bool IntegrateAndComposite(
  const TransferFunction& tf, int mode, float sf, float sb, float length, Acc&& acc, int& hint)
{
  if (!Integrable(tf, sf, sb, length))
  {
    return false;
  }
  if (mode == integration::Constant)
  {
    if (tf.Transparent(std::min(sf, sb), std::max(sf, sb)))
    {
      return false;
    }
    const Float4 f = tf.Evaluate(sf), b = tf.Evaluate(sb);
    const float tau = 0.5f * (std::max(f[3], 0.0f) + std::max(b[3], 0.0f));
    const float alpha = OneMinusExp(tau * length);
    Float4 piece = (0.5f * alpha) * (f + b);
    piece[3] = alpha;
    Composite(acc, piece);
    return true;
  }
  const bool table = mode == integration::PartialPreIntegrated;
  return ForEachPiece(tf, sf, sb, length, hint,
    [&](Float4 f, Float4 b, float pieceLength)
    { Composite(acc, IntegratePiece(tf, table, f, b, pieceLength)); });
}

/// The segment integrated alone (IntegrateAndComposite behind nothing) into out; false (out
/// untouched) when nothing was integrated. hint as IntegrateAndComposite's.
TV_CPU_INLINE bool IntegrateSegment(
  const TransferFunction& tf, int mode, float sf, float sb, float length, float out[4], int& hint)
{
  float acc[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
  if (!IntegrateAndComposite(tf, mode, sf, sb, length, acc, hint))
  {
    return false;
  }
  std::copy(acc, acc + 4, out);
  return true;
}

/// IntegrateSegment with no interval hint.
inline bool IntegrateSegment(
  const TransferFunction& tf, int mode, float sf, float sb, float length, float out[4])
{
  int hint = -2;
  return IntegrateSegment(tf, mode, sf, sb, length, out, hint);
}
} // namespace cpu
} // namespace tv

#endif
