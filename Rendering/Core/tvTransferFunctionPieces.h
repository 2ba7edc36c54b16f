// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvTransferFunctionPieces.h
 * @brief  split a ray segment (s_f -> s_b) at the transfer function's nodes
 *
 * Between two nodes colour and attenuation are linear in s, and s is linear
 * along the segment, so each piece is one closed-form integral
 * (tvSegmentIntegration.h). Pieces are given as fractions [u0, u1] of the
 * segment's length, so one split serves every length (the pre-integration
 * table's length axis) and every psi evaluator (exact or tabulated).
 */
#ifndef tvTransferFunctionPieces_h
#define tvTransferFunctionPieces_h

#include "vtkTetraTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tv
{
struct LinearPiece
{
  double U0, U1;       // fractions of the segment's length
  double CF[3], CB[3]; // colour at the piece's front and back
  double TF, TB;       // attenuation at the piece's front and back
};

/// Pieces of the segment s_f -> s_b in travel order (one piece when s_f == s_b).
inline void SplitAtNodes(
  const vtkTetraTransferFunction& tf, double sf, double sb, std::vector<LinearPiece>& out)
{
  out.clear();
  const std::vector<double>& S = tf.GetNodeScalars();
  if (S.empty() || std::isnan(sf) || std::isnan(sb))
  {
    return;
  }
  const double lo = std::min(sf, sb), hi = std::max(sf, sb);
  // Break points: the ends and the nodes strictly between them, in travel order.
  std::vector<double> cuts;
  cuts.push_back(sf);
  auto first = std::upper_bound(S.begin(), S.end(), lo);
  auto last = std::lower_bound(S.begin(), S.end(), hi);
  if (first >= last)
  {
    // no node strictly inside
  }
  else if (sf <= sb)
  {
    cuts.insert(cuts.end(), first, last);
  }
  else
  {
    cuts.insert(cuts.end(), std::make_reverse_iterator(last), std::make_reverse_iterator(first));
  }
  cuts.push_back(sb);
  const double ds = sb - sf;
  const double front = S.front(), back = S.back();
  for (size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    LinearPiece piece;
    const double a = cuts[p], b = cuts[p + 1];
    piece.U0 = ds != 0.0 ? (a - sf) / ds : 0.0;
    piece.U1 = ds != 0.0 ? (b - sf) / ds : 1.0;
    if (!(piece.U1 > piece.U0))
    {
      continue;
    }
    const double mid = 0.5 * (a + b);
    if (mid < front || mid > back || a == b)
    {
      // Outside the nodes the functions are constant (clamped or zero).
      tf.Evaluate(mid, piece.CF, piece.TF);
      std::copy(piece.CF, piece.CF + 3, piece.CB);
      piece.TB = piece.TF;
    }
    else
    {
      tf.Evaluate(a, piece.CF, piece.TF);
      tf.Evaluate(b, piece.CB, piece.TB);
    }
    out.push_back(piece);
  }
}
}

#endif
