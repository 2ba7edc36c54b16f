// SPDX-License-Identifier: BSD-3-Clause
#include "tvPolyhedronSplit.h"

#include "vtkPoints.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

namespace tv
{
namespace
{
double Det(const double a[3], const double b[3], const double c[3], const double o[3])
{
  const double u[3] = { a[0] - o[0], a[1] - o[1], a[2] - o[2] };
  const double v[3] = { b[0] - o[0], b[1] - o[1], b[2] - o[2] };
  const double w[3] = { c[0] - o[0], c[1] - o[1], c[2] - o[2] };
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
    u[2] * (v[0] * w[1] - v[1] * w[0]);
}

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// (b - a) x (c - b) . n: positive where the corner at b turns left about n.
double Turn(const double a[3], const double b[3], const double c[3], const double n[3])
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - b[0], c[1] - b[1], c[2] - b[2] };
  const double w[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
    u[0] * v[1] - u[1] * v[0] };
  return Dot(w, n);
}

/// Triangles of the face f[0..n) wound as the face, appended to `tris`. They depend only on the
/// cycle of ids, not on where it starts or which way it runs, so that the two cells sharing a
/// face cut it the same way: the cycle is read from its smallest id in the direction of the
/// smaller neighbour; a convex face is a fan from that id, another one is cut by ear clipping
/// in the plane of its Newell normal. False when no ear is left (a self-overlapping face).
bool TriangulateFace(
  const vtkIdType* f, vtkIdType n, vtkPoints* points, std::vector<std::array<vtkIdType, 3>>& tris)
{
  const vtkIdType first = std::min_element(f, f + n) - f;
  const bool reversed = f[(first + n - 1) % n] < f[(first + 1) % n];
  std::vector<vtkIdType> cycle(n);
  for (vtkIdType k = 0; k < n; ++k)
  {
    cycle[k] = f[(first + (reversed ? n - k : k)) % n];
  }
  std::vector<std::array<double, 3>> x(n);
  for (vtkIdType k = 0; k < n; ++k)
  {
    points->GetPoint(cycle[k], x[k].data());
  }
  double normal[3] = { 0.0, 0.0, 0.0 };
  for (vtkIdType k = 0; k < n; ++k)
  {
    const double* a = x[k].data();
    const double* b = x[(k + 1) % n].data();
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  // Unit normal; turns of size below eps (lengths squared) are rounding: a point within it of
  // a line is on the line (a face's points come in float from files).
  const double area2 = std::sqrt(Dot(normal, normal));
  if (!(area2 > 0.0))
  {
    return false;
  }
  double lo[3] = { x[0][0], x[0][1], x[0][2] }, hi[3] = { x[0][0], x[0][1], x[0][2] };
  for (const auto& p : x)
  {
    for (int i = 0; i < 3; ++i)
    {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  for (double& c : normal)
  {
    c /= area2;
  }
  const double eps = 1e-10 *
    ((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
      (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const size_t start = tris.size();
  bool convex = true;
  for (vtkIdType k = 0; k < n && convex; ++k)
  {
    convex = Turn(x[(k + n - 1) % n].data(), x[k].data(), x[(k + 1) % n].data(), normal) >= -eps;
  }
  if (convex)
  {
    for (vtkIdType k = 1; k + 1 < n; ++k)
    {
      tris.push_back({ cycle[0], cycle[k], cycle[k + 1] });
    }
  }
  else
  {
    std::vector<vtkIdType> left(n); // positions in cycle
    for (vtkIdType k = 0; k < n; ++k)
    {
      left[k] = k;
    }
    while (left.size() > 3)
    {
      const size_t m = left.size();
      bool clipped = false;
      for (size_t i = 0; i < m && !clipped; ++i)
      {
        const double* a = x[left[(i + m - 1) % m]].data();
        const double* b = x[left[i]].data();
        const double* c = x[left[(i + 1) % m]].data();
        if (Turn(a, b, c, normal) <= eps)
        {
          continue; // a reflex (or flat) corner is no ear
        }
        bool empty = true;
        for (size_t j = 0; j < m && empty; ++j)
        {
          if (j == i || j == (i + 1) % m || j == (i + m - 1) % m)
          {
            continue;
          }
          const double* q = x[left[j]].data();
          empty = !(Turn(a, b, q, normal) >= -eps && Turn(b, c, q, normal) >= -eps &&
            Turn(c, a, q, normal) >= -eps);
        }
        if (empty)
        {
          tris.push_back(
            { cycle[left[(i + m - 1) % m]], cycle[left[i]], cycle[left[(i + 1) % m]] });
          left.erase(left.begin() + i);
          clipped = true;
        }
      }
      if (!clipped)
      {
        return false;
      }
    }
    tris.push_back({ cycle[left[0]], cycle[left[1]], cycle[left[2]] });
  }
  if (reversed)
  {
    for (size_t t = start; t < tris.size(); ++t)
    {
      std::swap(tris[t][1], tris[t][2]);
    }
  }
  return true;
}
using Triangles = std::vector<std::array<vtkIdType, 3>>;

/**
 * 1. The face stream's checks: ids in range, faces of 3 points or more, a closed manifold
 * surface consistently oriented. The faces' triangles (wound as the faces) into `tris`, the
 * sorted vertex ids into out.Vertices; false with `why` otherwise.
 */
bool CheckFaces(vtkIdType nfaces, const vtkIdType* faces, vtkPoints* points, PolyhedronSplit& out,
  Triangles& tris, std::string& why)
{
  std::ostringstream msg;
  const vtkIdType np = points ? points->GetNumberOfPoints() : 0;
  // Each undirected edge (a < b) counts its uses as a -> b and as b -> a.
  std::map<std::pair<vtkIdType, vtkIdType>, std::array<int, 2>> edges;
  const vtkIdType* f = faces;
  for (vtkIdType face = 0; face < nfaces; ++face)
  {
    const vtkIdType n = *f++;
    if (n < 3)
    {
      msg << "face " << face << " has " << n << " points";
      why = msg.str();
      return false;
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      if (f[k] < 0 || f[k] >= np)
      {
        msg << "face " << face << " refers to point " << f[k] << ", outside [0, " << np << ")";
        why = msg.str();
        return false;
      }
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      const vtkIdType a = f[k], b = f[(k + 1) % n];
      if (a == b)
      {
        msg << "face " << face << " repeats point " << a;
        why = msg.str();
        return false;
      }
      auto& e = edges[{ std::min(a, b), std::max(a, b) }];
      ++e[a < b ? 0 : 1];
      out.Vertices.push_back(a);
    }
    if (!TriangulateFace(f, n, points, tris))
    {
      msg << "face " << face << " cannot be cut into triangles (it folds over itself)";
      why = msg.str();
      return false;
    }
    f += n;
  }
  for (const auto& e : edges)
  {
    const int uses = e.second[0] + e.second[1];
    if (uses == 1 || uses > 2 || e.second[0] != 1)
    {
      msg << "edge (" << e.first.first << ", " << e.first.second << ") is used by " << uses
          << (uses == 1     ? " face: the polyhedron is open"
                 : uses > 2 ? " faces: the polyhedron is not manifold"
                            : " faces wound the same way: the faces are not consistently oriented");
      why = msg.str();
      return false;
    }
  }
  std::sort(out.Vertices.begin(), out.Vertices.end());
  out.Vertices.erase(std::unique(out.Vertices.begin(), out.Vertices.end()), out.Vertices.end());
  return true;
}

/**
 * 2. The volume over the fans, relative to the first vertex (no cancellation far from 0),
 * into out.Volume, with `tris` turned outward; false with `why` when it encloses none.
 */
bool OrientOutward(vtkPoints* points, PolyhedronSplit& out, Triangles& tris, std::string& why)
{
  std::ostringstream msg;
  double ref[3];
  points->GetPoint(out.Vertices[0], ref);
  double volume = 0.0, a[3], b[3], c[3];
  for (const auto& t : tris)
  {
    points->GetPoint(t[0], a);
    points->GetPoint(t[1], b);
    points->GetPoint(t[2], c);
    volume += Det(a, b, c, ref);
  }
  volume /= 6.0;
  double lo[3] = { ref[0], ref[1], ref[2] }, hi[3] = { ref[0], ref[1], ref[2] };
  for (vtkIdType id : out.Vertices)
  {
    points->GetPoint(id, a);
    for (int i = 0; i < 3; ++i)
    {
      lo[i] = std::min(lo[i], a[i]);
      hi[i] = std::max(hi[i], a[i]);
    }
  }
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
    (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (!(std::fabs(volume) > 1e-12 * diag * diag * diag))
  {
    msg << "its faces enclose no volume (" << volume << ")";
    why = msg.str();
    return false;
  }
  const bool inward = volume < 0.0;
  out.Volume = std::fabs(volume);
  if (inward)
  {
    for (auto& t : tris)
    {
      std::swap(t[1], t[2]);
    }
  }
  return true;
}

/**
 * The weights of the points (out.Vertices) in the mean of the points and in the centroid.
 * The centroid as a combination of the points: each fan tet (ref, a, b, c) adds a quarter of
 * its volume fraction to each of its four points.
 */
void ApexWeights(vtkPoints* points, const PolyhedronSplit& out, const Triangles& tris,
  std::vector<double>& meanWeights, std::vector<double>& centroidWeights)
{
  const size_t nv = out.Vertices.size();
  meanWeights.assign(nv, 1.0 / nv);
  centroidWeights.assign(nv, 0.0);
  auto index = [&](vtkIdType id)
  {
    return static_cast<size_t>(
      std::lower_bound(out.Vertices.begin(), out.Vertices.end(), id) - out.Vertices.begin());
  };
  double ref[3], a[3], b[3], c[3];
  points->GetPoint(out.Vertices[0], ref);
  for (const auto& t : tris)
  {
    points->GetPoint(t[0], a);
    points->GetPoint(t[1], b);
    points->GetPoint(t[2], c);
    const double w = Det(a, b, c, ref) / 6.0 / out.Volume / 4.0;
    centroidWeights[0] += w; // ref is Vertices[0]
    for (vtkIdType id : t)
    {
      centroidWeights[index(id)] += w;
    }
  }
}

/// The point with weights `w` on the points out.Vertices.
void Combine(
  vtkPoints* points, const PolyhedronSplit& out, const std::vector<double>& w, double x[3])
{
  double a[3];
  x[0] = x[1] = x[2] = 0.0;
  for (size_t i = 0; i < out.Vertices.size(); ++i)
  {
    points->GetPoint(out.Vertices[i], a);
    for (int k = 0; k < 3; ++k)
    {
      x[k] += w[i] * a[k];
    }
  }
}

/**
 * The tets from `apex` to the triangles (those not at v0 when the apex is the point v0,
 * v0 >= 0; the new point otherwise) into `tets`; false when one of them has a volume of
 * minVolume or less (the polyhedron is not star-shaped from the apex).
 */
bool StarFrom(vtkPoints* points, const Triangles& tris, const double apex[3], vtkIdType v0,
  double minVolume, std::vector<vtkIdType>& tets)
{
  double a[3], b[3], c[3];
  tets.clear();
  for (const auto& t : tris)
  {
    if (v0 >= 0 && (t[0] == v0 || t[1] == v0 || t[2] == v0))
    {
      continue;
    }
    points->GetPoint(t[0], a);
    points->GetPoint(t[1], b);
    points->GetPoint(t[2], c);
    if (!(Det(a, b, c, apex) / 6.0 > minVolume))
    {
      return false;
    }
    tets.insert(tets.end(), { v0 >= 0 ? v0 : PolyhedronSplit::NewPoint, t[0], t[1], t[2] });
  }
  return true;
}
}

bool SplitPolyhedron(vtkIdType nfaces, const vtkIdType* faces, vtkPoints* points,
  PolyhedronSplit& out, std::string& why)
{
  out = PolyhedronSplit();
  if (!faces || nfaces < 4)
  {
    std::ostringstream msg;
    msg << "it has " << (faces ? nfaces : 0)
        << " faces in its face stream; a closed polyhedron has at least 4";
    why = msg.str();
    return false;
  }
  Triangles tris; // the fans, wound as the faces
  if (!CheckFaces(nfaces, faces, points, out, tris, why) || !OrientOutward(points, out, tris, why))
  {
    return false;
  }

  // 3. The apex: the smallest id, the mean of the points, the centroid.
  std::vector<double> meanWeights, centroidWeights;
  ApexWeights(points, out, tris, meanWeights, centroidWeights);
  double mean[3], centroid[3];
  Combine(points, out, meanWeights, mean);
  Combine(points, out, centroidWeights, centroid);
  // A tet thinner than this fraction of the cell would be a sliver of rounding, not volume.
  const double minVolume = 1e-9 * out.Volume;
  const vtkIdType v0 = out.Vertices[0];
  for (int candidate = 0; candidate < 3; ++candidate)
  {
    double apex[3];
    if (candidate == 0)
    {
      points->GetPoint(v0, apex);
    }
    else
    {
      std::copy(candidate == 1 ? mean : centroid, (candidate == 1 ? mean : centroid) + 3, apex);
    }
    std::vector<vtkIdType> tets;
    if (StarFrom(points, tris, apex, candidate == 0 ? v0 : -1, minVolume, tets))
    {
      out.Tets.swap(tets);
      out.AddedPoint = candidate != 0;
      std::copy(apex, apex + 3, out.Apex);
      if (out.AddedPoint)
      {
        out.Weights = candidate == 1 ? meanWeights : centroidWeights;
      }
      return true;
    }
  }
  why = "it is not star-shaped from its first point, the mean of its points or its centroid "
        "(its tets would overlap)";
  return false;
}
}
