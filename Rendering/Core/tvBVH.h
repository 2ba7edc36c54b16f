// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvBVH.h
 * @brief  A small bounding-volume hierarchy over axis-aligned boxes (GL-free).
 *
 * Binary tree built top-down by median split of the box centres along the
 * longest axis of their bounds (leaves of at most 4 items), or, with `sah`, at the
 * cheapest of 16 bins per axis by the surface area heuristic (MacDonald & Booth, "Heuristics
 * for ray tracing using space subdivision", The Visual Computer 6(3), 1990; binned as in
 * Wald, "On fast construction of SAH-based bounding volume hierarchies", IEEE RT 2007),
 * whose ray queries visit fewer nodes and items. Stored as a flat
 * array with the two children of a node next to each other. Two queries: a
 * ray query that visits the leaves whose (padded) box overlaps the current
 * parameter interval, nearest boxes first, and a point query. The item test
 * is the caller's (a functor), so the same tree serves the boundary faces
 * (mesh entry and re-entry) and the tets' boxes (point location).
 */
#ifndef tvBVH_h
#define tvBVH_h

#include <algorithm>
#include <cstdint>
#include <vector>

namespace tv
{

class BVH
{
public:
  struct Node
  {
    double Min[3], Max[3];
    int32_t Child; // first of two children, -1 for a leaf
    int32_t Start, Count;
  };

  /**
   * boxes: 6 doubles per item (xmin, ymin, zmin, xmax, ymax, zmax); pad grows each box;
   * sah: split by the surface area heuristic (else at the median).
   */
  void Build(const std::vector<double>& boxes, double pad, bool sah = false)
  {
    this->SAH = sah;
    const int64_t n = static_cast<int64_t>(boxes.size() / 6);
    this->Nodes.clear();
    this->Items.resize(n);
    for (int64_t i = 0; i < n; ++i)
    {
      this->Items[i] = i;
    }
    this->Boxes = &boxes;
    this->Pad = pad;
    if (n == 0)
    {
      return;
    }
    this->Nodes.reserve(static_cast<size_t>(2 * (n / 2 + 1)));
    this->Nodes.push_back(Node{});
    this->Split(0, 0, n);
    this->Boxes = nullptr;
  }

  bool Empty() const { return this->Nodes.empty(); }

  /**
   * Visit the leaf items whose box the ray O + t D meets for t in [tlo, thi];
   * leaf(item, thi) may lower thi (nearest-hit search).
   */
  template <class Leaf>
  void Ray(const double O[3], const double D[3], double tlo, double& thi, Leaf&& leaf) const
  {
    if (this->Nodes.empty())
    {
      return;
    }
    double inv[3];
    for (int k = 0; k < 3; ++k)
    {
      inv[k] = D[k] != 0.0 ? 1.0 / D[k] : 0.0;
    }
    int32_t stack[128];
    double enter[128];
    int top = 0;
    double t0 = 0.0;
    if (!this->Hit(this->Nodes[0], O, D, inv, tlo, thi, t0))
    {
      return;
    }
    stack[top] = 0;
    enter[top++] = t0;
    while (top > 0)
    {
      --top;
      if (enter[top] > thi)
      {
        continue;
      }
      const Node& nd = this->Nodes[stack[top]];
      if (nd.Child < 0)
      {
        for (int32_t i = 0; i < nd.Count; ++i)
        {
          leaf(this->Items[nd.Start + i], thi);
        }
        continue;
      }
      double ta = 0.0, tb = 0.0;
      const bool ha = this->Hit(this->Nodes[nd.Child], O, D, inv, tlo, thi, ta);
      const bool hb = this->Hit(this->Nodes[nd.Child + 1], O, D, inv, tlo, thi, tb);
      if (top + 2 > 128)
      {
        continue; // cannot happen for trees of depth < 64
      }
      // Push the farther child first so that the nearer one is visited first.
      if (ha && hb)
      {
        const bool aFirst = ta <= tb;
        stack[top] = aFirst ? nd.Child + 1 : nd.Child;
        enter[top++] = aFirst ? tb : ta;
        stack[top] = aFirst ? nd.Child : nd.Child + 1;
        enter[top++] = aFirst ? ta : tb;
      }
      else if (ha || hb)
      {
        stack[top] = ha ? nd.Child : nd.Child + 1;
        enter[top++] = ha ? ta : tb;
      }
    }
  }

  /// Visit the leaf items whose box contains x until leaf(item) returns true.
  template <class Leaf>
  bool Point(const double x[3], Leaf&& leaf) const
  {
    if (this->Nodes.empty())
    {
      return false;
    }
    int32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0)
    {
      const Node& nd = this->Nodes[stack[--top]];
      if (x[0] < nd.Min[0] || x[0] > nd.Max[0] || x[1] < nd.Min[1] || x[1] > nd.Max[1] ||
        x[2] < nd.Min[2] || x[2] > nd.Max[2])
      {
        continue;
      }
      if (nd.Child < 0)
      {
        for (int32_t i = 0; i < nd.Count; ++i)
        {
          if (leaf(this->Items[nd.Start + i]))
          {
            return true;
          }
        }
        continue;
      }
      if (top + 2 <= 128)
      {
        stack[top++] = nd.Child + 1;
        stack[top++] = nd.Child;
      }
    }
    return false;
  }

  size_t GetBytes() const
  {
    return this->Nodes.capacity() * sizeof(Node) + this->Items.capacity() * sizeof(int64_t);
  }

private:
  static bool Hit(const Node& nd, const double O[3], const double D[3], const double inv[3],
    double tlo, double thi, double& tenter)
  {
    // The slabs' intervals met with min and max and one test at the end: no branch on the
    // data but the direction's zero components (the same for every node of a ray).
    double tn = tlo, tf = thi;
    for (int k = 0; k < 3; ++k)
    {
      if (D[k] == 0.0)
      {
        if (O[k] < nd.Min[k] || O[k] > nd.Max[k])
        {
          return false;
        }
        continue;
      }
      const double a = (nd.Min[k] - O[k]) * inv[k];
      const double b = (nd.Max[k] - O[k]) * inv[k];
      tn = std::max(tn, std::min(a, b));
      tf = std::min(tf, std::max(a, b));
    }
    if (tn > tf)
    {
      return false;
    }
    tenter = tn;
    return true;
  }

  void Split(int32_t node, int64_t start, int64_t count)
  {
    const std::vector<double>& B = *this->Boxes;
    Node nd;
    double cmin[3] = { 1e300, 1e300, 1e300 }, cmax[3] = { -1e300, -1e300, -1e300 };
    for (int k = 0; k < 3; ++k)
    {
      nd.Min[k] = 1e300;
      nd.Max[k] = -1e300;
    }
    for (int64_t i = start; i < start + count; ++i)
    {
      const double* b = &B[6 * this->Items[i]];
      for (int k = 0; k < 3; ++k)
      {
        nd.Min[k] = std::min(nd.Min[k], b[k] - this->Pad);
        nd.Max[k] = std::max(nd.Max[k], b[k + 3] + this->Pad);
        const double c = 0.5 * (b[k] + b[k + 3]);
        cmin[k] = std::min(cmin[k], c);
        cmax[k] = std::max(cmax[k], c);
      }
    }
    nd.Start = static_cast<int32_t>(start);
    nd.Count = static_cast<int32_t>(count);
    nd.Child = -1;
    if (count <= 4)
    {
      this->Nodes[node] = nd;
      return;
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
    {
      if (cmax[k] - cmin[k] > cmax[axis] - cmin[axis])
      {
        axis = k;
      }
    }
    int64_t half = this->SAH ? this->SAHSplit(start, count, cmin, cmax) : 0;
    auto first = this->Items.begin() + start;
    if (half <= 0 || half >= count)
    {
      half = count / 2;
      std::nth_element(first, first + half, first + count,
        [&B, axis](int64_t a, int64_t b)
        {
          const double ca = B[6 * a + axis] + B[6 * a + axis + 3];
          const double cb = B[6 * b + axis] + B[6 * b + axis + 3];
          return ca < cb || (ca == cb && a < b);
        });
    }
    nd.Child = static_cast<int32_t>(this->Nodes.size());
    this->Nodes[node] = nd;
    this->Nodes.push_back(Node{});
    this->Nodes.push_back(Node{});
    this->Split(nd.Child, start, half);
    this->Split(nd.Child + 1, start + half, count - half);
  }

  // Half the surface area of a box (lo, hi).
  static double Area(const double lo[3], const double hi[3])
  {
    const double d[3] = { hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] };
    return d[0] * d[1] + d[1] * d[2] + d[2] * d[0];
  }

  /**
   * Partition Items[start, start + count) at the cheapest SAH plane of 16 centre bins per
   * axis (cmin, cmax: the centres' bounds); returns the size of the first part, 0 when no
   * plane splits them.
   */
  int64_t SAHSplit(int64_t start, int64_t count, const double cmin[3], const double cmax[3])
  {
    constexpr int Bins = 16;
    const std::vector<double>& B = *this->Boxes;
    double bestCost = 1e300;
    int bestAxis = -1, bestPlane = 0;
    for (int k = 0; k < 3; ++k)
    {
      const double extent = cmax[k] - cmin[k];
      if (!(extent > 0.0))
      {
        continue;
      }
      const double scale = Bins / extent;
      int64_t n[Bins] = {};
      double lo[Bins][3], hi[Bins][3];
      for (int b = 0; b < Bins; ++b)
      {
        std::fill(lo[b], lo[b] + 3, 1e300);
        std::fill(hi[b], hi[b] + 3, -1e300);
      }
      for (int64_t i = start; i < start + count; ++i)
      {
        const double* bx = &B[6 * this->Items[i]];
        const int b = Bin(0.5 * (bx[k] + bx[k + 3]), cmin[k], scale, Bins);
        ++n[b];
        for (int a = 0; a < 3; ++a)
        {
          lo[b][a] = std::min(lo[b][a], bx[a]);
          hi[b][a] = std::max(hi[b][a], bx[a + 3]);
        }
      }
      // Cost of the plane after bin p: n_left * area_left + n_right * area_right.
      double rightCost[Bins] = {};
      double rlo[3] = { 1e300, 1e300, 1e300 }, rhi[3] = { -1e300, -1e300, -1e300 };
      int64_t rn = 0;
      for (int b = Bins - 1; b > 0; --b)
      {
        for (int a = 0; a < 3; ++a)
        {
          rlo[a] = std::min(rlo[a], lo[b][a]);
          rhi[a] = std::max(rhi[a], hi[b][a]);
        }
        rn += n[b];
        rightCost[b] = rn > 0 ? rn * Area(rlo, rhi) : 0.0;
      }
      double llo[3] = { 1e300, 1e300, 1e300 }, lhi[3] = { -1e300, -1e300, -1e300 };
      int64_t ln = 0;
      for (int b = 0; b + 1 < Bins; ++b)
      {
        for (int a = 0; a < 3; ++a)
        {
          llo[a] = std::min(llo[a], lo[b][a]);
          lhi[a] = std::max(lhi[a], hi[b][a]);
        }
        ln += n[b];
        if (ln == 0 || ln == count)
        {
          continue;
        }
        const double cost = ln * Area(llo, lhi) + rightCost[b + 1];
        if (cost < bestCost)
        {
          bestCost = cost;
          bestAxis = k;
          bestPlane = b;
        }
      }
    }
    if (bestAxis < 0)
    {
      return 0;
    }
    const double scale = Bins / (cmax[bestAxis] - cmin[bestAxis]);
    auto first = this->Items.begin() + start;
    auto mid = std::stable_partition(first, first + count,
      [&](int64_t item)
      {
        const double* bx = &B[6 * item];
        return Bin(0.5 * (bx[bestAxis] + bx[bestAxis + 3]), cmin[bestAxis], scale, Bins) <=
          bestPlane;
      });
    return static_cast<int64_t>(mid - first);
  }

  static int Bin(double c, double lo, double scale, int bins)
  {
    return std::min(std::max(static_cast<int>((c - lo) * scale), 0), bins - 1);
  }

  const std::vector<double>* Boxes = nullptr;
  double Pad = 0.0;
  bool SAH = false;

public:
  std::vector<Node> Nodes;
  std::vector<int64_t> Items;
};

} // namespace tv

#endif
