// SPDX-License-Identifier: BSD-3-Clause
#include "tvSortGraph.h"

#include "vtkTetraMesh.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tv
{

void SortGraph::Build(int64_t n, const std::vector<uint8_t>& done,
  const std::function<void(int32_t, std::vector<int32_t>&)>& successors)
{
  std::vector<int32_t> local(n, -1);
  this->Cells.clear();
  for (int64_t t = 0; t < n; ++t)
  {
    if (!done[t])
    {
      local[t] = static_cast<int32_t>(this->Cells.size());
      this->Cells.push_back(static_cast<int32_t>(t));
    }
  }
  this->Offsets.assign(1, 0);
  this->Targets.clear();
  std::vector<int32_t> out;
  for (int32_t t : this->Cells)
  {
    out.clear();
    successors(t, out);
    for (int32_t u : out)
    {
      if (local[u] >= 0)
      {
        this->Targets.push_back(local[u]);
      }
    }
    this->Offsets.push_back(static_cast<int64_t>(this->Targets.size()));
  }
}

void SortGraph::StronglyConnectedComponents()
{
  const int32_t n = static_cast<int32_t>(this->Cells.size());
  std::vector<int32_t> index(n, -1), low(n, 0);
  std::vector<uint8_t> onStack(n, 0);
  std::vector<int32_t> stack;
  std::vector<std::pair<int32_t, int64_t>> call; // (vertex, next edge)
  this->Component.assign(n, -1);
  this->ComponentSize.clear();
  this->NontrivialComponents = 0;
  this->CellsInNontrivialComponents = 0;
  int32_t counter = 0;
  for (int32_t root = 0; root < n; ++root)
  {
    if (index[root] >= 0)
    {
      continue;
    }
    call.emplace_back(root, this->Offsets[root]);
    index[root] = low[root] = counter++;
    stack.push_back(root);
    onStack[root] = 1;
    while (!call.empty())
    {
      const int32_t v = call.back().first;
      int64_t& e = call.back().second;
      if (e < this->Offsets[v + 1])
      {
        const int32_t w = this->Targets[e++];
        if (index[w] < 0)
        {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          onStack[w] = 1;
          call.emplace_back(w, this->Offsets[w]);
        }
        else if (onStack[w])
        {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      if (low[v] == index[v])
      {
        const int32_t c = static_cast<int32_t>(this->ComponentSize.size());
        int32_t size = 0;
        int32_t w;
        do
        {
          w = stack.back();
          stack.pop_back();
          onStack[w] = 0;
          this->Component[w] = c;
          ++size;
        } while (w != v);
        this->ComponentSize.push_back(size);
        if (size > 1)
        {
          ++this->NontrivialComponents;
          this->CellsInNontrivialComponents += size;
        }
      }
      call.pop_back();
      if (!call.empty())
      {
        const int32_t p = call.back().first;
        low[p] = std::min(low[p], low[v]);
      }
    }
  }
}

std::vector<int32_t> SortGraph::SourceComponentCells() const
{
  std::vector<uint8_t> source(this->ComponentSize.size(), 0);
  for (size_t c = 0; c < source.size(); ++c)
  {
    source[c] = this->ComponentSize[c] > 1 ? 1 : 0;
  }
  const int32_t n = static_cast<int32_t>(this->Cells.size());
  for (int32_t v = 0; v < n; ++v)
  {
    for (int64_t e = this->Offsets[v]; e < this->Offsets[v + 1]; ++e)
    {
      const int32_t w = this->Targets[e];
      if (this->Component[w] != this->Component[v])
      {
        source[this->Component[w]] = 0;
      }
    }
  }
  std::vector<int32_t> cells;
  for (int32_t v = 0; v < n; ++v)
  {
    if (source[this->Component[v]])
    {
      cells.push_back(this->Cells[v]);
    }
  }
  return cells;
}

bool BoundaryIsLocallyConvex(const vtkTetraMesh* mesh, const std::vector<int32_t>& tetFace)
{
  const int64_t nt = mesh->GetNumberOfTets();
  const int32_t* tets = mesh->GetTets();
  const double np = static_cast<double>(mesh->GetNumberOfPoints());
  std::vector<int64_t> faces; // tet * 4 + face
  for (int64_t i = 0; i < 4 * nt; ++i)
  {
    if (tetFace[i] < 0)
    {
      faces.push_back(i);
    }
  }
  if (faces.empty())
  {
    return false;
  }
  struct EdgeRef
  {
    int64_t Key;
    int32_t Face; // index into faces
    int32_t Far;  // point id of the face's vertex off the edge
  };
  std::vector<EdgeRef> edges;
  edges.reserve(3 * faces.size());
  for (size_t i = 0; i < faces.size(); ++i)
  {
    const int64_t t = faces[i] / 4;
    const int f = static_cast<int>(faces[i] % 4);
    int32_t p[3];
    for (int v = 0; v < 3; ++v)
    {
      p[v] = tets[4 * t + vtkTetraMesh::FaceVertex[f][v]];
    }
    for (int v = 0; v < 3; ++v)
    {
      const int64_t a = std::min(p[v], p[(v + 1) % 3]), b = std::max(p[v], p[(v + 1) % 3]);
      edges.push_back(
        { a * static_cast<int64_t>(np) + b, static_cast<int32_t>(i), p[(v + 2) % 3] });
    }
  }
  std::sort(
    edges.begin(), edges.end(), [](const EdgeRef& x, const EdgeRef& y) { return x.Key < y.Key; });
  double bounds[6];
  mesh->GetBounds(bounds);
  const double size = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  const double tol = 1e-9 * size;
  const double* pts = mesh->GetPoints();
  for (size_t i = 0; i < edges.size();)
  {
    size_t j = i;
    while (j < edges.size() && edges[j].Key == edges[i].Key)
    {
      ++j;
    }
    if (j - i != 2)
    {
      return false;
    }
    const int64_t face = faces[edges[i].Face];
    double n[3], d;
    mesh->GetFacePlane(face / 4, static_cast<int>(face % 4), n, d);
    const double* x = pts + 3 * static_cast<int64_t>(edges[i + 1].Far);
    if (n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - d > tol)
    {
      return false;
    }
    i = j;
  }
  return true;
}

} // namespace tv
