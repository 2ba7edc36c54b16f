// SPDX-License-Identifier: BSD-3-Clause
// Soak (issue 8, item 5): many frames of one GPU mapper on a mid-size scene (grid32, 196,608
// tets, at 128x128) through tetra-bench's method table and classes (the same rendering code as
// the benchmark), on a cyclic schedule: a seeded pool of P random poses (every third one inside
// the mesh, the others outside looking at it) and of P/4 transfer-function states (the scene's
// own, then random edits of it: every opacity node rescaled, one colour node recoloured); frame k
// renders pose k mod P with TF state (k mod P) / 4, i.e. a TF edit every 4 frames. Asserted for
// every frame: the frame renders, the GL reports no error (glGetError on the window's context) and
// the image (read back every frame) has no NaN or Inf. Asserted over the run: the live resident set
// (/proc/self/statm after malloc_trim) after the last frame of each cycle exceeds its value
// after the last frame of the first cycle by at most TV_SOAK_RSS_MIB (default 2) MiB. The first
// cycle has rendered every pose and TF state, so every high-water mark of the schedule (the
// mappers' buffers follow what is in view) has been reached; the end of a later cycle is the
// same frame again. A leak of 100 KiB a frame fails it within the ctest run
// (TV_SOAK_LEAK_KB=100 injects one: rc-exact 201.1, 201.9, 202.7, 203.4 MiB, growth 2.34).
//
// Why llvmpipe runs without its rasterizer threads here (LP_NUM_THREADS=0 unless the caller
// sets it): with them, cp-exact's live set wandered (a 100-frame run: 292 to 392 MiB, up and
// down, not monotonic). A per-frame trace showed that malloc's in-use bytes follow the resident
// set exactly (RSS - in use stays at 139 MiB), that they move in steps of 12.6 to 13.7 MiB, and
// that they move with the pose held fixed: the same pose and TF rendered 40 times
// (TV_SOAK_POOL=1 LP_NUM_THREADS=2) gave 168.1, 180.6, 191.6, 204.2, 216.9 MiB in use, back and
// forth. So it is memory the threaded llvmpipe keeps alive between frames in amounts that
// depend on thread timing (presumably its binned scenes in flight), not a leak of the mapper
// and not fragmentation. With LP_NUM_THREADS=0 the same 60 random frames kept cp-exact at 224.5
// MiB (85.4 to 85.5 MiB in use). Measured with it (2 shared cores, llvmpipe, Xvfb), growth
// over the first cycle's end: ctest's 32 frames, cp-exact / rc-exact / auto /
// vtk-projected-tetra 0.00 / 0.00 / 0.00 / 0.02 MiB, 60 s for the four; cp-exact over 500
// frames (496, 62 cycles; TV_SOAK_FRAMES=500 TV_SOAK_TRACE=40 build/bin/TestSoak) 0.00 MiB
// (224.6 MiB at every cycle's end), rc-exact 0.00, auto 0.00, vtk-projected-tetra 0.08 MiB.
//
// TV_SOAK_FRAMES sets the frame count (default 4 cycles, 32 frames, in ctest; `./run soak` runs
// 500), TV_SOAK_POOL the cycle length P (default 8; 1 renders one pose over and over),
// TV_SOAK_TRACE how often the resident set and malloc's in-use bytes are printed (default at
// the end of each cycle). A method that is not in the method table (its mapper is not in this
// build) is skipped with the reason, and so is one that reports itself unsupported.
#include "tvBenchMethod.h"
#include "tvBenchReference.h"
#include "tvBenchRun.h"
#include "tvScenes.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTetraMesh.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <gtest/gtest.h>

#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace
{
constexpr int Size = 128;
constexpr int DefaultPool = 8; // poses per cycle
constexpr int TFEvery = 4;     // frames per TF state (a TF edit every 4 frames)

/// llvmpipe's rasterizer threads keep a varying number of ~13.7 MiB allocations alive after a
/// frame (see the header): the soak runs llvmpipe without them, unless LP_NUM_THREADS is set.
const bool SynchronousLlvmpipe = setenv("LP_NUM_THREADS", "0", 0) == 0;

/// The resident set after glibc has returned its free heap pages (malloc_trim): memory that
/// is still allocated, not what the allocator keeps for reuse after a large temporary.
double LiveResidentBytes()
{
  malloc_trim(0);
  return tv::ResidentBytes();
}

double EnvNumber(const char* name, double fallback)
{
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : fallback;
}

void Normalize(double v[3])
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; ++i)
  {
    v[i] = n > 0 ? v[i] / n : (i == 2 ? 1.0 : 0.0);
  }
}

/// A random camera: inside the mesh's bounding box (shrunk by 10% on each side; grid32 fills
/// its box, so the eye is inside the mesh) looking anywhere, or outside looking at the mesh.
tv::CameraPose RandomPose(
  const tv::Scene& s, const double bounds[6], bool inside, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  tv::CameraPose p;
  double d[3] = { u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5 };
  Normalize(d);
  if (inside)
  {
    for (int i = 0; i < 3; ++i)
    {
      const double lo = bounds[2 * i], hi = bounds[2 * i + 1];
      p.Position[i] = lo + (0.1 + 0.8 * u(rng)) * (hi - lo);
      p.FocalPoint[i] = p.Position[i] + 0.5 * s.Radius * d[i];
    }
    p.Near = 1e-3 * s.Radius;
    p.Far = 4.0 * s.Radius;
  }
  else
  {
    const double dist = s.Distance * (0.8 + 0.8 * u(rng));
    for (int i = 0; i < 3; ++i)
    {
      p.Position[i] = s.Center[i] + dist * d[i];
      p.FocalPoint[i] = s.Center[i] + 0.1 * s.Radius * (u(rng) - 0.5);
    }
    p.Near = std::max(0.01 * s.Radius, dist - 1.5 * s.Radius);
    p.Far = dist + 1.5 * s.Radius;
  }
  // An up vector not parallel to the view direction.
  double up[3] = { u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5 };
  double view[3] = { p.FocalPoint[0] - p.Position[0], p.FocalPoint[1] - p.Position[1],
    p.FocalPoint[2] - p.Position[2] };
  Normalize(view);
  double c[3] = { view[1] * up[2] - view[2] * up[1], view[2] * up[0] - view[0] * up[2],
    view[0] * up[1] - view[1] * up[0] };
  if (std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) < 1e-3)
  {
    up[0] += 1.0;
  }
  Normalize(up);
  for (int i = 0; i < 3; ++i)
  {
    p.ViewUp[i] = up[i];
  }
  p.ViewAngle = 25.0 + 35.0 * u(rng);
  return p;
}

/// The scene's TF nodes as built, and random edits of them (opacities scaled by 0.3..2, one
/// colour node recoloured).
/// A pool of transfer-function states: state 0 is the scene's TF as built, each other one a
/// random edit of it (every opacity node rescaled by 0.3..2, one colour node recoloured).
/// Each state is a full set of node values, so applying state j always gives the same TF.
class TFPool
{
public:
  TFPool(vtkVolumeProperty* p, int states, std::mt19937& rng)
    : Opacity(p->GetScalarOpacity())
    , Color(p->GetRGBTransferFunction())
  {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::vector<double>> op0, col0;
    for (int i = 0; i < this->Opacity->GetSize(); ++i)
    {
      std::vector<double> n(4);
      this->Opacity->GetNodeValue(i, n.data());
      op0.push_back(n);
    }
    for (int i = 0; i < this->Color->GetSize(); ++i)
    {
      std::vector<double> n(6);
      this->Color->GetNodeValue(i, n.data());
      col0.push_back(n);
    }
    this->OpacityStates.push_back(op0);
    this->ColorStates.push_back(col0);
    for (int j = 1; j < states; ++j)
    {
      auto op = op0;
      for (auto& n : op)
      {
        n[1] = std::min(1.0, n[1] * (0.3 + 1.7 * u(rng)));
      }
      auto col = col0;
      if (!col.empty())
      {
        const size_t k = static_cast<size_t>(u(rng) * col.size()) % col.size();
        col[k][1] = u(rng);
        col[k][2] = u(rng);
        col[k][3] = u(rng);
      }
      this->OpacityStates.push_back(op);
      this->ColorStates.push_back(col);
    }
  }
  void Apply(int j)
  {
    for (size_t i = 0; i < this->OpacityStates[j].size(); ++i)
    {
      this->Opacity->SetNodeValue(static_cast<int>(i), this->OpacityStates[j][i].data());
    }
    for (size_t i = 0; i < this->ColorStates[j].size(); ++i)
    {
      this->Color->SetNodeValue(static_cast<int>(i), this->ColorStates[j][i].data());
    }
  }

private:
  vtkPiecewiseFunction* Opacity;
  vtkColorTransferFunction* Color;
  std::vector<std::vector<std::vector<double>>> OpacityStates, ColorStates;
};

// The GL errors pending on `gl`'s context, as " 0x...." codes ("" when none).
std::string GLErrorCodes(vtkOpenGLRenderWindow* gl)
{
  gl->MakeCurrent();
  std::string codes;
  for (int guard = 0; guard < 16; ++guard)
  {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR)
    {
      break;
    }
    char buf[16];
    std::snprintf(buf, sizeof(buf), " 0x%04x", e);
    codes += buf;
  }
  return codes;
}

// `pool` random poses (seeded; every third one inside the mesh, so inside and outside views
// both occur in every cycle).
void MakePoses(const tv::Scene& scene, const double bounds[6], int pool, std::mt19937& rng,
  std::vector<tv::CameraPose>& poses, std::vector<bool>& insidePose)
{
  for (int i = 0; i < pool; ++i)
  {
    const bool inside = pool > 1 && i % 3 == 1;
    insidePose.push_back(inside);
    poses.push_back(RandomPose(scene, bounds, inside, rng));
  }
}

long long CountNonFinite(const std::vector<float>& img)
{
  long long bad = 0;
  for (float v : img)
  {
    bad += std::isfinite(v) ? 0 : 1;
  }
  return bad;
}

// One trace line: the frame, its pose and TF state, the eye's distance, the memory.
void PrintTrace(const std::string& name, const tv::Scene& scene, const tv::CameraPose& pose, int k,
  int i, bool inside, bool edit, double live)
{
  const double dx = pose.Position[0] - scene.Center[0], dy = pose.Position[1] - scene.Center[1],
               dz = pose.Position[2] - scene.Center[2];
  const struct mallinfo2 mi = mallinfo2();
  std::printf("soak %s: frame %d (pose %d%s, TF %d%s, eye at %.2f radii), resident set %.1f "
              "MiB, malloc in use %.1f MiB (%.1f MiB of it mmapped)\n",
    name.c_str(), k + 1, i, inside ? ", inside" : "", i / TFEvery, edit ? " applied" : "",
    std::sqrt(dx * dx + dy * dy + dz * dz) / scene.Radius, live / 1048576.0,
    (mi.uordblks + mi.hblkhd) / 1048576.0, mi.hblkhd / 1048576.0);
}

// The largest growth of the cycles' end values over the first (bytes), and the values in
// MiB in `ends`.
double CycleGrowth(const std::vector<double>& cycleEnd, std::string& ends)
{
  double worst = 0.0;
  for (size_t c = 0; c < cycleEnd.size(); ++c)
  {
    worst = std::max(worst, cycleEnd[c] - cycleEnd[0]);
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%s%.1f", c ? " " : "", cycleEnd[c] / 1048576.0);
    ends += buf;
  }
  return worst;
}

class Soak : public testing::TestWithParam<std::string>
{
};

TEST_P(Soak, RandomCamerasAndTFEdits)
{
  const std::string name = GetParam();
  const tv::BenchMethodEntry* entry = tv::FindBenchMethod(name);
  if (!entry)
  {
    GTEST_SKIP() << name
                 << " is not in tetra-bench's method table: its mapper is not in this build";
  }
  // The schedule repeats with period `pool`: frame k renders pose k mod pool with TF state
  // (k mod pool) / TFEvery, so every cycle is the same sequence of frames.
  const int pool = std::max(1, static_cast<int>(EnvNumber("TV_SOAK_POOL", DefaultPool)));
  const int frames =
    std::max(2 * pool, static_cast<int>(EnvNumber("TV_SOAK_FRAMES", 4 * DefaultPool)));
  const int cycles = frames / pool;
  const double boundMiB = EnvNumber("TV_SOAK_RSS_MIB", 2.0);
  // The resident set is printed every TV_SOAK_TRACE frames (default: at the end of each cycle).
  const int trace = std::max(1, static_cast<int>(EnvNumber("TV_SOAK_TRACE", pool)));
  const char* lpThreads = std::getenv("LP_NUM_THREADS");
  std::printf("soak %s: %d frames, %d cycles of %d poses, LP_NUM_THREADS=%s%s\n", name.c_str(),
    frames, cycles, pool, lpThreads ? lpThreads : "(unset)",
    SynchronousLlvmpipe ? "" : " (could not be set)");

  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid32", scene, error)) << error;
  scene.Width = scene.Height = Size;
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(scene, mesh, error)) << error;
  double bounds[6];
  scene.Grid->GetBounds(bounds);

  vtkSmartPointer<vtkRenderWindow> window = tv::MakeBenchWindow(Size, Size, error);
  ASSERT_TRUE(window) << error;
  window->SetAlphaBitPlanes(1);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0, 0, 0);
  renderer->SetBackgroundAlpha(0.0);
  window->AddRenderer(renderer);
  window->Render();
  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
  ASSERT_NE(gl, nullptr);

  std::unique_ptr<tv::BenchMethod> method = entry->Make();
  tv::BenchContext ctx;
  ctx.Scene = &scene;
  ctx.Mesh = mesh;
  ctx.Window = window;
  ctx.Renderer = renderer;
  ctx.Width = ctx.Height = Size;
  std::string reason;
  if (!method->Supported(ctx, reason))
  {
    GTEST_SKIP() << name << " reports itself unsupported here: " << reason;
  }
  ASSERT_TRUE(method->Setup(ctx, error)) << name << ": " << error;

  auto glErrors = [gl]() { return GLErrorCodes(gl); };
  EXPECT_EQ(glErrors(), "") << "GL errors after setup";

  // The pools: `pool` random poses (seeded; every third one inside the mesh, so inside and
  // outside views both occur in every cycle) and the TF states of one cycle.
  std::mt19937 rng(20261212u);
  std::vector<tv::CameraPose> poses;
  std::vector<bool> insidePose;
  MakePoses(scene, bounds, pool, rng, poses, insidePose);
  const int tfStates = (pool + TFEvery - 1) / TFEvery;
  TFPool tf(scene.Property, tfStates, rng);
  // TV_SOAK_LEAK_KB: a deliberate leak of that many KiB a frame (written, so resident), to
  // show that the check catches one.
  const size_t leakBytes = static_cast<size_t>(1024.0 * EnvNumber("TV_SOAK_LEAK_KB", 0.0));
  std::vector<std::vector<char>> leaked;
  std::vector<float> img;
  std::vector<double> cycleEnd; // live resident set after the last frame of each cycle
  double rssPeak = 0.0;
  int insideFrames = 0, tfEdits = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < cycles * pool; ++k)
  {
    const int i = k % pool;
    const bool inside = insidePose[i];
    insideFrames += inside ? 1 : 0;
    const bool edit = i % TFEvery == 0 && (tfStates > 1 || k == 0);
    if (edit)
    {
      tf.Apply(i / TFEvery);
      tfEdits += k > 0 ? 1 : 0;
    }
    const tv::CameraPose& pose = poses[i];
    ASSERT_TRUE(method->RenderFrame(pose, error)) << name << " frame " << k << ": " << error;
    const std::string codes = glErrors();
    ASSERT_EQ(codes, "") << name << " frame " << k << (inside ? " (inside)" : " (outside)")
                         << ": GL errors";
    ASSERT_TRUE(method->ReadImage(img, error)) << name << " frame " << k << ": " << error;
    ASSERT_EQ(img.size(), 4u * Size * Size);
    ASSERT_EQ(CountNonFinite(img), 0)
      << name << " frame " << k << (inside ? " (inside)" : " (outside)")
      << ": NaN/Inf values in the image";
    if (leakBytes > 0)
    {
      leaked.emplace_back(leakBytes, static_cast<char>(k | 1));
    }
    const double live = LiveResidentBytes();
    rssPeak = std::max(rssPeak, live);
    if (i == pool - 1)
    {
      cycleEnd.push_back(live);
    }
    if ((k + 1) % trace == 0)
    {
      PrintTrace(name, scene, pose, k, i, inside, edit, live);
    }
  }
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  method->TearDown();
  // After the first cycle every pose and TF state has been rendered once, so every buffer and
  // driver high-water mark of the schedule has been reached; the end of each later cycle is
  // the same frame again and must not hold more memory than the end of the first.
  ASSERT_GE(cycleEnd.size(), 2u);
  std::string ends;
  const double growthMiB = CycleGrowth(cycleEnd, ends) / 1048576.0;
  std::printf("soak %s: %d frames (%d inside, %d TF edits) in %.1f s, %.1f ms/frame; live "
              "resident set at the end of each cycle: %s MiB (growth over the first %.2f MiB, "
              "bound %.1f; peak of the run %.1f MiB)\n",
    name.c_str(), cycles * pool, insideFrames, tfEdits, seconds, 1000.0 * seconds / (cycles * pool),
    ends.c_str(), growthMiB, boundMiB, rssPeak / 1048576.0);
  RecordProperty("rss_growth_mib", std::to_string(growthMiB));
  if (pool > 1)
  {
    EXPECT_GT(insideFrames, 0);
  }
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer holds freed memory in its quarantine (up to 256 MiB) to catch uses after
  // free, so the resident set grows by design; LeakSanitizer checks leaks in this build, at
  // exit. The frames' GL and NaN checks above still ran, under the sanitizer.
  std::printf(
    "soak %s: resident-set check not applied under AddressSanitizer (quarantine)\n", name.c_str());
#else
  EXPECT_LE(growthMiB, boundMiB) << name << ": the live resident set at the end of a cycle grew by "
                                 << growthMiB << " MiB over its value at the end of the first ("
                                 << ends << " MiB)";
#endif
}

// The GPU mappers (skipped until they are in the method table) and VTK's projected tetrahedra
// (so the soak itself is exercised in every build).
INSTANTIATE_TEST_SUITE_P(Methods, Soak,
  testing::Values("cp-exact", "rc-exact", "auto", "vtk-projected-tetra"),
  [](const testing::TestParamInfo<std::string>& info)
  {
    std::string n = info.param;
    for (auto& c : n)
    {
      c = (c == '-') ? '_' : c;
    }
    return n;
  });
} // namespace
