// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvSegmentIntegration.h
 * @brief  GL-free kernels of the emission-absorption model for one ray segment.
 *
 * Along a segment of length L the colour c and the attenuation tau are linear
 * (the scalar is linear inside a tetrahedron and both transfer functions are
 * linear between their nodes). With T(t) = exp(-int_0^t tau) the transmittance
 * from the segment's front, integration by parts gives
 *
 *   C     = int_0^L c tau T dt = c_f (1 - psi) + c_b (psi - zeta)
 *   alpha = 1 - zeta,  zeta = T(L) = exp(-(tau_f + tau_b) L / 2)
 *   psi   = (1/L) int_0^L T dt
 *
 * which is Moreland & Angel's form ("A Fast High Accuracy Volume Renderer for
 * Unstructured Data", VolVis 2004); psi depends only on D_f = tau_f L and
 * D_b = tau_b L. Psi() evaluates it by composite 8-point Gauss-Legendre
 * quadrature on pieces whose optical depth grows by at most 1, so the relative
 * error is near double rounding, and stops once the transmittance is below
 * 1e-18. The same functions serve the reference renderer, the integration
 * tables and the GLSL mirror (shaders/tvIntegration.glsl).
 */
#ifndef tvSegmentIntegration_h
#define tvSegmentIntegration_h

#include <algorithm>
#include <cmath>

namespace tv
{

/// psi(D_f, D_b) = int_0^1 exp(-(D_f u + (D_b - D_f) u^2 / 2)) du, D >= 0.
inline double Psi(double Df, double Db)
{
  if (!(Df > 0.0))
  {
    Df = 0.0;
  }
  if (!(Db > 0.0))
  {
    Db = 0.0;
  }
  const double q = Db - Df; // phi'(u) = Df + q u, phi(u) = Df u + q u^2 / 2
  if (Df < 1e-6 && Db < 1e-6)
  {
    // exp(-phi) to second order: psi = 1 - int phi + int phi^2 / 2, error < 1e-18.
    const double m1 = Df / 2.0 + q / 6.0;
    const double m2 = Df * Df / 3.0 + Df * q / 4.0 + q * q / 20.0;
    return 1.0 - m1 + 0.5 * m2;
  }
  static const double x[8] = { -0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
    -0.1834346424956498, 0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
    0.9602898564975363 };
  static const double w[8] = { 0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
    0.3626837833783620, 0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
    0.1012285362903763 };
  double u = 0.0;
  double sum = 0.0;
  int pieces = 0;
  while (u < 1.0 && pieces < 100000)
  {
    const double p = std::max(Df + q * u, 0.0);
    const double qq = std::max(q, 0.0);
    // Largest h with h (p + qq h) <= 1: the optical depth grows by <= 1 on the piece.
    double h = 2.0 / (p + std::sqrt(p * p + 4.0 * qq) + 1e-300);
    h = std::min(h, 1.0 - u);
    const double phi0 = Df * u + 0.5 * q * u * u;
    if (phi0 > 42.0) // exp(-42) < 1e-18: the rest adds nothing.
    {
      break;
    }
    const double half = 0.5 * h;
    const double mid = u + half;
    double s = 0.0;
    for (int k = 0; k < 8; ++k)
    {
      const double uk = mid + half * x[k];
      s += w[k] * std::exp(-(Df * uk + 0.5 * q * uk * uk));
    }
    sum += half * s;
    u += h;
    ++pieces;
  }
  return sum;
}

/// Premultiplied colour and opacity of one linear piece (front values first).
inline void IntegrateLinearPiece(
  const double cf[3], const double cb[3], double tauf, double taub, double length, double out[4])
{
  if (!(length > 0.0))
  {
    out[0] = out[1] = out[2] = out[3] = 0.0;
    return;
  }
  const double Df = std::max(tauf, 0.0) * length;
  const double Db = std::max(taub, 0.0) * length;
  const double zeta = std::exp(-0.5 * (Df + Db));
  const double psi = Psi(Df, Db);
  const double a = 1.0 - psi;
  const double b = psi - zeta;
  for (int i = 0; i < 3; ++i)
  {
    out[i] = cf[i] * a + cb[i] * b;
  }
  out[3] = 1.0 - zeta;
}

/// Constant colour and attenuation over the piece (the averages of its ends).
inline void IntegrateConstantPiece(
  const double cf[3], const double cb[3], double tauf, double taub, double length, double out[4])
{
  const double tau = 0.5 * (std::max(tauf, 0.0) + std::max(taub, 0.0));
  const double alpha = length > 0.0 ? -std::expm1(-tau * length) : 0.0;
  for (int i = 0; i < 3; ++i)
  {
    out[i] = 0.5 * (cf[i] + cb[i]) * alpha;
  }
  out[3] = alpha;
}

/// acc = acc over seg, front to back, premultiplied: acc += (1 - acc.a) seg.
inline void CompositeFrontToBack(double acc[4], const double seg[4])
{
  const double t = 1.0 - acc[3];
  for (int i = 0; i < 4; ++i)
  {
    acc[i] += t * seg[i];
  }
}

} // namespace tv

#endif
