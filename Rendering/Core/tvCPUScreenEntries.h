// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCPUScreenEntries.h
 * @brief  The faces a frame's rays may enter the mesh by, found per pixel by projecting them
 *         onto the image (GL-free, private; tv::CPURayCaster's entry and re-entry).
 *
 * Each ray of the CPU ray caster starts, and re-enters a non-convex mesh, at the nearest face
 * of a set (the boundary faces, or with empty-space skipping the faces around the walked
 * tets) that it crosses. A BVH query per entry finds it; here the set is projected once per
 * frame instead, in the manner of a rasterizer:
 *
 * 1. Build (once per frame): every point projected to pixel coordinates (pixel i's centre at
 *    i); each face's bounds, grown by Margin pixels, binned into the image's tiles, but for
 *    the faces the rays can only leave by (back faces: their projection wound against the
 *    entered faces' by more than its rounding; the rays enter through a face from the side
 *    its winding faces, the same for every ray from one eye or along one direction). A camera
 *    with a point at or behind its eye plane (w <= 0), or bins beyond MaxEntries or
 *    MaxTileFaces (faces far larger than a tile), leave them inactive: the rays then query
 *    the BVH.
 * 2. Gather (per tile): for each pixel of the tile the faces of its tile's bin whose projected
 *    triangle, grown by Margin pixels, holds the pixel's centre: the pixel's candidates.
 *    They are sorted by their least depth (below), with their depth bounds.
 * 3. The walk tests only those candidates with its exact test in the ray's frame (the BVH
 *    leaf's test, tvCPUWalk.h): a face the exact test finds crossed holds the pixel's centre,
 *    up to the roundings of the two computations (well under Margin), so the candidates are a
 *    superset of the crossed faces and every entry is the one the BVH query finds. A query
 *    over the ray's [lo, hi] skips the candidates wholly before lo and stops at the first one
 *    wholly beyond hi, by depth.
 *
 * Depth: an affine function of the point, increasing away from the eye (clip w for a
 * perspective camera, clip z for a parallel one), so that along a ray it is affine in the ray
 * parameter and a face's crossing lies within its vertices' depths. The comparisons allow
 * DepthTolerance, far above the floats' roundings: they only save exact tests.
 */
#ifndef tvCPUScreenEntries_h
#define tvCPUScreenEntries_h

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace tv
{
namespace cpu
{
struct ScreenEntries
{
  static constexpr float Margin = 0.25f; // pixels
  // Bounds on the bins (beyond them the rays query the BVH): entries over all tiles, and
  // faces in one tile (its candidates, at most that times its pixels, stay 32-bit).
  int64_t MaxEntries = int64_t(1) << 26;
  int32_t MaxTileFaces = 1 << 16;

  /// A pixel's candidate: the face and its vertices' least and greatest depth.
  struct Candidate
  {
    int64_t Face;
    float DepthMin, DepthMax;
  };

  bool Active = false;
  // Optional: a triangle the rays enter by (the walk's test finds it Entering), in the points'
  // frame (relative to `center`). Its winding on the image (EntrySide: +1 counter-clockwise,
  // -1 clockwise, 0 unknown) is that of every face the rays enter by; Build leaves out the
  // faces wound the other way by more than their rounding, which the rays can only leave by.
  const double (*Entered)[3] = nullptr;
  int EntrySide = 0;
  double DepthRow[4] = { 0, 0, 0, 0 }; // depth = DepthRow . (x, y, z, 1), mesh coordinates
  double DepthTolerance = 0.0;
  int TilesX = 0, TilesY = 0;
  std::vector<float> XY;          // 3 per point: pixel coordinates and depth
  std::vector<int32_t> TileStart; // TilesX * TilesY + 1 offsets into TileFaces
  std::vector<int64_t> TileFaces; // faces (tet * 4 + face), by tile
  /// A binned face and its tiles [T0, T1] x [T2, T3] (Build's scratch).
  struct FaceTiles
  {
    int64_t Face;
    int T[4];
  };
  std::vector<FaceTiles> Kept;

  /**
   * Bin `faces` (tet * 4 + face of `tets`' vertices V, 4 int32 per tet at a stride of
   * `tetStride` int32) for a width x height image of `tile`-pixel tiles. points: 3 floats per
   * point, plus `center`, in the frame of clipToMesh (row-major inverse composite projection).
   * False (inactive) when a point lies at or behind the eye plane or the matrix is singular.
   */
  bool Build(const double clipToMesh[16], int width, int height, int tile, const float* points,
    int64_t numPoints, const double center[3], const int32_t* tets, int tetStride,
    const std::vector<int64_t>& faces);

  /**
   * The candidates of the pixels of tile `t` (pixels [i0, i1) x [j0, j1)): pixel (i, j)'s are
   * cand[start[k] .. start[k + 1]) with k = (j - j0) * (i1 - i0) + (i - i0).
   */
  void Gather(int t, int i0, int j0, int i1, int j1, const int32_t* tets, int tetStride,
    std::vector<Candidate>& cand, std::vector<int32_t>& start,
    std::vector<std::pair<int32_t, Candidate>>& scratch) const;

  size_t GetBytes() const
  {
    return this->XY.capacity() * sizeof(float) + this->TileStart.capacity() * sizeof(int32_t) +
      this->TileFaces.capacity() * sizeof(int64_t) + this->Kept.capacity() * sizeof(FaceTiles);
  }
};
} // namespace cpu
} // namespace tv

#endif
