// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvPlaneSplit.h
 * @brief A conforming split of a tetrahedral mesh by axis-aligned planes.
 *
 * Each plane in turn cuts every tetrahedron it crosses into the two convex pieces on its
 * sides (a tetrahedron and a prism, two prisms, a tetrahedron and a pyramid, or two
 * tetrahedra), and each piece is cut into tetrahedra again, so that the split mesh
 * conforms: a face shared by two pieces, whether inside one cell or between neighbouring
 * cells, is cut into the same triangles on both sides.
 *
 * - A new point lies on an edge; it is keyed by the positions of the edge's two end points
 *   and computed from them in a fixed order, so every cell using the edge (on any process)
 *   gets the same point, bit for bit, and its coordinate along the plane's axis is exactly
 *   the plane's.
 * - Points are ordered by their positions (lexicographic x, y, z). A polygonal face (a quad
 *   on a cell's face or on the plane) is a fan from its smallest point, a rule that depends
 *   only on the face's points, not on the cell. A piece is the cone from its smallest point
 *   over the faces not through it; this is the rule of Dompierre, Labbé, Vallet and
 *   Camarero ("How to subdivide pyramids, prisms and hexahedra into tetrahedra", 8th
 *   International Meshing Roundtable, 1999), which always succeeds for prisms and pyramids
 *   because the order of the points is global.
 * - A point within `tolerance` of a plane counts as on it (no sliver tetrahedra); the
 *   classification depends on the point alone, so it too is the same in every cell.
 *
 * Point arrays are interpolated linearly at the new points (exact for a field linear in
 * each tetrahedron, the model every mapper renders), cell arrays are copied from the cell a
 * piece comes from. Because the keys are positions, meshes split separately (the pieces of
 * one mesh on several processes) conform with each other across their shared faces.
 */
#ifndef tvPlaneSplit_h
#define tvPlaneSplit_h

#include "vtkBoundingBox.h"
#include "vtkType.h"

#include <string>
#include <vector>

class vtkUnstructuredGrid;

namespace tv
{
/// The plane x[Axis] = Value.
struct AxisPlane
{
  int Axis = 0;
  double Value = 0.0;
};

/// The planes between the boxes of a partition of space (a kd-tree's leaves): every box
/// face that is not on the boundary of the boxes' union, each (axis, value) once, sorted.
std::vector<AxisPlane> InnerPlanes(const std::vector<vtkBoundingBox>& boxes);

/// Splits `in` (tetrahedra only) by `planes` into `out` (tetrahedra). Returns false with
/// `why` (a sentence naming the cell) when a cell is not a tetrahedron; `out` is then empty.
/// A tetrahedron of zero volume is kept whole. `tolerance` is an absolute distance.
bool SplitByAxisPlanes(vtkUnstructuredGrid* in, const std::vector<AxisPlane>& planes,
  double tolerance, vtkUnstructuredGrid* out, std::string& why);
}

#endif
