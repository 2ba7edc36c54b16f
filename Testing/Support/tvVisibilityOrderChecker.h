// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvVisibilityOrderChecker.h
 * @brief Brute-force check of a visibility order of tetrahedra (GL-free; tests, bench).
 *
 * For the current view, every pair of tets whose screen projections overlap
 * (the convex hulls of their projected vertices intersect with an area above
 * 1e-6 of the smaller hull; slivers along shared edges are not) is ordered by shooting the ray
 * through the centroid of the overlap region and comparing where the ray is inside each tet
 * (midpoints of the two parameter intervals; the intervals of two tets with disjoint interiors do
 * not overlap). A violation is a pair whose front tet comes before its back tet in a back-to-front
 * order. Candidate pairs come from a screen grid of the projected bounding boxes, so the cost is
 * the number of overlapping pairs, about n times the depth complexity; meant for meshes of up to
 * some tens of thousands of tets (MaxCells).
 *
 * Tets with a vertex at or behind the eye plane (perspective) are skipped and
 * counted, and so are flat tets (no volume, nothing to order: the degenerate
 * criterion of vtkTetraMesh). Non-tetrahedral cells are ignored.
 */
#ifndef tvVisibilityOrderChecker_h
#define tvVisibilityOrderChecker_h

#include "tvScreenGeometry.h"

#include "vtkType.h"

#include <cstdint>
#include <utility>
#include <vector>

class vtkCamera;
class vtkMatrix4x4;
class vtkUnstructuredGrid;

namespace tv
{

/// The world-space frame of a camera.
ViewFrame ViewFrameFromCamera(vtkCamera* camera);

struct OrderCheck
{
  bool Checked = false;         // false: too big, or no grid / camera
  int64_t Cells = 0;            // tetrahedra checked
  int64_t OverlappingPairs = 0; // pairs ordered by a ray
  int64_t Violations = 0;       // pairs in the wrong order
  int64_t Missing = 0;          // tets not in the order
  int64_t Duplicates = 0;       // ids given more than once (or out of range)
  int64_t Unresolved = 0;       // overlapping pairs the ray did not resolve
  int64_t SkippedCells = 0;     // tets crossing the eye plane
  int64_t DegenerateCells = 0;  // flat tets (no volume to order), left out
  std::vector<std::pair<vtkIdType, vtkIdType>> Examples; // (front, back) of some violations
};

class VisibilityOrderChecker
{
public:
  /// The mesh (its tetrahedra), optionally placed by a model matrix (object -> world).
  void SetGrid(vtkUnstructuredGrid* grid, vtkMatrix4x4* model = nullptr);
  /// The view; pairs are found again on the next Check.
  void SetCamera(vtkCamera* camera);
  /// Check an order of input cell ids, back to front (or front to back).
  OrderCheck Check(const std::vector<vtkIdType>& order, bool backToFront = true);

  /// The overlapping pairs of the view as (front, back) input cell ids.
  std::vector<std::pair<vtkIdType, vtkIdType>> GetFrontBackPairs();

  int64_t MaxCells = 60000;
  /// A tet with |6 V| / (longest edge)^3 below this is flat and left out (as vtkTetraMesh).
  double DegenerateTolerance = 1e-10;

private:
  void FindPairs();
  // Project the tets (their hulls, areas and boxes; Skip when behind the eye) and the box
  // of all of them.
  void ProjectTets(double box[4]);

  struct Tet
  {
    vtkIdType Id;
    double Plane[4][4]; // outward n, d (world)
    double Hull[8];
    int HullSize;
    double Area2;
    double Box[4];
    bool Skip;
  };
  std::vector<Tet> Tets;
  std::vector<double> World; // 12 per tet
  vtkIdType InputCells = 0;
  ViewFrame Frame;
  bool HaveCamera = false;
  bool PairsValid = false;
  int64_t Skipped = 0;
  int64_t Degenerate = 0;
  int64_t UnresolvedPairs = 0;
  std::vector<std::pair<int32_t, int32_t>> FrontBack; // (front, back) indices into Tets
  std::vector<int32_t> BinItems;
};

} // namespace tv

#endif
