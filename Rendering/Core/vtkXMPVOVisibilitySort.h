// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkXMPVOVisibilitySort
 * @brief   exact visibility order of non-convex acyclic tetrahedral meshes (XMPVO)
 *
 * C. T. Silva, J. S. B. Mitchell, P. L. Williams, "An exact interactive time
 * visibility ordering algorithm for polyhedral cell complexes", IEEE Symposium
 * on Volume Visualization 1998. MPVO (vtkMPVOVisibilitySort, Williams 1992)
 * orders cells that touch through a face; in a non-convex mesh (or one made of
 * several pieces) a ray can leave the mesh and enter it again, and the cells on
 * either side of that gap are not related by any face. XMPVO adds exactly
 * those relations, found from the projected boundary faces.
 *
 * What this class implements, per view (object space):
 * 1. The MPVO face directions and in-degrees (the superclass).
 * 2. The boundary faces are split into entry faces (front-facing: the eye on
 *    the outer side of the plane) and exit faces (back-facing); edge-on faces
 *    are dropped. Each is projected to the screen plane (perspective: central
 *    projection from the eye; parallel: along the view direction).
 * 3. The entry faces are binned in a screen grid of about sqrt(#entry) by
 *    sqrt(#entry) cells (their projected bounding boxes). For each exit face
 *    (in parallel, vtkSMPTools) the entry faces of the bins its box covers are
 *    tested: a pair is tested once (in the bin of the low corner of the boxes'
 *    overlap), their projected triangles are intersected (convex clipping), and
 *    when the intersection has an area above 1e-9 of the smaller triangle,
 *    which face is nearer is decided by their planes where one separates them
 *    (Newell's tests: the entry face wholly beyond the exit face's plane, or
 *    the exit face wholly on the eye's side of the entry face's plane; robust
 *    for the thin, nearly edge-on faces of boundary layers), else by the ray
 *    through the overlap's centroid. When the entry face is behind the exit
 *    face (or coplanar with it, a crack), the entry face's tet must come
 *    before the exit face's tet (back to front): one more DAG edge.
 *    Every ray that leaves the mesh through an exit face and enters again
 *    through an entry face gives such an edge, so with the face edges every
 *    pair of cells met along any ray is ordered (transitively): the order is
 *    exact for acyclic meshes, convex or not, and for sets of disjoint meshes.
 *    This replaces the paper's sweep over the projected faces by a grid search
 *    with the same result (the pairs of overlapping exit/entry faces); its cost
 *    is about b log b + (overlapping pairs) for b boundary faces, not b^2.
 * 4. Kahn's algorithm over the face and boundary edges, the sources seeded by
 *    depth (MPVONC's rule, which only affects ties), cycles broken as in the
 *    superclass.
 *
 * A convex mesh (one component, locally convex boundary) has no exit/entry pair
 * and skips step 2-3.
 *
 * Limits: flat (zero-volume) tets give no usable face directions, so the order
 * through them is not guaranteed: on bluntfin (115 flat tets) the brute-force
 * checker finds 25 wrong pairs of 35.7 million at pose 1, every one between
 * two tets meeting at a vertex where flat tets meet. Perspective boundary faces that reach the
 * plane of the eye (a vertex at or behind it) are left out of step 3
 * (GetNumberOfSkippedBoundaryFaces); their cells are not visible in the image anyway unless the
 * camera is inside the mesh. Slivers of overlap below the area threshold give no edge. The order is
 * recomputed only when the eye (object space) moves.
 */
#ifndef vtkXMPVOVisibilitySort_h
#define vtkXMPVOVisibilitySort_h

#include "vtkMPVOVisibilitySort.h"

class VTKTETRAVOLUMECORE_EXPORT vtkXMPVOVisibilitySort : public vtkMPVOVisibilitySort
{
public:
  static vtkXMPVOVisibilitySort* New();
  vtkTypeMacro(vtkXMPVOVisibilitySort, vtkMPVOVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// About the last sort.
  vtkIdType GetNumberOfBoundaryConstraints() const { return this->BoundaryConstraints; }
  vtkIdType GetNumberOfSkippedBoundaryFaces() const { return this->SkippedFaces; }
  ///@}

protected:
  vtkXMPVOVisibilitySort();
  ~vtkXMPVOVisibilitySort() override;

  void AddViewConstraints() override;

  vtkIdType BoundaryConstraints = 0;
  vtkIdType SkippedFaces = 0;

private:
  vtkXMPVOVisibilitySort(const vtkXMPVOVisibilitySort&) = delete;
  void operator=(const vtkXMPVOVisibilitySort&) = delete;
};

#endif
