// SPDX-License-Identifier: BSD-3-Clause
// vtkPreIntegrationTable and vtkPartialPreIntegrationTable against the exact integration
// (vtkTetraTransferFunction::IntegrateSegment, tv::Psi) at off-grid points.
#include "tvScenes.h"
#include "tvSegmentIntegration.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPreIntegrationTable.h"
#include "vtkTetraTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSMPTools.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

namespace
{
// The scenes' TF recipe (nodes at 0.15 .. 0.85 of the range, a spike of width 0.04) on [0, 1].
void RecipeTF(vtkTetraTransferFunction* tf, double unitDistance)
{
  vtkSmartPointer<vtkVolumeProperty> p = tv::MakeRecipeProperty(0.0, 1.0, unitDistance);
  const double range[2] = { 0.0, 1.0 };
  ASSERT_TRUE(tf->Build(p, range));
}

double MaxDiff(const double a[4], const double b[4])
{
  double m = 0.0;
  for (int c = 0; c < 4; ++c)
  {
    m = std::max(m, std::fabs(a[c] - b[c]));
  }
  return m;
}
}

TEST(PartialPreIntegration, PsiTableMatchesQuadratureOffGrid)
{
  // Measured max abs error of the 512^2 table (bilinear in gamma) by the largest depth
  // sampled: 1.3e-6 (D <= 1), 5.5e-6 (<= 10), 4.9e-5 (<= 50), 1.3e-4 (<= 100), 1.1e-2
  // (<= 1000). The error grows where one depth is tiny and the other huge: psi ~
  // sqrt(pi / (2 D_b)) ~ sqrt(1 - gamma_b) has a square-root edge at gamma_b = 1 that
  // the last texel cannot follow. Bounds: twice the measured figures.
  const double Dmax[4] = { 1.0, 10.0, 100.0, 1000.0 };
  const double bound[4] = { 3e-6, 1.2e-5, 3e-4, 2.5e-2 };
  for (int r = 0; r < 4; ++r)
  {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int n = 0; n < 50000; ++n)
    {
      double Df = Dmax[r] * u(rng), Db = Dmax[r] * u(rng);
      if (n % 3 == 0)
      {
        Df = std::pow(Dmax[r] + 1.0, u(rng)) - 1.0; // log-spread: many small depths
      }
      if (n % 5 == 0)
      {
        Db = std::pow(Dmax[r] + 1.0, u(rng)) - 1.0;
      }
      worst =
        std::max(worst, std::fabs(vtkPartialPreIntegrationTable::Psi(Df, Db) - tv::Psi(Df, Db)));
    }
    std::cout << "psi table (" << vtkPartialPreIntegrationTable::Resolution
              << "^2), depths <= " << Dmax[r] << ": max abs error off grid " << worst << "\n";
    EXPECT_LT(worst, bound[r]) << Dmax[r];
    EXPECT_GT(worst, 0.0); // off-grid points really interpolate
  }
  std::cout << "psi table built in " << vtkPartialPreIntegrationTable::GetBuildSeconds() << " s\n";
  // On the grid the table holds tv::Psi to float rounding.
  const int r = vtkPartialPreIntegrationTable::Resolution;
  for (int i : { 0, 1, 17, r / 2, r - 2 })
  {
    const double g = static_cast<double>(i) / (r - 1);
    const double D = g / (1.0 - g);
    EXPECT_NEAR(vtkPartialPreIntegrationTable::Psi(D, D), tv::Psi(D, D), 1e-6) << i;
  }
  EXPECT_EQ(vtkPartialPreIntegrationTable::Psi(1e30, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(vtkPartialPreIntegrationTable::Psi(0.0, 0.0), 1.0);
}

TEST(PartialPreIntegration, SharedTableIsBuiltOnceAcrossThreads)
{
  std::vector<std::thread> threads;
  std::vector<const float*> seen(4, nullptr);
  for (int k = 0; k < 4; ++k)
  {
    threads.emplace_back([&seen, k] { seen[k] = vtkPartialPreIntegrationTable::GetSharedTable(); });
  }
  for (auto& t : threads)
  {
    t.join();
  }
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_EQ(seen[k], seen[0]);
  }
  EXPECT_NE(seen[0], nullptr);
}

TEST(PartialPreIntegration, SegmentsMatchExactIntegration)
{
  for (double unit : { 0.05, 0.5 })
  {
    vtkNew<vtkTetraTransferFunction> tf;
    RecipeTF(tf, unit);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int n = 0; n < 20000; ++n)
    {
      const double sf = 1.2 * u(rng) - 0.1, sb = 1.2 * u(rng) - 0.1, L = 0.4 * u(rng);
      double exact[4], partial[4];
      tf->IntegrateSegment(sf, sb, L, exact);
      vtkPartialPreIntegrationTable::IntegrateSegment(*tf, sf, sb, L, partial);
      worst = std::max(worst, MaxDiff(exact, partial));
    }
    std::cout << "partial pre-integration, unit distance " << unit << ": max abs RGBA error "
              << worst << "\n";
    // Alpha is exact (zeta in closed form); colour carries psi's table error per piece.
    // Depths here stay below 0.9 / 0.05 * 0.4 = 7.2: measured 8.2e-7 (unit 0.05) and
    // 3.5e-7 (unit 0.5). Bound 3e-6.
    EXPECT_LT(worst, 3e-6) << unit;
  }
}

TEST(PreIntegration, ChosenResolutionFollowsTheTransferFunction)
{
  vtkNew<vtkTetraTransferFunction> tf;
  RecipeTF(tf, 0.5);
  vtkNew<vtkPreIntegrationTable> table;
  const double range[2] = { 0.0, 1.0 };
  int ns, nl;
  table->ChooseResolution(tf, range, 0.1, ns, nl);
  EXPECT_EQ(ns, 201); // narrowest node gap 0.01 (colour 0.65 - opacity 0.64): two samples per gap
  EXPECT_EQ(nl, 16);  // optical depth 1.8 * 0.1 is small: the minimum
  table->ChooseResolution(tf, range, 10.0, ns, nl);
  EXPECT_GT(nl, 16);
  EXPECT_LE(static_cast<long long>(ns) * ns * nl, table->GetMaxEntries());
}

TEST(PreIntegration, TableMatchesExactIntegrationOffGrid)
{
  vtkNew<vtkTetraTransferFunction> tf;
  RecipeTF(tf, 0.5);
  vtkNew<vtkPreIntegrationTable> table;
  const double range[2] = { 0.0, 1.0 };
  const double lmax = 0.25;
  bool rebuilt = false;
  ASSERT_TRUE(table->Update(tf, range, lmax, &rebuilt));
  EXPECT_TRUE(rebuilt);
  const int ns = table->GetNumberOfScalarSamples(), nl = table->GetNumberOfLengthSamples();
  std::cout << "pre-integration table " << ns << "x" << ns << "x" << nl << " built in "
            << table->GetLastBuildSeconds() << " s\n";
  // On grid points the entries are the exact integral (float rounding).
  for (int i : { 0, 3, ns / 2, ns - 1 })
  {
    for (int j : { 0, 7, ns - 1 })
    {
      for (int k : { 1, nl / 2, nl - 1 })
      {
        double exact[4], tab[4];
        const double sf = static_cast<double>(i) / (ns - 1), sb = static_cast<double>(j) / (ns - 1);
        const double L = lmax * k / (nl - 1);
        tf->IntegrateSegment(sf, sb, L, exact);
        table->Lookup(sf, sb, L, tab);
        EXPECT_LT(MaxDiff(exact, tab), 1e-6) << i << " " << j << " " << k;
      }
    }
  }
  // Off the grid: trilinear interpolation error.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0, sum = 0.0;
  const int samples = 20000;
  for (int n = 0; n < samples; ++n)
  {
    const double sf = u(rng), sb = u(rng), L = lmax * u(rng);
    double exact[4], tab[4];
    tf->IntegrateSegment(sf, sb, L, exact);
    table->Lookup(sf, sb, L, tab);
    const double d = MaxDiff(exact, tab);
    worst = std::max(worst, d);
    sum += d;
  }
  std::cout << "pre-integration off grid: max abs " << worst << ", mean " << sum / samples << "\n";
  // Measured (201 x 201 x 16) max 0.0051, mean 1.6e-5: the worst are segments near the
  // opacity spike (width 0.04 = 8 scalar samples), where the table interpolates across a
  // kink of the integrand. Bounds 0.01 / 4e-5.
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(sum / samples, 4e-5);
  // Longer than the table: split into equal linear parts, composited (exact composition).
  double exact[4], tab[4];
  const double s0 = 10.0 / (ns - 1), s1 = 80.0 / (ns - 1);
  tf->IntegrateSegment(s0, s1, 2.0 * lmax, exact);
  table->Lookup(s0, s1, 2.0 * lmax, tab);
  EXPECT_LT(MaxDiff(exact, tab), 0.02);
}

TEST(PreIntegration, RebuildsOnlyWhenTheTransferFunctionChanges)
{
  vtkNew<vtkTetraTransferFunction> tf;
  vtkSmartPointer<vtkVolumeProperty> p = tv::MakeRecipeProperty(0.0, 1.0, 0.5);
  const double range[2] = { 0.0, 1.0 };
  ASSERT_TRUE(tf->Build(p, range));
  vtkNew<vtkPreIntegrationTable> table;
  bool rebuilt = false;
  ASSERT_TRUE(table->Update(tf, range, 0.2, &rebuilt));
  EXPECT_TRUE(rebuilt);
  ASSERT_TRUE(table->Update(tf, range, 0.2, &rebuilt));
  EXPECT_FALSE(rebuilt);
  EXPECT_EQ(table->GetNumberOfBuilds(), 1);
  double before[4], after[4];
  table->Lookup(0.3, 0.7, 0.1, before);
  p->GetScalarOpacity()->AddPoint(0.5, 0.8);
  ASSERT_TRUE(tf->Build(p, range));
  ASSERT_TRUE(table->Update(tf, range, 0.2, &rebuilt));
  EXPECT_TRUE(rebuilt);
  EXPECT_EQ(table->GetNumberOfBuilds(), 2);
  table->Lookup(0.3, 0.7, 0.1, after);
  EXPECT_GT(after[3], before[3] + 0.01);
  // Bad input is refused with an error, not a silent table.
  EXPECT_FALSE(table->Update(tf, range, 0.0));
}

// The seed's figure: a 128^3 table for a 32-segment TF took 1.3 s to rebuild.
TEST(PreIntegration, BuildTime128CubedFor32SegmentTF)
{
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  for (int i = 0; i <= 32; ++i)
  {
    const double s = i / 32.0;
    ctf->AddRGBPoint(s, 0.5 + 0.5 * std::sin(7.0 * s), 0.5 + 0.5 * std::cos(5.0 * s), s);
    pwf->AddPoint(s, (i % 4 == 1) ? 0.9 : 0.1 + 0.2 * s);
  }
  vtkNew<vtkTetraTransferFunction> tf;
  const double range[2] = { 0.0, 1.0 };
  ASSERT_TRUE(tf->Build(ctf, pwf, 0.1, range));
  ASSERT_EQ(tf->GetNumberOfNodes(), 33);
  vtkNew<vtkPreIntegrationTable> table;
  vtkSMPTools::SetBackend("STDThread"); // VTK's default backend is Sequential
  table->SetScalarResolution(128);
  table->SetLengthResolution(128);
  ASSERT_TRUE(table->Update(tf, range, 0.2));
  EXPECT_EQ(table->GetTable().size(), 128u * 128u * 128u * 4u);
  std::cout << "128^3 table, 32-segment TF: built in " << table->GetLastBuildSeconds() << " s with "
            << vtkSMPTools::GetEstimatedNumberOfThreads() << " threads\n";
  ::testing::Test::RecordProperty(
    "build_seconds_128", std::to_string(table->GetLastBuildSeconds()));
  double exact[4], tab[4];
  tf->IntegrateSegment(0.25, 0.75, 0.1, exact);
  table->Lookup(0.25, 0.75, 0.1, tab);
  EXPECT_LT(MaxDiff(exact, tab), 0.02);
}
