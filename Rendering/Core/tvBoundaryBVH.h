// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvBoundaryBVH.h
 * @brief  The BVH of a mesh's boundary faces, for the reference and the GPU (GL-free).
 *
 * BoundaryFaceBoxes gives the axis-aligned box of every boundary face of a
 * vtkTetraMesh (in the order of GetBoundaryFaces); vtkTetraReferenceRenderer
 * builds its tv::BVH from them (entry and re-entry of rays), and
 * FlattenBoundaryBVH lays the same tree out for the GPU ray caster's walk
 * shader (tvRayCastWalkFS.glsl, tvFindEntry), which finds a ray's next
 * boundary entry without another screen pass:
 *
 *   nodes (RGBA32F, 2 texels per node, GPUBVHNode): min xyz, child; max xyz, leaf
 *     child: index of the first of the two children (the second follows), -1 for a leaf;
 *     leaf:  for a leaf, 4 * first item + (items - 1) (1 to 4 items), else -1;
 *     boxes in the GPU mesh's shifted frame (x - shift), rounded outwards to float and
 *     padded by `pad`.
 *   items (R32I): boundary face codes tet * 4 + face, in leaf order;
 *   corners (RGBA32F, 3 texels per item): the face's corners, so that a leaf's faces are
 *     tested without loading their tets.
 */
#ifndef tvBoundaryBVH_h
#define tvBoundaryBVH_h

#include "tvBVH.h"
#include "vtkTetraMesh.h"

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace tv
{
/// Two texels of the GPU tree (RGBA32F): box and links of one node.
struct GPUBVHNode
{
  float Min[3];
  float Child; // the first of the two children (the second follows), -1 for a leaf
  float Max[3];
  float Leaf; // 4 * first item + (count - 1) for a leaf, -1 otherwise
};
static_assert(sizeof(GPUBVHNode) == 32, "a tvBVHNodes node is two RGBA32F texels");

/// Largest number of boundary faces the GPU layout holds (leaf codes exact in float).
constexpr int64_t GPUBVHMaxFaces = int64_t(1) << 22;

/// The box of every boundary face (6 doubles each: min xyz, max xyz).
inline void BoundaryFaceBoxes(const vtkTetraMesh* mesh, std::vector<double>& boxes)
{
  const auto& bf = mesh->GetBoundaryFaces();
  const double* P = mesh->GetPoints();
  const int32_t* T = mesh->GetTets();
  boxes.resize(6 * bf.size());
  for (size_t i = 0; i < bf.size(); ++i)
  {
    const int64_t t = bf[i] >> 2;
    const int f = static_cast<int>(bf[i] & 3);
    double* b = &boxes[6 * i];
    b[0] = b[1] = b[2] = 1e300;
    b[3] = b[4] = b[5] = -1e300;
    for (int k = 0; k < 3; ++k)
    {
      const double* p = P + 3 * T[4 * t + vtkTetraMesh::FaceVertex[f][k]];
      for (int a = 0; a < 3; ++a)
      {
        b[a] = std::min(b[a], p[a]);
        b[a + 3] = std::max(b[a + 3], p[a]);
      }
    }
  }
}

/// Lay `tree` (built on BoundaryFaceBoxes of `mesh`) out for the GPU; false if too large.
/// corners: 12 floats per item (3 RGBA32F texels), the face's corners in increasing point
/// id as the GPU holds them (x - shift in float), the first one's w the sign that makes
/// (B - A) x (C - A) point out of the tet (the walk's tvMakeFace, bit for bit).
inline bool FlattenBoundaryBVH(const BVH& tree, const vtkTetraMesh* mesh, const double shift[3],
  double pad, std::vector<GPUBVHNode>& nodes, std::vector<int32_t>& items,
  std::vector<float>& corners)
{
  const auto& bf = mesh->GetBoundaryFaces();
  const double* P = mesh->GetPoints();
  const int32_t* T = mesh->GetTets();
  nodes.clear();
  items.clear();
  corners.clear();
  if (static_cast<int64_t>(bf.size()) > GPUBVHMaxFaces)
  {
    return false;
  }
  items.reserve(tree.Items.size());
  corners.reserve(12 * tree.Items.size());
  for (int64_t it : tree.Items)
  {
    const int64_t code = bf[static_cast<size_t>(it)];
    items.push_back(static_cast<int32_t>(code));
    const int64_t t = code >> 2;
    const int f = static_cast<int>(code & 3);
    int l[3] = { vtkTetraMesh::FaceVertex[f][0], vtkTetraMesh::FaceVertex[f][1],
      vtkTetraMesh::FaceVertex[f][2] };
    float sgn = 1.0f;
    auto order = [&](int i, int j)
    {
      if (T[4 * t + l[i]] > T[4 * t + l[j]])
      {
        std::swap(l[i], l[j]);
        sgn = -sgn;
      }
    };
    order(0, 1);
    order(1, 2);
    order(0, 1);
    for (int k = 0; k < 3; ++k)
    {
      const double* x = P + 3 * T[4 * t + l[k]];
      for (int a = 0; a < 3; ++a)
      {
        corners.push_back(static_cast<float>(x[a] - shift[a]));
      }
      corners.push_back(k == 0 ? sgn : 0.0f);
    }
  }
  nodes.resize(tree.Nodes.size());
  for (size_t n = 0; n < tree.Nodes.size(); ++n)
  {
    const BVH::Node& s = tree.Nodes[n];
    GPUBVHNode& d = nodes[n];
    for (int k = 0; k < 3; ++k)
    {
      const double lo = s.Min[k] - shift[k] - pad, hi = s.Max[k] - shift[k] + pad;
      float flo = static_cast<float>(lo), fhi = static_cast<float>(hi);
      if (static_cast<double>(flo) > lo)
      {
        flo = std::nextafter(flo, -HUGE_VALF);
      }
      if (static_cast<double>(fhi) < hi)
      {
        fhi = std::nextafter(fhi, HUGE_VALF);
      }
      d.Min[k] = flo;
      d.Max[k] = fhi;
    }
    d.Child = s.Child < 0 ? -1.0f : static_cast<float>(s.Child);
    d.Leaf = s.Child < 0 ? static_cast<float>(4 * s.Start + (s.Count - 1)) : -1.0f;
  }
  return true;
}
/**
 * The boundary faces a ray O + t D (t in [0, 1]) enters the mesh through: the boundary
 * layers it crosses. `tree` is built on BoundaryFaceBoxes(mesh). Faces are wound
 * counter-clockwise seen from outside, so the ray enters through those whose normal faces it.
 */
inline int CountEntries(
  const vtkTetraMesh* mesh, const BVH& tree, const double O[3], const double D[3])
{
  const auto& bf = mesh->GetBoundaryFaces();
  const double* P = mesh->GetPoints();
  const int32_t* T = mesh->GetTets();
  int entries = 0;
  double thi = 1.0;
  tree.Ray(O, D, 0.0, thi,
    [&](int64_t item, double&)
    {
      const int64_t code = bf[static_cast<size_t>(item)];
      const int64_t t = code >> 2;
      const int f = static_cast<int>(code & 3);
      const double* a = P + 3 * T[4 * t + vtkTetraMesh::FaceVertex[f][0]];
      const double* b = P + 3 * T[4 * t + vtkTetraMesh::FaceVertex[f][1]];
      const double* c = P + 3 * T[4 * t + vtkTetraMesh::FaceVertex[f][2]];
      // Signed volumes of the ray against the edges (all of one sign: the ray meets the face).
      auto side = [&](const double* p, const double* q)
      {
        const double u[3] = { p[0] - O[0], p[1] - O[1], p[2] - O[2] };
        const double v[3] = { q[0] - O[0], q[1] - O[1], q[2] - O[2] };
        const double w[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
          u[0] * v[1] - u[1] * v[0] };
        return w[0] * D[0] + w[1] * D[1] + w[2] * D[2];
      };
      const double s0 = side(a, b), s1 = side(b, c), s2 = side(c, a);
      if (!((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0)))
      {
        return;
      }
      const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0] };
      const double dn = n[0] * D[0] + n[1] * D[1] + n[2] * D[2];
      const double tc = (n[0] * (a[0] - O[0]) + n[1] * (a[1] - O[1]) + n[2] * (a[2] - O[2])) / dn;
      if (dn < 0 && tc >= 0 && tc <= 1)
      {
        ++entries;
      }
    });
  return entries;
}
} // namespace tv

#endif
