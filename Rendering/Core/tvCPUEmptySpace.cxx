// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCPUEmptySpace.cxx
 * @brief  Empty-space skipping of tv::CPURayCaster: the walk jumps the long runs of tets that
 *         the transfer function makes transparent (GL-free, private).
 *
 * The classical empty-space skipping of ray casters (Levoy, "Efficient ray tracing of volume
 * data", ACM TOG 9(3), 1990) in the form of a tet walk: a tet is transparent when the TF's
 * attenuation is zero over the range of its scalars (its vertices' range widened by a
 * relative 1e-5 for the rounding of interpolated scalars, or its cell scalar; a NaN makes it
 * transparent, as every segment through it has a NaN end), so every segment of it integrates
 * to nothing; with isosurfaces, that range must also hold no isovalue of a visible surface
 * (with the surfaces alone, only that counts). The connected runs of transparent tets (through
 * shared faces) of at least MinSkippedRun tets are skipped: their faces count as boundary faces for
 * the walk, which leaves the walked tets there and re-enters them through the next face of
 * VisibleTree (the walked tets' faces on the mesh boundary or on a skipped tet), exactly as it
 * re-enters a non-convex mesh. The segments skipped are those that integrate to zero, so the image
 * is the walk's without skipping (the tie rules at an edge may pick another of the tets that meet
 * there). Smaller runs are walked (a step and no integration: cheaper than a BVH query), and
 * so is everything when the runs skipped hold fewer than MinSkippedPerFace tets per face.
 */
#include "tvCPUWalk.h"

#include <algorithm>
#include <cmath>

namespace tv
{
namespace
{
constexpr vtkIdType MinSkippedRun = 64; // transparent tets in a run worth a BVH query
// Skipped tets per face of the visible boundary for skipping to pay (the faces' BVH costs
// about 50 bytes a face, and a ray's re-entry a query; on torus 5,218 tets would be skipped
// behind 26,138 faces, on bluntfin 97,046 behind 12,262).
constexpr vtkIdType MinSkippedPerFace = 2;

// Is the scalar range [lo, hi] of a tet empty under the TF and the isosurfaces (no volume
// to draw, or none drawn, and no visible isovalue in it)?
bool TransparentRange(const CPURayCaster::Impl& I, float lo, float hi)
{
  return (I.Iso.SurfacesOnly || I.TF.Transparent(lo, hi)) && !I.IsoVisibleIn(lo, hi);
}

// Is tet t transparent under the TF (every segment through it integrates to zero)?
bool TransparentTet(const CPURayCaster::Impl& I, vtkIdType t)
{
  if (!I.PointScalars)
  {
    // Cell scalars cross no isovalue inside a tet.
    return I.Iso.SurfacesOnly || I.TF.Transparent(I.S[t], I.S[t]);
  }
  float lo = HUGE_VALF, hi = -HUGE_VALF;
  for (int k = 0; k < 4; ++k)
  {
    const float s = I.S[I.Tets[t].V[k]];
    if (std::isnan(s))
    {
      return true;
    }
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  const float pad = 1e-5f * (std::fabs(lo) + std::fabs(hi)) + 1e-30f;
  return TransparentRange(I, lo - pad, hi + pad);
}

// Union-find root with path halving.
int32_t Root(std::vector<int32_t>& up, int32_t a)
{
  while (up[a] != a)
  {
    up[a] = up[up[a]];
    a = up[a];
  }
  return a;
}

// The skipped tets: runs of at least MinSkippedRun transparent tets. Returns their count.
vtkIdType MarkSkipped(const CPURayCaster::Impl& I, std::vector<uint64_t>& bits)
{
  const int32_t nt = static_cast<int32_t>(I.Tets.size());
  std::vector<int32_t> up(nt, -1); // -1: a visible tet
  for (int32_t t = 0; t < nt; ++t)
  {
    if (TransparentTet(I, t))
    {
      up[t] = t;
    }
  }
  for (int32_t t = 0; t < nt; ++t)
  {
    for (int k = 0; up[t] >= 0 && k < 4; ++k)
    {
      const int32_t n = CPURayCaster::Impl::NAny(I.Tets[t].N[k]);
      if (n >= 0 && up[n >> 2] >= 0)
      {
        const int32_t a = Root(up, t), b = Root(up, n >> 2);
        up[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  std::vector<int32_t> size(nt, 0);
  for (int32_t t = 0; t < nt; ++t)
  {
    if (up[t] >= 0)
    {
      ++size[Root(up, t)];
    }
  }
  bits.assign((static_cast<size_t>(nt) + 63) / 64, 0);
  vtkIdType count = 0;
  for (int32_t t = 0; t < nt; ++t)
  {
    if (up[t] >= 0 && size[Root(up, t)] >= MinSkippedRun)
    {
      bits[t >> 6] |= uint64_t(1) << (t & 63);
      ++count;
    }
  }
  return count;
}
} // namespace

void CPURayCaster::Impl::BuildEmptySpace()
{
  this->SkipDirty = false;
  this->SkipActive = false;
  for (TetRecord& r : this->Tets)
  {
    for (int32_t& n : r.N)
    {
      n = NAny(n);
    }
  }
  this->VisibleTree = tv::BVH();
  this->SkippedTets = this->Overlaps || this->TF.S.empty() ? 0 : MarkSkipped(*this, this->Skipped);
  auto skipped = [this](int64_t t) { return (this->Skipped[t >> 6] >> (t & 63)) & 1u; };
  const int64_t nt = static_cast<int64_t>(this->Tets.size());
  std::vector<int64_t> faces; // of the walked tets, on the boundary or on a skipped tet
  for (int64_t t = 0; this->SkippedTets > 0 && t < nt; ++t)
  {
    for (int k = 0; !skipped(t) && k < 4; ++k)
    {
      const int32_t n = this->Tets[t].N[k];
      if (n < 0 || skipped(n >> 2))
      {
        faces.push_back(4 * t + k);
      }
    }
  }
  if (this->SkippedTets < MinSkippedPerFace * static_cast<vtkIdType>(faces.size()) ||
    this->SkippedTets == 0)
  {
    this->SkippedTets = 0;
    this->Skipped.clear();
    return;
  }
  for (const int64_t bf : faces)
  {
    int32_t& n = this->Tets[bf >> 2].N[bf & 3];
    n = n >= 0 ? NSkipped(n) : n;
  }
  this->BuildFaceTree(faces, this->VisibleTree);
  for (int64_t& item : this->VisibleTree.Items)
  {
    item = faces[item]; // the face itself: no list beside the tree
  }
  this->SkipActive = true;
}

vtkIdType CPURayCaster::GetSkippedTets() const
{
  return this->I->SkipActive ? this->I->SkippedTets : 0;
}
} // namespace tv
