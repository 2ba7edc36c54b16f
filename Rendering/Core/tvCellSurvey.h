// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCellSurvey.h
 * @brief  vtkTetraMesh's first step (GL-free, private): the cells of an input sorted by kind,
 *         and the non-tetrahedral ones made tetrahedra.
 *
 * SurveyCells counts the cells by kind (tetrahedra, other 3D cells to convert, lower-dimension
 * cells to drop) and splits the polyhedra from their face streams (tvPolyhedronSplit.h);
 * TetrahedralCells keeps the 3D cells, the polyhedra as their tets with their apex points
 * added, and splits the other non-tetrahedral ones with VTK's conforming split
 * (TriangulateCells, vtkDataSetTriangleFilter).
 */
#ifndef tvCellSurvey_h
#define tvCellSurvey_h

#include "tvPolyhedronSplit.h"
#include "vtkSmartPointer.h"
#include "vtkTetraMesh.h"
#include "vtkType.h"

#include <map>
#include <string>
#include <vector>

class vtkDataSet;
class vtkUnstructuredGrid;

namespace tv
{
// The cells of an unstructured grid by kind: the non-tetrahedral 3D ones (converted), those
// of lower dimension (dropped), and the polyhedra split from their face streams.
struct CellSurvey
{
  vtkIdType NonTet = 0, Lower = 0, PolyPoints = 0;
  std::map<int, vtkIdType> Converted, Dropped;
  std::vector<PolyhedronSplit> Splits; // the good polyhedra, in cell order
  std::vector<vtkIdType> SplitCells;
};

/// "2 vtkPolyhedron, 1 vtkQuadraticWedge": how many cells of each type.
std::string CellKinds(const std::map<int, vtkIdType>& kinds);

/// Survey the cells of `ug` into `s` and the report's cell counts; false with `error` for a
/// cell that refers to a point out of range.
bool SurveyCells(
  vtkUnstructuredGrid* ug, CellSurvey& s, vtkTetraMesh::Report& info, std::string& error);

/// VTK's own conforming split of a data set into tetrahedra.
vtkSmartPointer<vtkUnstructuredGrid> TriangulateCells(vtkDataSet* input);

/// The 3D cells of `ug` (the polyhedra as their tets, with their apex points added), the
/// other non-tetrahedral ones split; badPolyhedra: the polyhedra left out.
vtkSmartPointer<vtkUnstructuredGrid> TetrahedralCells(
  vtkUnstructuredGrid* ug, const CellSurvey& s, vtkIdType badPolyhedra);
} // namespace tv

#endif
