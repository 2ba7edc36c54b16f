// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvSortGraph.h
 * @brief Helpers of the visibility sorts: the "before" graph of the cells a
 *        stalled topological sort has left, its strongly connected components
 *        (Tarjan 1972, iterative), and the convexity test of a mesh boundary.
 */
#ifndef tvSortGraph_h
#define tvSortGraph_h

#include "vtkSMPTools.h"
#include "vtkType.h"

#include <cstdint>
#include <functional>
#include <vector>

class vtkTetraMesh;

namespace tv
{

struct SortGraph
{
  std::vector<int32_t> Cells;   // local -> tet
  std::vector<int64_t> Offsets; // CSR over local ids
  std::vector<int32_t> Targets; // local ids
  std::vector<int32_t> Component;
  std::vector<int32_t> ComponentSize;
  int64_t NontrivialComponents = 0;
  int64_t CellsInNontrivialComponents = 0;

  /// The subgraph of the cells with done[t] == 0; successors(t, out) appends t's successors.
  void Build(int64_t n, const std::vector<uint8_t>& done,
    const std::function<void(int32_t, std::vector<int32_t>&)>& successors);
  void StronglyConnectedComponents();
  /// Cells (tet ids) of components with more than one cell that no other component precedes.
  std::vector<int32_t> SourceComponentCells() const;
};

/**
 * True when every edge of the mesh boundary is shared by exactly two boundary
 * faces and is convex (the far vertex of one face lies on or behind the plane of
 * the other, within 1e-9 of the mesh size). tetFace[4 t + f] < 0 marks boundary.
 */
bool BoundaryIsLocallyConvex(const vtkTetraMesh* mesh, const std::vector<int32_t>& tetFace);

/// f(begin, end) over [0, n): with vtkSMPTools when threads are on and n reaches minParallel
/// (below it the threads cost more than they save), else in this thread.
template <typename F>
void ParallelFor(bool threads, vtkIdType n, vtkIdType minParallel, F&& f)
{
  if (threads && n >= minParallel)
  {
    vtkSMPTools::For(0, n, f);
  }
  else
  {
    f(0, n);
  }
}

} // namespace tv

#endif
