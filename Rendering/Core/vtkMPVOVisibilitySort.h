// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMPVOVisibilitySort
 * @brief   visibility order of a tetrahedral mesh by MPVO / MPVONC (Williams 1992)
 *
 * P. L. Williams, "Visibility ordering meshed polyhedra", ACM Transactions on
 * Graphics 11(2), 1992. A vtkVisibilitySort, so it plugs into
 * vtkProjectedTetrahedraMapper::SetVisibilitySort as well as into the module's
 * cell projection mapper.
 *
 * Steps:
 * 1. Per mesh (cached by the input's MTime): a vtkTetraMesh (face neighbours),
 *    the list of interior faces with their planes (double), the interior face
 *    of each tet face, and whether the boundary is convex (one connected
 *    component whose boundary is locally convex at every edge).
 * 2. Per view (skipped when neither the eye, in object space, nor the mesh
 *    changed): each interior face is directed by the side of its plane the
 *    viewpoint lies on: perspective sign(n.e - d), parallel sign(-n.v) (one pass
 *    over the faces, vtkSMPTools). Edge-on faces (sign 0) give no constraint.
 *    Each tet's in-degree (neighbours behind it) is gathered in a second pass.
 * 3. A topological sort of that DAG by Kahn's algorithm: O(n), no comparison
 *    sort. Released cells go on a stack (depth first, as Williams' DFS), and a
 *    new source is taken only when the stack is empty.
 *    - MPVO: sources in cell order. Exact for convex acyclic meshes.
 *    - MPVONC (Williams' heuristic for non-convex meshes): the sources are
 *      seeded in order of depth, farthest first: key = largest distance from
 *      the eye (perspective) or depth along the view (parallel) of the
 *      centroids of the source's back-facing boundary faces (its centroid when
 *      it has none). O(b log b) for b boundary faces.
 *    NonConvex: -1 (default) picks MPVONC when the mesh is not convex, 0 MPVO,
 *    1 MPVONC.
 * 4. Cycles: when Kahn's algorithm stalls with cells left, every cell left
 *    lies on or behind a cycle. The strongly connected components of the cells
 *    left are found (Tarjan); the cells of source components (no cell outside
 *    the component must precede them) are candidates, and the candidate whose
 *    centroid is farthest from the eye is emitted, which breaks one of its
 *    cycles by violating a constraint inside the component only; the sort
 *    goes on. The first time a mesh shows cycles one warning names the number
 *    of components and of tets in them. Every cell is emitted exactly once.
 *
 * The order is built completely in InitTraversal (back to front);
 * GetNextCells hands it out in batches of MaxCellsReturned in the requested
 * Direction, except at the start of each traversal: there the cells come one
 * per batch until one has been handed out that a projected-tetrahedra mapper
 * surely draws (all four vertices between the near and far planes of the
 * camera's clipping range, one of them in the central quarter of the view
 * angle, or half of the parallel scale, and a projection of non-zero area),
 * at most GetNumberOfLeadBatches() (16) such batches. Why: VTK 9.2's
 * vtkOpenGLProjectedTetrahedraMapper sets up its vertex attributes only once
 * a batch with triangles has been uploaded, so the first such batch of a new
 * mapper's first frame is not drawn. With batches of 1000 that was a block of
 * 1000 tets missing from the first image (a dark column with a streak at its
 * edge: an exact order goes depth first, so its first 1000 tets reach from the
 * back to the front); with a first batch of one cell only that tet, the
 * farthest, is missing from that one image, and nothing from later images.
 * vtkCellCenterDepthSort keeps losing its 1000 farthest tets from a new
 * mapper's first image (TestVisibilitySortInVTKMapper,
 * VTKMapperDropsItsFirstBatchOnce). The ids are the input's cell ids. Input
 * with non-tetrahedral 3D cells is refused with an error (VTK's projected
 * tetrahedra mapper renders tetrahedra only); cells of lower dimension are
 * skipped.
 *
 * Limits: MPVO is exact only for convex meshes whose "behind" relation has no
 * cycle (true of Delaunay meshes) and no flat (zero-volume) tets, whose faces
 * give no usable direction. MPVONC is a heuristic: two pieces that are
 * not connected through the mesh come out in the order of their boundary
 * faces' centroids, which is wrong when a large, slanted boundary face has its
 * centroid behind a cell that it covers on screen (see TestVisibilitySort,
 * MPVONCFailsOnSlantedFace). vtkXMPVOVisibilitySort is exact for those.
 */
#ifndef vtkMPVOVisibilitySort_h
#define vtkMPVOVisibilitySort_h

#include "vtkIdTypeArray.h" // for vtkNew member
#include "vtkNew.h"
#include "vtkSmartPointer.h"          // for the external mesh
#include "vtkTetraMesh.h"             // for vtkNew member
#include "vtkTetraVolumeCoreModule.h" // for export macro
#include "vtkVisibilitySort.h"

#include <cstdint>
#include <vector>

class VTKTETRAVOLUMECORE_EXPORT vtkMPVOVisibilitySort : public vtkVisibilitySort
{
public:
  static vtkMPVOVisibilitySort* New();
  vtkTypeMacro(vtkMPVOVisibilitySort, vtkVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void InitTraversal() override;
  vtkIdTypeArray* GetNextCells() override;

  ///@{
  /// -1: automatic (MPVONC when the mesh is not convex, the default), 0: MPVO, 1: MPVONC.
  vtkSetClampMacro(NonConvex, int, -1, 1);
  vtkGetMacro(NonConvex, int);
  void SetNonConvexToAuto() { this->SetNonConvex(-1); }
  void SetNonConvexOff() { this->SetNonConvex(0); }
  void SetNonConvexOn() { this->SetNonConvex(1); }
  ///@}

  /// Multithread the per-view passes with vtkSMPTools (default on).
  vtkSetMacro(UseThreads, bool);
  vtkGetMacro(UseThreads, bool);
  vtkBooleanMacro(UseThreads, bool);

  ///@{
  /// About the last InitTraversal.
  /// Whether the mesh is convex (one component, locally convex boundary).
  bool GetMeshIsConvex() const { return this->MeshConvex; }
  /// Whether the depth-seeded (MPVONC) traversal was used.
  bool GetUsedNonConvexSeeding() const { return this->UsedSeeding; }
  /// Strongly connected components of the "behind" relation with more than one cell.
  vtkIdType GetNumberOfCyclesFound() const { return this->CyclesFound; }
  /// Tets in those components.
  vtkIdType GetNumberOfCellsInCycles() const { return this->CellsInCycles; }
  /// Those tets, as input cell ids.
  const std::vector<vtkIdType>& GetCellsInCycles() const { return this->CycleCells; }
  /// Cells emitted ahead of a predecessor to break a cycle.
  vtkIdType GetNumberOfCycleBreaks() const { return this->CycleBreaks; }
  /// How many times the order was computed (a view or mesh change), for tests.
  vtkIdType GetNumberOfSorts() const { return this->SortCount; }
  /// The order, back to front, as input cell ids (valid after InitTraversal).
  const std::vector<vtkIdType>& GetOrder() const { return this->Order; }
  /// The mesh the order was computed on.
  vtkTetraMesh* GetMesh();
  ///@}

  /**
   * Sort the tets of a model that is already built instead of building one from the
   * input. Its tets must be the input's cells in order, as for the grid of
   * vtkTetraMesh::GetTetrahedralGrid. The per-mesh data (interior face planes, convexity)
   * are then rebuilt only when the model's topology changes (vtkTetraMesh::GetTopologyTime),
   * not on a new scalar field or time step. nullptr (the default): the sort builds its own
   * model from the input.
   */
  void SetMesh(vtkTetraMesh* mesh);

  /// Most one-cell batches at the start of a traversal (see the class notes).
  static constexpr vtkIdType GetNumberOfLeadBatches() { return 16; }

protected:
  vtkMPVOVisibilitySort();
  ~vtkMPVOVisibilitySort() override;

  /// Rebuild the per-mesh data when the input changed; false on bad input.
  bool UpdateMesh();
  /// Build the model from the input (no SetMesh); false on bad input.
  bool BuildOwnMesh();
  /// The interior face planes and the convexity of this->Mesh.
  void BuildFaceData();
  /// Eye in object space (perspective) or direction of projection (parallel).
  bool ComputeViewKey(double key[3], bool& parallel);
  void Sort();
  void ComputeConvexity();
  /// Whether VTK's projected tetrahedra mapper surely draws this tet in the current view.
  bool SurelyDrawn(int32_t tet) const;
  void SeedSources(std::vector<int32_t>& seeds);
  int32_t BreakCycle();
  double CentroidDepth(int32_t tet) const;
  /// Larger is farther: squared distance to the eye, or depth along the view.
  double Depth(const double x[3]) const;

  /**
   * Subclass hook: extra "must come before" edges for this view (tet a before
   * tet b, back to front) into ExtraOffsets/ExtraTargets (CSR by a). The base
   * adds none.
   */
  virtual void AddViewConstraints() {}

  // Successors (back to front) of tet t: call f(u) for each.
  template <typename F>
  void ForEachSuccessor(int32_t t, F&& f) const;

  int NonConvex = -1;
  bool UseThreads = true;

  vtkNew<vtkTetraMesh> OwnMesh;
  vtkSmartPointer<vtkTetraMesh> ExternalMesh; // SetMesh
  vtkTetraMesh* Mesh = nullptr;               // the one sorted: OwnMesh or ExternalMesh
  vtkMTimeType ExternalTopologyTime = 0;
  vtkDataSet* LastInput = nullptr;
  vtkMTimeType LastInputMTime = 0;
  bool MeshValid = false;
  bool MeshConvex = false;
  bool WarnedCycles = false;
  std::vector<vtkIdType> InputId; // tet -> input cell id (empty: identity)

  // Per mesh: interior faces (a = tet whose outward normal is stored, b = neighbour).
  std::vector<double> FacePlane; // 4 per interior face: n, d
  std::vector<int32_t> TetFace;  // 4 per tet: (face << 1) | (tet is b), -1 boundary

  // Per view.
  bool ViewParallel = false;
  double ViewKey[3] = { 0, 0, 0 };
  double ViewEye[3] = { 0, 0, 0 };      // object space
  double ViewForward[3] = { 0, 0, -1 }; // object space, unit
  int LastNonConvex = -2;
  bool HaveView = false;
  std::vector<int8_t> FaceSign;  // sign of n.e - d per interior face (eye side of a's plane)
  std::vector<int32_t> InDegree; // back to front
  std::vector<uint8_t> Done;
  std::vector<int32_t> TetOrder;     // back to front, tet ids
  std::vector<vtkIdType> Order;      // back to front, input ids
  std::vector<int64_t> ExtraOffsets; // CSR of the subclass's constraints (empty: none)
  std::vector<int32_t> ExtraTargets;
  std::vector<int32_t> CycleCandidates;
  std::vector<vtkIdType> CycleCells;
  size_t NextCandidate = 0;
  bool UsedSeeding = false;
  vtkIdType CyclesFound = 0;
  vtkIdType CellsInCycles = 0;
  vtkIdType CycleBreaks = 0;
  vtkIdType SortCount = 0;

  vtkIdType Cursor = 0;
  bool LeadDone = false; // a cell that is surely drawn was handed out in this traversal
  vtkNew<vtkIdTypeArray> Cells;

private:
  vtkMPVOVisibilitySort(const vtkMPVOVisibilitySort&) = delete;
  void operator=(const vtkMPVOVisibilitySort&) = delete;
};

#endif
