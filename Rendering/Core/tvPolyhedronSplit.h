// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvPolyhedronSplit.h
 * @brief Tetrahedra of one VTK_POLYHEDRON cell from its face stream, with the checks first.
 *
 * VTK 9.2's vtkPolyhedron::Triangulate (what vtkDataSetTriangleFilter calls) is a Delaunay
 * tetrahedralization of the cell's points, i.e. of their convex hull: a non-convex polyhedron
 * gets tets outside it (an L-shaped prism of volume 3 comes out as 3.5), and a face stream
 * with an id out of range is read out of bounds. This split stands on the faces instead:
 *
 * 1. The face stream is checked: at least 4 faces of at least 3 points, every id in
 *    [0, number of points), the surface closed and consistently wound (every edge used by
 *    exactly two faces, once in each direction). A failure is a sentence naming the face,
 *    the id or the edge.
 * 2. Each face is cut into triangles that depend only on its cycle of ids (a convex face: a
 *    fan from its smallest id; another one: ear clipping read from that id), the same
 *    whichever of the two cells sharing the face cuts it, so neighbouring polyhedra stay
 *    conforming. The volume (divergence theorem over those triangles) fixes the
 *    orientation; a cell with no volume, or a face that folds over itself, is a failure.
 * 3. An apex from which every (apex, triangle) tet has positive volume is searched among
 *    the cell's smallest point id (no new point; the faces through it give no tets), the
 *    mean of its points and its centroid (one new point each). A convex cell takes the
 *    first; a star-shaped one (OpenFOAM's cells) one of the others. A cell star-shaped from
 *    none of them is a failure; its tets would overlap.
 *
 * The tets tile the cell exactly: their volumes sum to the divergence-theorem volume.
 */
#ifndef tvPolyhedronSplit_h
#define tvPolyhedronSplit_h

#include "vtkType.h"

#include <string>
#include <vector>

class vtkPoints;

namespace tv
{
struct PolyhedronSplit
{
  /// 4 point ids per tet; NewPoint marks the added apex.
  std::vector<vtkIdType> Tets;
  /// True when the apex is a new point (Apex = sum of Weights[i] * point Vertices[i]; the
  /// same weights interpolate the point data, exactly for an affine field).
  bool AddedPoint = false;
  double Apex[3] = { 0.0, 0.0, 0.0 };
  std::vector<vtkIdType> Vertices; // the cell's distinct point ids, ascending
  std::vector<double> Weights;     // of the apex, per vertex (sum 1)
  double Volume = 0.0;             // by the divergence theorem, positive
  static constexpr vtkIdType NewPoint = -1;
};

/// Splits the polyhedron whose face stream is `faces` (nfaces times: n, n point ids) over
/// `points`. Returns false with `why` (a sentence) when the stream is unusable.
bool SplitPolyhedron(vtkIdType nfaces, const vtkIdType* faces, vtkPoints* points,
  PolyhedronSplit& out, std::string& why);
}

#endif
