// SPDX-License-Identifier: BSD-3-Clause
// The integration kernels (tvSegmentIntegration.h, vtkTetraTransferFunction::IntegrateSegment)
// against independent quadratures of their definitions.
#include "tvReferenceTestUtils.h"
#include "tvSegmentIntegration.h"
#include "vtkTetraTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace
{
using Fn = std::function<double(double)>;

// Adaptive Simpson on [a, b] to an absolute tolerance.
double Simpson(const Fn& f, double a, double b, double fa, double fm, double fb, double whole,
  double eps, int depth)
{
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth > 60 || std::fabs(left + right - whole) <= 15 * eps)
    return left + right + (left + right - whole) / 15;
  return Simpson(f, a, m, fa, flm, fm, left, 0.5 * eps, depth + 1) +
    Simpson(f, m, b, fm, frm, fb, right, 0.5 * eps, depth + 1);
}

double Adaptive(const Fn& f, double a, double b, double eps)
{
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  return Simpson(f, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), eps, 0);
}

// The emission-absorption integral of one piece with linear colour and attenuation, by
// composite Simpson on n panels with the exact optical depth.
void DirectPiece(
  const double cf[3], const double cb[3], double tf, double tb, double L, int n, double out[4])
{
  auto depth = [&](double t) { return tf * t + (tb - tf) * t * t / (2 * L); };
  for (int k = 0; k < 3; ++k)
  {
    auto g = [&](double t)
    {
      const double w = t / L;
      return (cf[k] + (cb[k] - cf[k]) * w) * (tf + (tb - tf) * w) * std::exp(-depth(t));
    };
    double s = g(0) + g(L);
    const double h = L / n;
    for (int i = 1; i < n; ++i)
      s += (i % 2 ? 4 : 2) * g(i * h);
    out[k] = s * h / 3;
  }
  out[3] = 1.0 - std::exp(-depth(L));
}

struct Functions
{
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity;
  double Unit = 0.5;

  // c and tau straight from VTK's functions (not from vtkTetraTransferFunction).
  void Eval(double s, double c[3], double& tau) const
  {
    this->Color->GetColor(s, c);
    tau = this->Opacity->GetValue(s) / this->Unit;
  }
  std::vector<double> Nodes() const
  {
    std::vector<double> n;
    double v[6];
    for (int i = 0; i < this->Color->GetSize(); ++i)
    {
      this->Color->GetNodeValue(i, v);
      n.push_back(v[0]);
    }
    for (int i = 0; i < this->Opacity->GetSize(); ++i)
    {
      this->Opacity->GetNodeValue(i, v);
      n.push_back(v[0]);
    }
    return n;
  }
};

// The scalar range of most of these tests' transfer functions.
const double UnitRange[2] = { 0.0, 1.0 };

// Each segment { s_f, s_b, l } of `cases` integrated by `tf` against the numeric integral of
// `f` along it (tvtest::Along, 2000 steps per piece between f's nodes): 1e-11 per channel.
template <size_t N>
void ExpectSegmentsMatchAlong(vtkTetraTransferFunction* tf, const Functions& f,
  const double (&cases)[N][3], const std::string& label)
{
  auto eval = [&](double s, double* c, double& tau) { f.Eval(s, c, tau); };
  for (auto& cs : cases)
  {
    double a[4], b[4];
    tf->IntegrateSegment(cs[0], cs[1], cs[2], a);
    tvtest::Along(cs[0], cs[1], cs[2], eval, f.Nodes(), 2000, b);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(a[k], b[k], 1e-11) << label << cs[0] << " -> " << cs[1] << " channel " << k;
  }
}

void MakeStructured(Functions& f)
{
  f.Color->AddRGBPoint(0.0, 0.1, 0.2, 0.9);
  f.Color->AddRGBPoint(0.3, 0.1, 0.8, 0.9);
  f.Color->AddRGBPoint(0.55, 1.0, 1.0, 0.2);
  f.Color->AddRGBPoint(1.0, 0.9, 0.1, 0.1);
  f.Opacity->AddPoint(0.1, 0.0);
  f.Opacity->AddPoint(0.35, 0.4);
  f.Opacity->AddPoint(0.5, 0.05);
  f.Opacity->AddPoint(0.6, 0.95);
  f.Opacity->AddPoint(0.62, 0.1);
  f.Opacity->AddPoint(0.9, 0.6);
}

// Functions made by MakeStructured.
struct StructuredFunctions : Functions
{
  StructuredFunctions() { MakeStructured(*this); }
};
} // namespace

TEST(SegmentIntegration, PsiMatchesAdaptiveQuadrature)
{
  const double D[] = { 0.0, 1e-8, 1e-3, 1.0, 10.0, 100.0, 1e4 };
  for (double df : D)
    for (double db : D)
    {
      auto f = [&](double u) { return std::exp(-(df * u + 0.5 * (db - df) * u * u)); };
      const double q = Adaptive(f, 0.0, 1.0, 1e-17);
      const double p = tv::Psi(df, db);
      EXPECT_LT(std::fabs(p - q) / q, 1e-9) << "Df " << df << " Db " << db;
    }
  // Exact values: psi(D, D) = (1 - exp(-D)) / D.
  for (double d : { 1e-3, 0.5, 3.0, 50.0 })
    EXPECT_NEAR(tv::Psi(d, d), -std::expm1(-d) / d, 1e-14 * tv::Psi(d, d));
}

TEST(SegmentIntegration, LinearPieceMatchesDirectQuadrature)
{
  const double cf[3] = { 0.9, 0.2, 0.4 }, cb[3] = { 0.1, 0.7, 0.4 };
  const double taus[] = { 0.0, 1e-6, 0.3, 2.0, 25.0, 150.0 };
  for (double tf : taus)
    for (double tb : taus)
      for (double L : { 1e-3, 0.2, 1.0 })
      {
        double a[4], b[4];
        tv::IntegrateLinearPiece(cf, cb, tf, tb, L, a);
        DirectPiece(cf, cb, tf, tb, L, 20000, b);
        for (int k = 0; k < 4; ++k)
          EXPECT_NEAR(a[k], b[k], 1e-10 * std::max(1.0, b[k]))
            << "tau " << tf << ".." << tb << " L " << L << " channel " << k;
      }
}

TEST(SegmentIntegration, ConstantPieceIsClosedForm)
{
  const double c[3] = { 0.3, 0.6, 0.9 };
  for (double tau : { 1e-9, 0.01, 1.0, 7.0, 300.0 })
    for (double L : { 1e-4, 0.5, 2.0 })
    {
      const double alpha = -std::expm1(-tau * L);
      double a[4], b[4];
      tv::IntegrateLinearPiece(c, c, tau, tau, L, a);
      tv::IntegrateConstantPiece(c, c, tau, tau, L, b);
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_NEAR(a[k], c[k] * alpha, 1e-14);
        EXPECT_NEAR(b[k], c[k] * alpha, 1e-15);
      }
      EXPECT_NEAR(a[3], alpha, 1e-14);
      EXPECT_NEAR(b[3], alpha, 1e-15);
    }
  double z[4];
  tv::IntegrateLinearPiece(c, c, 5.0, 5.0, 0.0, z);
  EXPECT_EQ(z[3], 0.0);
  // Compositing: acc over seg, premultiplied.
  double acc[4] = { 0.2, 0.1, 0.0, 0.5 };
  const double seg[4] = { 0.4, 0.4, 0.4, 0.8 };
  tv::CompositeFrontToBack(acc, seg);
  EXPECT_DOUBLE_EQ(acc[0], 0.4);
  EXPECT_DOUBLE_EQ(acc[3], 0.9);
}

TEST(SegmentIntegration, SegmentAcrossNodesMatchesFullIntegral)
{
  StructuredFunctions f;
  vtkNew<vtkTetraTransferFunction> tf;
  ASSERT_TRUE(tf->Build(f.Color, f.Opacity, f.Unit, UnitRange));
  EXPECT_TRUE(tf->GetPiecewiseLinear());
  // Upward and downward in s, across all nodes, within one interval, starting on a node.
  const double cases[][3] = { { 0.05, 0.95, 0.8 }, { 0.95, 0.05, 0.8 }, { 0.58, 0.64, 2.0 },
    { 0.64, 0.58, 2.0 }, { 0.3, 0.6, 0.4 }, { 0.6, 0.3, 0.4 }, { 0.4, 0.45, 0.1 },
    { 0.2, 0.8, 5.0 } };
  ExpectSegmentsMatchAlong(tf, f, cases, "");
}

TEST(SegmentIntegration, ClampingBeyondTheNodes)
{
  for (int clamp = 0; clamp < 2; ++clamp)
  {
    StructuredFunctions f;
    f.Opacity->RemovePoint(0.1);
    f.Opacity->AddPoint(0.1, 0.2); // a step at both ends when not clamping
    f.Opacity->SetClamping(clamp);
    vtkNew<vtkTetraTransferFunction> tf;
    const double range[2] = { -1.0, 2.0 };
    ASSERT_TRUE(tf->Build(f.Color, f.Opacity, f.Unit, range));
    // Segments that start or end outside the opacity nodes [0.1, 0.9].
    const double cases[][3] = { { -0.5, 0.5, 1.0 }, { 0.5, 1.5, 1.0 }, { 1.5, -0.5, 2.0 },
      { 1.2, 1.8, 1.0 }, { -0.8, 0.05, 1.0 } };
    ExpectSegmentsMatchAlong(tf, f, cases, "clamp " + std::to_string(clamp) + " ");
    double a[4];
    tf->IntegrateSegment(1.2, 1.8, 1.0, a);
    if (clamp)
      EXPECT_GT(a[3], 0.5); // the last opacity (0.6) continues
    else
      EXPECT_EQ(a[3], 0.0);
  }
}

TEST(SegmentIntegration, NaNScalarIsTransparent)
{
  StructuredFunctions f;
  vtkNew<vtkTetraTransferFunction> tf;
  ASSERT_TRUE(tf->Build(f.Color, f.Opacity, f.Unit, UnitRange));
  double a[4];
  tf->IntegrateSegment(std::nan(""), 0.5, 1.0, a);
  for (double v : a)
    EXPECT_EQ(v, 0.0);
  tf->IntegrateSegment(0.5, std::nan(""), 1.0, a);
  for (double v : a)
    EXPECT_EQ(v, 0.0);
  double c[3], tau;
  tf->Evaluate(std::nan(""), c, tau);
  EXPECT_EQ(tau, 0.0);
}

TEST(SegmentIntegration, NonLinearTransferFunctionIsSampled)
{
  Functions f;
  f.Color->AddRGBPoint(0.0, 0.0, 0.0, 1.0);
  f.Color->AddRGBPoint(1.0, 1.0, 0.0, 0.0);
  f.Opacity->AddPoint(0.0, 0.0, 0.3, 0.0); // midpoint 0.3: not linear between the nodes
  f.Opacity->AddPoint(1.0, 0.8);
  vtkNew<vtkTetraTransferFunction> tf;
  ASSERT_TRUE(tf->Build(f.Color, f.Opacity, f.Unit, UnitRange));
  EXPECT_FALSE(tf->GetPiecewiseLinear());
  ASSERT_EQ(tf->GetNumberOfNodes(), vtkTetraTransferFunction::FineSamples);
  const auto& S = tf->GetNodeScalars();
  EXPECT_DOUBLE_EQ(S.front(), 0.0);
  EXPECT_DOUBLE_EQ(S.back(), 1.0);
  // Exactly the piecewise-linear function through the samples...
  auto pl = [&](double s, double* c, double& tau)
  {
    const int n = vtkTetraTransferFunction::FineSamples;
    const double x = std::min(std::max(s, 0.0), 1.0) * (n - 1);
    const int i = std::min(static_cast<int>(x), n - 2);
    const double w = x - i;
    double c0[3], c1[3];
    f.Color->GetColor(S[i], c0);
    f.Color->GetColor(S[i + 1], c1);
    for (int k = 0; k < 3; ++k)
      c[k] = c0[k] * (1 - w) + c1[k] * w;
    tau = (f.Opacity->GetValue(S[i]) * (1 - w) + f.Opacity->GetValue(S[i + 1]) * w) / f.Unit;
  };
  // ...which is close to the true function.
  auto exact = [&](double s, double* c, double& tau) { f.Eval(s, c, tau); };
  for (auto& cs :
    { std::array<double, 3>{ 0.1, 0.9, 1.0 }, std::array<double, 3>{ 0.7, 0.2, 0.5 } })
  {
    double a[4], b[4], e[4];
    tf->IntegrateSegment(cs[0], cs[1], cs[2], a);
    tvtest::Along(cs[0], cs[1], cs[2], pl, S, 8, b);
    tvtest::Along(cs[0], cs[1], cs[2], exact, {}, 20000, e);
    for (int k = 0; k < 4; ++k)
    {
      EXPECT_NEAR(a[k], b[k], 1e-11);
      EXPECT_NEAR(a[k], e[k], 1e-5);
    }
  }
}
