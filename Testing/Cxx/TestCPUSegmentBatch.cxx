// SPDX-License-Identifier: BSD-3-Clause
// The CPU ray caster's batched integration (tvCPUSegmentBatch.h), GL-free: a ray's segments
// integrated in batches, their pieces four at a time, give bit for bit the colour of
// IntegrateAndComposite segment by segment with the termination test after each; and the
// interval hint (one piece when both ends lie in the last segment's interval) never changes
// a segment's result. Random walks of scalars through the scene TFs and through a TF of
// coincident, clamped and zero-width nodes, optical depths from thin to opaque, in the three
// integration modes.
#include "tvCPUSegmentBatch.h"
#include "tvCPUTestUtils.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <cstring>
#include <random>

using namespace tvtest;

namespace
{
struct Seg
{
  float S0, S1, Length;
};

// A ray's segments: scalars that mostly continue from the last segment's end (point scalars
// along a walk), sometimes jump (a re-entry, cell scalars), sit exactly on a node, repeat, or
// are NaN; lengths from 1e-4 to 10 unit distances (optical depths across both thresholds of
// the exact quadrature, 0.25 and 2), and now and then zero.
std::vector<Seg> RandomRay(
  std::mt19937& rng, const std::vector<float>& nodes, double lo, double hi, double unit)
{
  std::uniform_real_distribution<double> S(lo, hi), E(-4.0, 1.0), P(0.0, 1.0);
  const int n = 1 + static_cast<int>(rng() % 60);
  std::vector<Seg> ray;
  float s = static_cast<float>(S(rng));
  for (int k = 0; k < n; ++k)
  {
    const double p = P(rng);
    float s0 = s;
    if (p < 0.05)
    {
      s0 = static_cast<float>(S(rng)); // a jump
    }
    float s1 = static_cast<float>(s0 + (hi - lo) * 0.05 * (P(rng) - 0.5));
    if (p > 0.9)
    {
      s1 = nodes[rng() % nodes.size()]; // on a node
    }
    else if (p > 0.85)
    {
      s1 = s0; // constant
    }
    float length = static_cast<float>(std::pow(10.0, E(rng)) * unit);
    if (p > 0.05 && p < 0.06)
    {
      length = 0.0f;
    }
    if (p > 0.06 && p < 0.065)
    {
      s1 = std::numeric_limits<float>::quiet_NaN();
    }
    ray.push_back({ s0, s1, length });
    s = std::isnan(s1) ? static_cast<float>(S(rng)) : s1;
  }
  return ray;
}

// The colour segment by segment (IntegrateAndComposite, the termination test after each
// segment that integrated something); hinted: with the last segment's interval, or none.
tv::cpu::Float4 OneByOne(const tv::cpu::TransferFunction& tf, int mode, float stop,
  const std::vector<Seg>& ray, bool hinted)
{
  tv::cpu::Float4 acc = tv::cpu::Splat(0.0f);
  int hint = -2;
  for (const Seg& g : ray)
  {
    if (!hinted)
    {
      hint = -2;
    }
    if (tv::cpu::IntegrateAndComposite(tf, mode, g.S0, g.S1, g.Length, acc, hint) && acc[3] >= stop)
    {
      break;
    }
  }
  return acc;
}

tv::cpu::Float4 Batched(
  const tv::cpu::TransferFunction& tf, int mode, float stop, const std::vector<Seg>& ray)
{
  tv::cpu::Float4 acc = tv::cpu::Splat(0.0f);
  tv::cpu::SegmentBatch batch(tf, mode, stop, acc);
  bool opaque = false;
  for (const Seg& g : ray)
  {
    if (batch.Add(g.S0, g.S1, g.Length))
    {
      opaque = true;
      break;
    }
  }
  if (!opaque)
  {
    batch.Flush();
  }
  return acc;
}

bool SameBits(tv::cpu::Float4 a, tv::cpu::Float4 b)
{
  return std::memcmp(&a, &b, sizeof(a)) == 0;
}

struct Case
{
  std::string Name;
  vtkSmartPointer<vtkTetraTransferFunction> TF;
  double Lo, Hi, Unit;
};

std::vector<Case> Cases()
{
  std::vector<Case> cases;
  for (const char* name : { "bluntfin", "torus", "combustion" })
  {
    SceneSetup st(name, 8);
    Case c;
    c.Name = name;
    c.TF = vtkSmartPointer<vtkTetraTransferFunction>::New();
    EXPECT_TRUE(c.TF->Build(st.Scene.Property, st.Mesh->GetScalarRange()));
    const double* r = st.Mesh->GetScalarRange();
    c.Lo = r[0] - 0.1 * (r[1] - r[0]);
    c.Hi = r[1] + 0.1 * (r[1] - r[0]);
    c.Unit = st.Scene.Property->GetScalarOpacityUnitDistance();
    cases.push_back(c);
  }
  // Coincident nodes (a step), a zero-opacity gap, clamping off at both ends.
  vtkNew<vtkVolumeProperty> prop;
  vtkNew<vtkPiecewiseFunction> op;
  vtkNew<vtkColorTransferFunction> ctf;
  op->AddPoint(0.0, 0.0);
  op->AddPoint(0.3, 0.8);
  op->AddPoint(0.3, 0.1);
  op->AddPoint(0.5, 0.0);
  op->AddPoint(0.6, 0.0);
  op->AddPoint(0.7, 1.0);
  op->AddPoint(1.0, 0.4);
  op->SetClamping(false);
  ctf->AddRGBPoint(0.0, 1.0, 0.0, 0.0);
  ctf->AddRGBPoint(0.5, 0.0, 1.0, 0.0);
  ctf->AddRGBPoint(1.0, 0.0, 0.0, 1.0);
  ctf->SetClamping(false);
  prop->SetScalarOpacity(op);
  prop->SetColor(ctf);
  prop->SetScalarOpacityUnitDistance(0.1);
  Case step;
  step.Name = "step";
  step.TF = vtkSmartPointer<vtkTetraTransferFunction>::New();
  const double range[2] = { 0.0, 1.0 };
  EXPECT_TRUE(step.TF->Build(prop, range));
  step.Lo = -0.2;
  step.Hi = 1.2;
  step.Unit = 0.1;
  cases.push_back(step);
  return cases;
}

// visit(case, tf) for each case's TF in the caster's float form.
template <class Visit>
void ForEachTF(Visit&& visit)
{
  for (const Case& c : Cases())
  {
    tv::cpu::TransferFunction tf;
    tf.Build(*c.TF);
    visit(c, tf);
  }
}
} // namespace

TEST(CPUSegmentBatch, BatchIsTheSegmentsOneByOne)
{
  std::mt19937 rng(11);
  int opaqueRays = 0, rays = 0;
  ForEachTF(
    [&](const Case& c, const tv::cpu::TransferFunction& tf)
    {
      for (const int mode : { 4, 3, 1 })
      {
        for (const float stop : { 0.99f, 0.5f, 2.0f })
        {
          for (int r = 0; r < 400; ++r)
          {
            const std::vector<Seg> ray = RandomRay(rng, tf.S, c.Lo, c.Hi, c.Unit);
            const tv::cpu::Float4 want = OneByOne(tf, mode, stop, ray, true);
            const tv::cpu::Float4 got = Batched(tf, mode, stop, ray);
            ASSERT_TRUE(SameBits(got, want))
              << c.Name << " mode " << mode << " stop " << stop << " ray " << r << ": (" << got[0]
              << ", " << got[1] << ", " << got[2] << ", " << got[3] << ") against (" << want[0]
              << ", " << want[1] << ", " << want[2] << ", " << want[3] << ")";
            opaqueRays += stop < 1.0f && want[3] >= stop ? 1 : 0;
            ++rays;
          }
        }
      }
    });
  EXPECT_GT(opaqueRays, rays / 20) << "some rays should end at the termination threshold";
  std::cout << rays << " rays, " << opaqueRays << " ended by termination\n";
}

// The exact mode's pieces by optical depth: IntegratePieces4 takes its vector path for some
// groups and OneMinusPsi for lanes beyond 0.25 and beyond 2; bit for bit IntegratePiece.
TEST(CPUSegmentBatch, PiecesFourAtATimeAreIntegratePiece)
{
  tv::cpu::TransferFunction tf;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> C(0.0f, 1.0f), E(-6.0f, 1.5f);
  int deep = 0, middle = 0, thin = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    tv::cpu::Float4 front[4], back[4], out[4];
    float length[4];
    // A quarter of the groups all thin (the vector path alone), the others mixed.
    const bool allThin = trial % 4 == 0;
    for (int k = 0; k < 4; ++k)
    {
      front[k] = tv::cpu::Float4{ C(rng), C(rng), C(rng), std::pow(10.0f, E(rng)) };
      back[k] = tv::cpu::Float4{ C(rng), C(rng), C(rng), k == 1 ? 0.0f : std::pow(10.0f, E(rng)) };
      length[k] = allThin ? 1e-3f : std::pow(10.0f, E(rng) / 2);
      const float m = std::max(front[k][3], back[k][3]) * length[k];
      deep += m > 2.0f ? 1 : 0;
      middle += m > 0.25f && m <= 2.0f ? 1 : 0;
      thin += m <= 0.25f ? 1 : 0;
    }
    const tv::cpu::Float4 tauF{ front[0][3], front[1][3], front[2][3], front[3][3] };
    const tv::cpu::Float4 tauB{ back[0][3], back[1][3], back[2][3], back[3][3] };
    const tv::cpu::Float4 len{ length[0], length[1], length[2], length[3] };
    tv::cpu::IntegratePieces4(tf, false, front, back, tauF, tauB, len, out);
    for (int k = 0; k < 4; ++k)
    {
      const tv::cpu::Float4 want = tv::cpu::IntegratePiece(tf, false, front[k], back[k], length[k]);
      ASSERT_TRUE(SameBits(out[k], want)) << "trial " << trial << " piece " << k;
    }
  }
  EXPECT_GT(deep, 1000);
  EXPECT_GT(middle, 1000);
  EXPECT_GT(thin, 1000);
}

TEST(CPUSegmentBatch, IntervalHintKeepsTheResult)
{
  std::mt19937 rng(5);
  int segments = 0, integrated = 0;
  ForEachTF(
    [&](const Case& c, const tv::cpu::TransferFunction& tf)
    {
      for (const int mode : { 4, 3 })
      {
        for (int r = 0; r < 1000; ++r)
        {
          int hint = -2;
          for (const Seg& g : RandomRay(rng, tf.S, c.Lo, c.Hi, c.Unit))
          {
            float hinted[4] = { 0, 0, 0, 0 }, plain[4] = { 0, 0, 0, 0 };
            int none = -2;
            const bool a = tv::cpu::IntegrateSegment(tf, mode, g.S0, g.S1, g.Length, hinted, hint);
            const bool b = tv::cpu::IntegrateSegment(tf, mode, g.S0, g.S1, g.Length, plain, none);
            ASSERT_EQ(a, b) << c.Name << " mode " << mode << " ray " << r;
            ASSERT_EQ(std::memcmp(hinted, plain, sizeof(plain)), 0)
              << c.Name << " mode " << mode << " ray " << r << " segment " << g.S0 << " -> " << g.S1
              << " length " << g.Length;
            if (!std::isnan(g.S0) && !std::isnan(g.S1) && g.Length > 0.0f)
            {
              ASSERT_EQ(hint, none) << "the next segment's hint";
            }
            ++segments;
            integrated += a ? 1 : 0;
          }
        }
      }
    });
  EXPECT_GT(integrated, segments / 4);
  std::cout << segments << " segments, " << integrated << " integrated something\n";
}
