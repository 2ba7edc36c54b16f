// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvSortBench.h
 * @brief The visibility sort benchmark (`tetra-bench --sort`, DESIGN section 6).
 *
 * For each scene and each sort (`mpvo`: vtkMPVOVisibilitySort with NonConvex off,
 * `mpvonc`: with NonConvex on, `xmpvo`: vtkXMPVOVisibilitySort, `vtk-cell-center`:
 * VTK's vtkCellCenterDepthSort), the time of one sort (InitTraversal and every
 * GetNextCells batch, 1000 cells each as vtkProjectedTetrahedraMapper asks) is
 * measured on poses 1..frames of the scene's camera path, after a warm-up on pose 0
 * (which builds the sort's mesh), and the median is reported. The order of pose 1
 * is checked by tv::VisibilityOrderChecker when the mesh has at most
 * `checkLimit` tets (else "violations" is null): "violations" counts the
 * overlapping pairs in the wrong order plus cells missing or repeated, and
 * "overlapping_pairs" says how many pairs were checked. The brute-force check
 * costs minutes above ~100,000 tets (about 8 minutes for bluntfin on 2 busy cores).
 *
 * JSON: {"sorts": [{"scene", "sort", "ms_per_sort", "cells", "violations",
 * "cycles_found"}]}; our sorts also give "ms_per_sort_single_thread" (the same
 * sort with vtkSMPTools off) and "threads". vtkCellCenterDepthSort does not look
 * for cycles: its "cycles_found" is null.
 */
#ifndef tvSortBench_h
#define tvSortBench_h

#include "tvJson.h"

#include <string>
#include <vector>

class vtkUnstructuredGrid;
namespace tv
{
struct Scene;
}

/// Run the sort benchmark; writes jsonPath ("-" for stdout). Returns 0 on success.
int tvRunSortBench(const std::vector<std::string>& scenes, int frames, const std::string& jsonPath,
  long checkLimit = 60000);

/**
 * The rows of one scene (one per sort, as in tvRunSortBench's "sorts") for the tets of `grid`
 * (the scene's grid, or the tetrahedral grid the mappers render) on the scene's poses.
 * singleThreadTimes: also time our sorts with vtkSMPTools off.
 */
nlohmann::json tvSortBenchScene(const tv::Scene& scene, vtkUnstructuredGrid* grid, int frames,
  long checkLimit, bool singleThreadTimes);

/// The sort names the benchmark knows.
std::vector<std::string> tvSortBenchSortNames();

#endif
