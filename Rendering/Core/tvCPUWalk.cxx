// SPDX-License-Identifier: BSD-3-Clause
#include "tvCPUWalk.h"
#include "tvCPUSegmentBatch.h"

#include <algorithm>
#include <cmath>

namespace tv
{
namespace cpu
{
bool RayWalker::SetRay(
  const double origin[3], const double dir[3], double tmin, double tmax, double& zmin, double& zmax)
{
  const double DD = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];
  if (!(tmax > tmin) || !(DD > 0.0) || !std::isfinite(DD))
  {
    return false;
  }
  this->Len = std::sqrt(DD);
  // The frame's origin: the point of the line nearest the mesh centre.
  double rel[3];
  for (int k = 0; k < 3; ++k)
  {
    rel[k] = C.Center[k] - origin[k];
  }
  this->Tc = (rel[0] * dir[0] + rel[1] * dir[1] + rel[2] * dir[2]) / DD;
  double d[3], e1[3], e2[3];
  for (int k = 0; k < 3; ++k)
  {
    d[k] = dir[k] / this->Len;
    this->Od[k] = origin[k] + this->Tc * dir[k] - C.Center[k];
    this->O[k] = static_cast<float>(this->Od[k]);
    this->Od[k] = this->O[k];
  }
  // e1 perpendicular to d, e2 = d x e1 (so that e1 x e2 = d).
  const int a = std::fabs(d[0]) <= std::fabs(d[1]) && std::fabs(d[0]) <= std::fabs(d[2])
    ? 0
    : (std::fabs(d[1]) <= std::fabs(d[2]) ? 1 : 2);
  double ax[3] = { 0, 0, 0 };
  ax[a] = 1.0;
  e1[0] = ax[1] * d[2] - ax[2] * d[1];
  e1[1] = ax[2] * d[0] - ax[0] * d[2];
  e1[2] = ax[0] * d[1] - ax[1] * d[0];
  const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (double& x : e1)
  {
    x /= n1;
  }
  e2[0] = d[1] * e1[2] - d[2] * e1[1];
  e2[1] = d[2] * e1[0] - d[0] * e1[2];
  e2[2] = d[0] * e1[1] - d[1] * e1[0];
  for (int k = 0; k < 3; ++k)
  {
    this->E[0][k] = static_cast<float>(e1[k]);
    this->E[1][k] = static_cast<float>(e2[k]);
    this->E[2][k] = static_cast<float>(d[k]);
    this->Dd[k] = this->E[2][k];
  }
  this->SetVectors();
  zmin = (tmin - this->Tc) * this->Len;
  zmax = (tmax - this->Tc) * this->Len;
  return true;
}

bool RayWalker::Begin(const double origin[3], const double dir[3], double tmin, double tmax,
  float rgba[4], double& zmin, double& zmax, double& zkeep)
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0f;
  this->OpaqueHit = -1.0;
  double tkeep = tmin; // clipping planes: segments before tkeep are cut (tvClipPlanes.h)
  if (C.Clip.Active() && !tv::clip::WalkRange(C.Clip, origin, dir, C.Overlaps, tmin, tmax, tkeep))
  {
    return false; // nothing of the ray is kept
  }
  if (!this->SetRay(origin, dir, tmin, tmax, zmin, zmax))
  {
    return false;
  }
  zkeep = (tkeep - this->Tc) * this->Len;
  return true;
}

namespace
{
// The plain volume's walk of one ray (RayWalker::Trace's path for most frames): its segments
// batched (SegmentBatch), its walk a tv::walk::Walker that a pair of rays advances in turn.
struct PlainRay
{
  Float4 Acc;
  SegmentBatch Batch;
  tv::walk::Walker<RayWalker> Walk;

  PlainRay(RayWalker& w, int mode, float stop, double zmax)
    : Acc(Splat(0.0f))
    , Batch(w.C.TF, mode, stop, Acc)
    , Walk(w, w.Chain, zmax)
  {
  }

  auto Visit()
  {
    return [this](vtkIdType, double z0, double z1, float s0, float s1)
    { return this->Batch.Add(s0, s1, static_cast<float>(z1 - z0)); };
  }

  /// The last segments composited (none left when an opaque batch ended the walk) into rgba;
  /// the walk's result.
  bool Finish(float rgba[4])
  {
    this->Batch.Flush();
    for (int k = 0; k < 4; ++k)
    {
      rgba[k] = this->Acc[k];
    }
    return this->Walk.Result;
  }
};

float Stop(double termination)
{
  return static_cast<float>(std::min(termination, 2.0));
}
} // namespace

bool RayWalker::Plain(bool segments, double zmin, double zkeep) const
{
  return !segments && !C.Blending() && !C.Iso.Active() && !C.Shading() && !(zmin < zkeep);
}

void TracePair(RayWalker* w[2], const double* origin[2], const double* dir[2], const double tmax[2],
  int mode, double termination, bool emptySpaceSkipping, float* rgba[2], bool ok[2])
{
  double zmin[2], zmax[2], zkeep[2];
  bool live[2], plain = true;
  for (int k = 0; k < 2; ++k)
  {
    w[k]->Skip = emptySpaceSkipping && w[k]->C.RaysSkip(); // as TraceSkipping
    live[k] = w[k]->Begin(origin[k], dir[k], 0.0, tmax[k], rgba[k], zmin[k], zmax[k], zkeep[k]);
    plain = plain && (!live[k] || w[k]->Plain(false, zmin[k], zkeep[k]));
  }
  if (!plain)
  {
    for (int k = 0; k < 2; ++k)
    {
      ok[k] = w[k]->Trace(origin[k], dir[k], 0.0, tmax[k], mode, termination, nullptr, rgba[k]);
    }
  }
  else
  {
    const float stop = Stop(termination);
    PlainRay a(*w[0], mode, stop, zmax[0]), b(*w[1], mode, stop, zmax[1]);
    auto va = a.Visit();
    auto vb = b.Visit();
    bool ga = live[0] && a.Walk.Start(zmin[0]);
    bool gb = live[1] && b.Walk.Start(zmin[1]);
    // The two walks in turn while both go on: one step of each per turn.
    while (ga && gb)
    {
      ga = a.Walk.Advance(va);
      gb = b.Walk.Advance(vb);
    }
    while (ga)
    {
      ga = a.Walk.Advance(va);
    }
    while (gb)
    {
      gb = b.Walk.Advance(vb);
    }
    ok[0] = live[0] ? a.Finish(rgba[0]) : true;
    ok[1] = live[1] ? b.Finish(rgba[1]) : true;
  }
  for (int k = 0; k < 2; ++k)
  {
    w[k]->Skip = false;
  }
}

bool RayWalker::Trace(const double origin[3], const double dir[3], double tmin, double tmax,
  int mode, double termination, std::vector<CPURayCaster::Segment>* segs, float rgba[4])
{
  double zmin, zmax, zkeep;
  if (!this->Begin(origin, dir, tmin, tmax, rgba, zmin, zmax, zkeep))
  {
    return true;
  }
  const float stop = Stop(termination);
  const bool blending = C.Blending();
  const bool iso = !blending && C.Iso.Active(); // isosurfaces: composite only
  this->Acc = tv::blend::Accumulator();
  int hint = -2; // the TF interval of the last segment's end
  // The segment's integration and its compositing: the one call per segment of the volume.
  auto integrate = [&](double z0, double z1, float s0, float s1)
  {
    return cpu::IntegrateAndComposite(
             C.TF, mode, s0, s1, static_cast<float>(z1 - z0), rgba, hint) &&
      rgba[3] >= stop;
  };
  if (this->Plain(segs != nullptr, zmin, zkeep))
  {
    // The plain volume (most frames): no test of the features per segment, the colour in
    // registers until the ray ends. (`integrate` made generic over the accumulator and
    // called here, even forced inline, was about 5% slower on torus and combustion.) The
    // segments are integrated SegmentBatch::Batch at a time, after the walk has found them
    // (tvCPUSegmentBatch.h): a step's exit test and a segment's integration are each a long
    // chain of dependent operations, and apart the processor overlaps the next segments'
    // integrations, where interleaved it overlapped little of either (8% to 9% less time on
    // torus and combustion); the batch's pieces are integrated four at a time. The image is
    // the same: the same segments are composited in the same order up to the one that makes
    // the ray opaque; the walk may only have gone up to Batch - 1 segments further.
    PlainRay ray(*this, mode, stop, zmax);
    if (ray.Walk.Start(zmin))
    {
      auto visit = ray.Visit();
      while (ray.Walk.Advance(visit))
      {
      }
    }
    return ray.Finish(rgba);
  }
  const bool ok = tv::walk::Walk(*this, this->Chain, zmin, zmax,
    [&](vtkIdType cur, double z0, double z1, float s0, float s1)
    {
      if (z0 < zkeep && !tv::clip::CutSegment(zkeep, HUGE_VAL, z0, z1, s0, s1))
      {
        return false;
      }
      if (segs)
      {
        segs->push_back({ cur, this->Tc + z0 / this->Len, this->Tc + z1 / this->Len, s0, s1 });
      }
      if (blending)
      {
        // Another blend mode: every segment counts, no early termination.
        tv::blend::AccumulateSegment(*C.BlendTF, C.Blend, s0, s1, z1 - z0, this->Acc, this->Pieces);
        return false;
      }
      if (iso && tv::iso::CrossesAny(C.Iso, s0, s1))
      {
        const bool opaque = this->IntegrateWithSurfaces(cur, mode, s0, s1, z0, z1, rgba, hint);
        return (opaque && !segs) || rgba[3] >= stop;
      }
      if (iso && C.Iso.SurfacesOnly)
      {
        return false; // no surface here, and no volume to draw
      }
      if (C.Shading())
      {
        return this->ShadeAndComposite(cur, z0, z1, s0, s1, mode, rgba, hint) && rgba[3] >= stop;
      }
      return integrate(z0, z1, s0, s1);
    });
  if (blending)
  {
    double c[4];
    tv::blend::Resolve(*C.BlendTF, C.Blend, this->Acc, c);
    for (int k = 0; k < 4; ++k)
    {
      rgba[k] = static_cast<float>(c[k]);
    }
  }
  return ok;
}
} // namespace cpu
} // namespace tv
