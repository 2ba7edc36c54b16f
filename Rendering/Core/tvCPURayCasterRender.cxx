// SPDX-License-Identifier: BSD-3-Clause
// tv::CPURayCaster::Render: tiles of pixels under vtkSMPTools, one ray per pixel.
#include "tvCPUWalk.h"

#if __has_include("vtkSMP.h")
#include "vtkSMP.h" // VTK_SMP_ENABLE_STDTHREAD (VTK >= 9.1)
#endif
#include "vtkSMPTools.h"
#include "vtkVersionMacros.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace tv
{
namespace
{
constexpr int Tile = 16;

// A point of normalized device coordinates (x, y, z) in world coordinates.
struct Unprojector
{
  const double* M; // row-major inverse composite projection

  void operator()(double x, double y, double z, double p[3]) const
  {
    double q[4];
    for (int r = 0; r < 4; ++r)
    {
      q[r] = M[4 * r] * x + M[4 * r + 1] * y + M[4 * r + 2] * z + M[4 * r + 3];
    }
    for (int k = 0; k < 3; ++k)
    {
      p[k] = q[k] / q[3];
    }
  }
};

// Pixel i's centre of an n-pixel row (or column) in normalized device coordinates.
double PixelNdc(int i, int n)
{
  return 2.0 * (i + 0.5) / n - 1.0;
}

// Does a pixel's near point lie in the mesh's box? Then rays may start inside the mesh.
bool NearPlaneMeetsMesh(const CPURayCaster::Impl& I, const Unprojector& unproject, int w, int h)
{
  const double pad = 1e-6 * I.Diag;
  // The pixels' near points lie in the quad of the corner pixels' ones (the unprojection maps
  // the pixel rectangle projectively, onto a convex quad): none is in the box when that quad's
  // bounds miss it, the usual view from outside, and no pixel need be unprojected.
  double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  for (int c = 0; c < 4; ++c)
  {
    const int i = (c & 1) ? w - 1 : 0, j = (c & 2) ? h - 1 : 0;
    double p[3];
    unproject(PixelNdc(i, w), PixelNdc(j, h), -1.0, p);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], p[k] - I.Center[k]);
      hi[k] = std::max(hi[k], p[k] - I.Center[k]);
    }
  }
  bool overlap = true;
  for (int k = 0; k < 3; ++k)
  {
    // NaN bounds (a degenerate camera) keep overlap true: every pixel is checked below.
    overlap = overlap && !(hi[k] < I.Bounds[2 * k] - pad || lo[k] > I.Bounds[2 * k + 1] + pad);
  }
  if (!overlap)
  {
    return false;
  }
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      double p[3];
      unproject(PixelNdc(i, w), PixelNdc(j, h), -1.0, p);
      bool in = true;
      for (int k = 0; k < 3; ++k)
      {
        const double x = p[k] - I.Center[k];
        in = in && x >= I.Bounds[2 * k] - pad && x <= I.Bounds[2 * k + 1] + pad;
      }
      if (in)
      {
        return true;
      }
    }
  }
  return false;
}

// Pixel (i, j)'s ray through the frame: origin p0, direction d, t over [0, tmax] (the
// window's depth ends it).
void PixelRay(const CPURayCaster::Frame& fr, const Unprojector& unproject, int i, int j,
  double p0[3], double d[3], double& tmax)
{
  const int w = fr.Width, h = fr.Height;
  const size_t pix = static_cast<size_t>(j) * w + i;
  const double x = PixelNdc(i, w), y = PixelNdc(j, h);
  double p1[3];
  unproject(x, y, -1.0, p0);
  unproject(x, y, 1.0, p1);
  for (int k = 0; k < 3; ++k)
  {
    d[k] = p1[k] - p0[k];
  }
  tmax = 1.0;
  if (fr.WindowDepth && fr.WindowDepth[pix] < 1.0f)
  {
    double q[3];
    unproject(x, y, 2.0 * fr.WindowDepth[pix] - 1.0, q);
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    tmax = ((q[0] - p0[0]) * d[0] + (q[1] - p0[1]) * d[1] + (q[2] - p0[2]) * d[2]) / dd;
  }
}

// A triangle the rays enter by (ScreenEntries::Entered), relative to the mesh's centre: around
// the central pixel's ray in the walker's frame of that ray, wound so that its three Plücker
// sides are negative (the walk's Entering). False for a degenerate camera.
bool EnteredTriangle(const CPURayCaster::Impl& I, const CPURayCaster::Frame& fr,
  const Unprojector& unproject, double tri[3][3])
{
  cpu::RayWalker probe(I);
  double p0[3], d[3], tmax, zmin, zmax;
  PixelRay(fr, unproject, fr.Width / 2, fr.Height / 2, p0, d, tmax);
  if (!probe.SetRay(p0, d, 0.0, 1.0, zmin, zmax))
  {
    return false;
  }
  // Clockwise in the frame's (x, y): x_a y_b - y_a x_b < 0 for each edge a -> b.
  const double r = 0.1 * I.Diag, c = 0.8660254037844386 * r;
  const double xy[3][2] = { { r, 0.0 }, { -0.5 * r, -c }, { -0.5 * r, c } };
  for (int k = 0; k < 3; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      tri[k][a] = probe.O[a] + xy[k][0] * probe.E[0][a] + xy[k][1] * probe.E[1][a];
    }
  }
  return true;
}

// Pixel (i, j)'s ray through the frame; false when its walk broke.
bool TracePixel(
  cpu::RayWalker& walker, const CPURayCaster::Frame& fr, const Unprojector& unproject, int i, int j)
{
  const size_t pix = static_cast<size_t>(j) * fr.Width + i;
  double p0[3], d[3], tmax;
  PixelRay(fr, unproject, i, j, p0, d, tmax);
  const bool ok = fr.EmptySpaceSkipping
    ? walker.TraceSkipping(p0, d, 0.0, tmax, fr.Mode, fr.Termination, fr.RGBA + 4 * pix)
    : walker.Trace(p0, d, 0.0, tmax, fr.Mode, fr.Termination, nullptr, fr.RGBA + 4 * pix);
  if (fr.SurfaceT)
  {
    fr.SurfaceT[pix] = static_cast<float>(walker.OpaqueHit);
  }
  return ok;
}

// Pixels (i[k], j[k]) traced by walkers w[k] as TracePixel traces each, their walks in turn
// (cpu::TracePair); the number of broken walks.
int TracePixelPair(cpu::RayWalker* w[2], const CPURayCaster::Frame& fr,
  const Unprojector& unproject, const int i[2], const int j[2])
{
  double p0[2][3], d[2][3], tmax[2];
  float* rgba[2];
  size_t pix[2];
  for (int k = 0; k < 2; ++k)
  {
    pix[k] = static_cast<size_t>(j[k]) * fr.Width + i[k];
    PixelRay(fr, unproject, i[k], j[k], p0[k], d[k], tmax[k]);
    rgba[k] = fr.RGBA + 4 * pix[k];
  }
  const double* origin[2] = { p0[0], p0[1] };
  const double* dir[2] = { d[0], d[1] };
  bool ok[2];
  cpu::TracePair(w, origin, dir, tmax, fr.Mode, fr.Termination, fr.EmptySpaceSkipping, rgba, ok);
  for (int k = 0; k < 2; ++k)
  {
    if (fr.SurfaceT)
    {
      fr.SurfaceT[pix[k]] = static_cast<float>(w[k]->OpaqueHit);
    }
  }
  return (ok[0] ? 0 : 1) + (ok[1] ? 0 : 1);
}

// Run work on `threads` threads (<= 0: all cores) of vtkSMPTools' threaded backend.
void RunThreaded(int threads, const std::function<void()>& work)
{
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 2, 0)
  std::string backend = vtkSMPTools::GetBackend();
#if defined(VTK_SMP_ENABLE_STDTHREAD) && VTK_SMP_ENABLE_STDTHREAD
  // A build whose default backend is Sequential (Debian's ParaView) would render on one core.
  if (backend == "Sequential" && !std::getenv("VTK_SMP_BACKEND_IN_USE"))
  {
    backend = "STDThread";
  }
#endif
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ std::max(threads, 0), backend, false }, work);
#else
  (void)threads;
  work();
#endif
}
} // namespace

vtkIdType CPURayCaster::Render(const Frame& fr)
{
  Impl& I = *this->I;
  const int w = fr.Width, h = fr.Height;
  if (w <= 0 || h <= 0 || !fr.RGBA || !fr.InverseComposite || I.Tets.empty())
  {
    if (w > 0 && h > 0 && fr.RGBA)
    {
      std::fill(fr.RGBA, fr.RGBA + 4 * static_cast<size_t>(w) * h, 0.0f); // nothing to draw
    }
    return 0;
  }
  const Unprojector unproject{ fr.InverseComposite };
  // Rays start inside the mesh at the near plane, or at a clipping plane.
  if (!I.HaveTetTree.load() && (I.Clip.Active() || NearPlaneMeetsMesh(I, unproject, w, h)))
  {
    this->PrepareInside();
  }
  if (I.SkipDirty)
  {
    I.BuildEmptySpace(); // once per transfer function and scalars
  }
  const int tx = (w + Tile - 1) / Tile, ty = (h + Tile - 1) / Tile;
  // The entry faces per tile (the set the rays' NextEntry searches).
  const bool skipping = fr.EmptySpaceSkipping && I.RaysSkip();
  const int32_t* tets = I.Tets.front().V;
  constexpr int stride = sizeof(TetRecord) / sizeof(int32_t);
  static_assert(sizeof(TetRecord) == stride * sizeof(int32_t), "TetRecord: int32 fields only");
  I.Screen.Active = false;
  double entered[3][3];
  I.Screen.Entered = EnteredTriangle(I, fr, unproject, entered) ? entered : nullptr;
  const bool screen = fr.ScreenEntries &&
    I.Screen.Build(fr.InverseComposite, w, h, Tile, I.P.data(),
      static_cast<int64_t>(I.P.size() / 3), I.Center, tets, stride,
      skipping ? I.VisibleTree.Items : I.Boundary);
  // A pixel with no entry candidate and no ray that may start inside the mesh (no tets' tree:
  // the near plane misses the mesh, no clipping plane) draws nothing in the composite blend
  // mode: its ray is not set up at all.
  const bool emptyIsClear = screen && !I.HaveTetTree.load() && !I.Blending();
  std::atomic<vtkIdType> broken{ 0 };
  // The plain volume's rays are traced two at a time, their walks in turn (cpu::TracePair).
  const bool pairs = fr.RayPairs && !I.Blending() && !I.Iso.Active() && !I.Shading();
  auto tiles = [&](vtkIdType t0, vtkIdType t1)
  {
    cpu::RayWalker first(I), second(I);
    cpu::RayWalker* walkers[2] = { &first, &second };
    std::vector<cpu::ScreenEntries::Candidate> cand;
    std::vector<int32_t> start;
    std::vector<std::pair<int32_t, cpu::ScreenEntries::Candidate>> scratch;
    vtkIdType localBroken = 0;
    for (vtkIdType t = t0; t < t1; ++t)
    {
      const int i0 = static_cast<int>(t % tx) * Tile, j0 = static_cast<int>(t / tx) * Tile;
      const int i1 = std::min(i0 + Tile, w), j1 = std::min(j0 + Tile, h);
      if (screen)
      {
        I.Screen.Gather(static_cast<int>(t), i0, j0, i1, j1, tets, stride, cand, start, scratch);
      }
      int pi[2], pj[2], pending = 0; // the pixels waiting for a pair
      for (int j = j0; j < j1; ++j)
      {
        for (int i = i0; i < i1; ++i)
        {
          cpu::RayWalker& walker = *walkers[pending];
          if (screen)
          {
            const int k = (j - j0) * (i1 - i0) + (i - i0);
            walker.Cand = cand.data() + start[k];
            walker.NCand = start[k + 1] - start[k];
            if (walker.NCand == 0 && emptyIsClear)
            {
              const size_t pix = static_cast<size_t>(j) * w + i;
              std::fill(fr.RGBA + 4 * pix, fr.RGBA + 4 * pix + 4, 0.0f);
              if (fr.SurfaceT)
              {
                fr.SurfaceT[pix] = -1.0f;
              }
              continue;
            }
          }
          if (!pairs)
          {
            localBroken += TracePixel(walker, fr, unproject, i, j) ? 0 : 1;
            continue;
          }
          pi[pending] = i;
          pj[pending] = j;
          if (++pending == 2)
          {
            localBroken += TracePixelPair(walkers, fr, unproject, pi, pj);
            pending = 0;
          }
        }
      }
      if (pending == 1)
      {
        localBroken += TracePixel(first, fr, unproject, pi[0], pj[0]) ? 0 : 1; // the tile's last
      }
    }
    broken += localBroken;
  };
  RunThreaded(
    fr.Threads, [&]() { vtkSMPTools::For(0, static_cast<vtkIdType>(tx) * ty, 1, tiles); });
  return broken;
}
} // namespace tv
