// SPDX-License-Identifier: BSD-3-Clause
#include "tvCPUScreenEntries.h"

#include "vtkMatrix4x4.h"
#include "vtkTetraMesh.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tv
{
namespace cpu
{
namespace
{
// The projected vertices of face bf (pixel coordinates and depth).
void FaceXY(const ScreenEntries& se, const int32_t* tets, int stride, int64_t bf, float q[3][3])
{
  const int32_t* v = tets + static_cast<size_t>(bf >> 2) * stride;
  const int* fv = vtkTetraMesh::FaceVertex[bf & 3];
  for (int k = 0; k < 3; ++k)
  {
    const float* p = se.XY.data() + 3 * static_cast<size_t>(v[fv[k]]);
    q[k][0] = p[0];
    q[k][1] = p[1];
    q[k][2] = p[2];
  }
}

// The pixels [b0, b1] x [b2, b3] within [i0, i1] x [j0, j1] (inclusive) whose centres lie in
// the bounds of the projected face q grown by Margin; false when there are none.
bool PixelBounds(const float q[3][3], int i0, int i1, int j0, int j1, int b[4])
{
  const float m = ScreenEntries::Margin;
  const float x0 = std::min(q[0][0], std::min(q[1][0], q[2][0])) - m;
  const float x1 = std::max(q[0][0], std::max(q[1][0], q[2][0])) + m;
  const float y0 = std::min(q[0][1], std::min(q[1][1], q[2][1])) - m;
  const float y1 = std::max(q[0][1], std::max(q[1][1], q[2][1])) + m;
  b[0] = std::max(i0, static_cast<int>(std::ceil(x0)));
  b[1] = std::min(i1, static_cast<int>(std::floor(x1)));
  b[2] = std::max(j0, static_cast<int>(std::ceil(y0)));
  b[3] = std::min(j1, static_cast<int>(std::floor(y1)));
  return b[0] <= b[1] && b[2] <= b[3];
}

// Twice the signed area of the projected triangle q (positive: counter-clockwise, pixel x to
// the right and y up), in double.
double TwiceArea(const float q[3][3])
{
  return (static_cast<double>(q[1][0]) - q[0][0]) * (q[2][1] - q[0][1]) -
    (static_cast<double>(q[1][1]) - q[0][1]) * (q[2][0] - q[0][0]);
}

// TwiceArea(q), and the bound on its rounding (the float pixel coordinates' errors along the
// perimeter, with a wide margin).
void ProjectedArea(const float q[3][3], double& area, double& tolerance)
{
  area = TwiceArea(q);
  double perimeter = 0.0, extent = 0.0; // perimeter: the edges' |dx| + |dy| (>= their lengths)
  for (int e = 0; e < 3; ++e)
  {
    const float* a = q[e];
    const float* b = q[(e + 1) % 3];
    perimeter +=
      std::fabs(static_cast<double>(b[0]) - a[0]) + std::fabs(static_cast<double>(b[1]) - a[1]);
    extent = std::max(extent, static_cast<double>(std::max(std::fabs(a[0]), std::fabs(a[1]))));
  }
  tolerance = perimeter * (1e-3 + 1e-6 * extent);
}

// The tiles [t0, t1] x [t2, t3] that face bf's grown bounds meet; false when it is off the
// image, or wound against the entered faces (side: EntrySide) by more than its rounding.
bool FaceTileRange(const ScreenEntries& se, const int32_t* tets, int stride, int64_t bf, int width,
  int height, int tile, int side, int t[4])
{
  float q[3][3];
  FaceXY(se, tets, stride, bf, q);
  if (side != 0)
  {
    double area, tolerance;
    ProjectedArea(q, area, tolerance);
    if (side * area < -tolerance)
    {
      return false; // a face the rays can only leave by
    }
  }
  int b[4];
  if (!PixelBounds(q, 0, width - 1, 0, height - 1, b))
  {
    return false;
  }
  for (int k = 0; k < 4; ++k)
  {
    t[k] = b[k] / tile;
  }
  return true;
}
// Mesh point x (relative to `center`) through mesh -> clip m: its clip coordinates c and its
// pixel coordinates (pixel i's centre at i) in a width x height image.
void Project(const double m[16], const double x[3], const double center[3], int width, int height,
  double c[4], double& px, double& py)
{
  const double p[3] = { x[0] + center[0], x[1] + center[1], x[2] + center[2] };
  for (int r = 0; r < 4; ++r)
  {
    c[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
  }
  px = (c[0] / c[3] + 1.0) * 0.5 * width - 0.5;
  py = (c[1] / c[3] + 1.0) * 0.5 * height - 0.5;
}
} // namespace

bool ScreenEntries::Build(const double clipToMesh[16], int width, int height, int tile,
  const float* points, int64_t numPoints, const double center[3], const int32_t* tets,
  int tetStride, const std::vector<int64_t>& faces)
{
  this->Active = false;
  double m[16];
  if (width <= 0 || height <= 0 || tile <= 0 || vtkMatrix4x4::Determinant(clipToMesh) == 0.0)
  {
    return false;
  }
  vtkMatrix4x4::Invert(clipToMesh, m); // mesh -> clip
  this->TilesX = (width + tile - 1) / tile;
  this->TilesY = (height + tile - 1) / tile;
  // Depth: clip w (perspective), else clip z (parallel: w is constant).
  const bool parallel = m[12] == 0.0 && m[13] == 0.0 && m[14] == 0.0;
  std::copy(m + (parallel ? 8 : 12), m + (parallel ? 12 : 16), this->DepthRow);
  // 1. The points in pixel coordinates; none may lie at or behind the eye plane.
  this->XY.resize(3 * static_cast<size_t>(numPoints));
  double wmax = 0.0, dlo = HUGE_VAL, dhi = -HUGE_VAL;
  for (int64_t i = 0; i < numPoints; ++i)
  {
    const double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] };
    double c[4], px, py;
    Project(m, x, center, width, height, c, px, py);
    wmax = std::max(wmax, std::fabs(c[3]));
    if (!(c[3] > 1e-9 * wmax) || !std::isfinite(c[0]) || !std::isfinite(c[1]))
    {
      return false;
    }
    // Far outside the image (more than the image's size away) the float pixel coordinates
    // would lose the margin's precision: the BVH then.
    if (!(std::fabs(px) < 1e6 && std::fabs(py) < 1e6))
    {
      return false;
    }
    const double depth = parallel ? c[2] : c[3];
    if (!std::isfinite(depth))
    {
      return false;
    }
    dlo = std::min(dlo, depth);
    dhi = std::max(dhi, depth);
    this->XY[3 * i] = static_cast<float>(px);
    this->XY[3 * i + 1] = static_cast<float>(py);
    this->XY[3 * i + 2] = static_cast<float>(depth);
  }
  this->DepthTolerance = 1e-4 * (dhi - dlo) + 1e-5 * std::max(std::fabs(dlo), std::fabs(dhi));
  // The winding of the entered faces on the image, from the triangle given as entered.
  this->EntrySide = 0;
  if (this->Entered)
  {
    float q[3][3];
    bool ok = true;
    for (int k = 0; k < 3; ++k)
    {
      double c[4], px, py;
      Project(m, this->Entered[k], center, width, height, c, px, py);
      ok = ok && c[3] > 0.0;
      q[k][0] = static_cast<float>(px);
      q[k][1] = static_cast<float>(py);
      q[k][2] = 0.0f;
    }
    double area, tolerance;
    ProjectedArea(q, area, tolerance);
    if (ok && std::fabs(area) > 100.0 * tolerance)
    {
      this->EntrySide = area > 0.0 ? 1 : -1;
    }
  }
  // 2. Each face's tiles (its grown bounds), counted then filled.
  const int ntiles = this->TilesX * this->TilesY;
  this->TileStart.assign(static_cast<size_t>(ntiles) + 1, 0);
  // visit(tile) for each tile of a kept face.
  auto eachTile = [this](const FaceTiles& k, auto&& visit)
  {
    for (int ty = k.T[2]; ty <= k.T[3]; ++ty)
    {
      for (int tx = k.T[0]; tx <= k.T[1]; ++tx)
      {
        visit(ty * this->TilesX + tx);
      }
    }
  };
  // Each face's tiles once (its range kept for the fill), counted per tile.
  this->Kept.clear();
  int64_t total = 0;
  for (const int64_t bf : faces)
  {
    FaceTiles k;
    if (!FaceTileRange(*this, tets, tetStride, bf, width, height, tile, this->EntrySide, k.T))
    {
      continue;
    }
    k.Face = bf;
    this->Kept.push_back(k);
    eachTile(k, [this](int t) { ++this->TileStart[t + 1]; });
    total += static_cast<int64_t>(k.T[1] - k.T[0] + 1) * (k.T[3] - k.T[2] + 1);
    if (total > this->MaxEntries)
    {
      return false; // faces far larger than the tiles (a coarse mesh close up): the BVH
    }
  }
  for (int t = 0; t < ntiles; ++t)
  {
    if (this->TileStart[t + 1] > this->MaxTileFaces)
    {
      return false; // so many layers over one tile that its candidates would not fit
    }
  }
  for (int t = 0; t < ntiles; ++t)
  {
    this->TileStart[t + 1] += this->TileStart[t];
  }
  this->TileFaces.resize(static_cast<size_t>(this->TileStart[ntiles]));
  std::vector<int32_t> next(this->TileStart.begin(), this->TileStart.end() - 1);
  for (const FaceTiles& k : this->Kept)
  {
    eachTile(k, [&](int t) { this->TileFaces[next[t]++] = k.Face; });
  }
  this->Active = true;
  return true;
}

void ScreenEntries::Gather(int t, int i0, int j0, int i1, int j1, const int32_t* tets,
  int tetStride, std::vector<Candidate>& cand, std::vector<int32_t>& start,
  std::vector<std::pair<int32_t, Candidate>>& scratch) const
{
  const int tw = i1 - i0, npix = tw * (j1 - j0);
  start.assign(static_cast<size_t>(npix) + 1, 0);
  scratch.clear();
  for (int32_t k = this->TileStart[t]; k < this->TileStart[t + 1]; ++k)
  {
    const int64_t bf = this->TileFaces[k];
    float q[3][3];
    FaceXY(*this, tets, tetStride, bf, q);
    const Candidate c{ bf, std::min(q[0][2], std::min(q[1][2], q[2][2])),
      std::max(q[0][2], std::max(q[1][2], q[2][2])) };
    int pb[4];
    if (!PixelBounds(q, i0, i1 - 1, j0, j1 - 1, pb))
    {
      continue;
    }
    const int a0 = pb[0], a1 = pb[1], b0 = pb[2], b1 = pb[3];
    // The edges' lines, oriented so that the triangle's inside is positive, in double; a
    // pixel is a candidate when no edge has it further than Margin outside. A triangle too
    // thin to orient keeps its grown bounds.
    double ex[3], ey[3], ec[3], len[3];
    const double area = TwiceArea(q);
    const double sgn = area >= 0.0 ? 1.0 : -1.0;
    double perimeter = 0.0;
    for (int e = 0; e < 3; ++e)
    {
      const float* p = q[e];
      const float* r = q[(e + 1) % 3];
      // sgn * cross(r - p, x - p) = ex * x + ey * y + ec.
      ex[e] = -sgn * (static_cast<double>(r[1]) - p[1]);
      ey[e] = sgn * (static_cast<double>(r[0]) - p[0]);
      ec[e] = -(ex[e] * p[0] + ey[e] * p[1]);
      len[e] = std::sqrt(ex[e] * ex[e] + ey[e] * ey[e]);
      perimeter += len[e];
    }
    const bool thin = !(std::fabs(area) > 1e-3 * perimeter);
    for (int j = b0; j <= b1; ++j)
    {
      for (int i = a0; i <= a1; ++i)
      {
        bool in = true;
        for (int e = 0; e < 3 && !thin; ++e)
        {
          in = in && ex[e] * i + ey[e] * j + ec[e] >= -Margin * len[e];
        }
        if (in)
        {
          const int32_t pix = (j - j0) * tw + (i - i0);
          scratch.emplace_back(pix, c);
          ++start[pix + 1];
        }
      }
    }
  }
  for (int p = 0; p < npix; ++p)
  {
    start[p + 1] += start[p];
  }
  cand.resize(scratch.size());
  // Counting sort by pixel: a running offset per pixel, the starts restored after.
  for (const auto& e : scratch)
  {
    cand[start[e.first]++] = e.second;
  }
  for (int p = npix; p > 0; --p)
  {
    start[p] = start[p - 1];
  }
  start[0] = 0;
  // Each pixel's by least depth (the queries stop at the first beyond their bound).
  for (int p = 0; p < npix; ++p)
  {
    std::sort(cand.begin() + start[p], cand.begin() + start[p + 1],
      [](const Candidate& a, const Candidate& b)
      { return a.DepthMin < b.DepthMin || (a.DepthMin == b.DepthMin && a.Face < b.Face); });
  }
}
} // namespace cpu
} // namespace tv
