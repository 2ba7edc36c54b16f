// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraMesh
 * @brief   compact tetrahedral topology of a vtkUnstructuredGrid, with a validation report
 *
 * The mesh model every method of the module stands on, built in O(n) from a
 * vtkDataSet (normally a vtkUnstructuredGrid of tetrahedra):
 *
 * 1. Input is validated in one place (Build): every cell's point ids in range,
 *    coordinates finite, the scalar array present with a usable component.
 *    Non-tetrahedral 3D cells (hexahedra, wedges, pyramids, quadratic and
 *    Lagrange cells) are tetrahedralized with vtkDataSetTriangleFilter, as
 *    ParaView's volume representation does, with a warning naming the kinds;
 *    VTK_POLYHEDRON cells are split from their face streams (tvPolyhedronSplit.h:
 *    VTK's own split is their convex hull), one with a bad face stream (an id out
 *    of range, an open surface, not star-shaped) is dropped with a warning naming
 *    it; 0D, 1D and 2D cells are dropped with a warning; the volume is never
 *    dropped because of one bad cell.
 * 2. Each tet is stored as 4 point ids, oriented positively (inverted tets are
 *    fixed and counted); face i is the face opposite vertex i, with the
 *    outward winding of FaceVertex.
 * 3. Face neighbours: the faces are bucketed by their smallest point id (a
 *    counting sort, O(n)) and matched inside each small bucket; -1 marks a
 *    boundary face. A face shared by more than two tets is non-manifold: the
 *    first two on opposite sides of it are paired, the rest become boundary,
 *    and it is reported.
 *    A face whose two tets lie on the same side of it is folded (a deformed
 *    mesh whose nodes moved across their neighbours: the two tets overlap
 *    near it). The ray does not pass from one to the other there, so a
 *    folded face is not a connection: both sides become boundary faces, the
 *    face is counted (FoldedFaces) and both tets are overlapping
 *    (OverlappingTets). A mesh with overlapping tets is rendered as the union
 *    of its tets with multiplicity (every tet its own medium, see
 *    vtkTetraReferenceRenderer): HasOverlaps() tells the renderers.
 * 4. The scalar selected as in vtkUnstructuredGridVolumeMapper (scalar mode,
 *    array name or id, vector mode) is copied as doubles; a per-tet gradient
 *    and offset (s(x) = g.x + g0) are stored in float, the exact ones are
 *    computed in double on request (GetTetGradient).
 *
 * Face planes are derived from the points on request (GetFacePlane), in double,
 * which keeps the stored model at 48 bytes per tet plus the points.
 */
#ifndef vtkTetraMesh_h
#define vtkTetraMesh_h

#include "vtkObject.h"
#include "vtkTetraVolumeCoreModule.h" // for export macro
#include "vtkTimeStamp.h"             // for BuildStamp
#include "vtkWrappingHints.h"         // for VTK_WRAPEXCLUDE

#include <cstdint>
#include <string>
#include <vector>

class vtkDataSet;
class vtkUnstructuredGrid;

class VTKTETRAVOLUMECORE_EXPORT vtkTetraMesh : public vtkObject
{
public:
  static vtkTetraMesh* New();
  vtkTypeMacro(vtkTetraMesh, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Vertices of face f (opposite vertex f), wound counter-clockwise seen from outside.
  static constexpr int FaceVertex[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };

  ///@{
  /**
   * Which scalars to use, as vtkAbstractMapper::GetScalars takes them:
   * ScalarMode (VTK_SCALAR_MODE_*), ArrayAccessMode (VTK_GET_ARRAY_BY_ID or
   * _BY_NAME), ArrayId, ArrayName. A multi-component array is reduced by
   * VectorMode (vtkScalarsToColors::MAGNITUDE or COMPONENT) and VectorComponent.
   */
  vtkSetMacro(ScalarMode, int);
  vtkGetMacro(ScalarMode, int);
  vtkSetMacro(ArrayAccessMode, int);
  vtkGetMacro(ArrayAccessMode, int);
  vtkSetMacro(ArrayId, int);
  vtkGetMacro(ArrayId, int);
  vtkSetStringMacro(ArrayName);
  vtkGetStringMacro(ArrayName);
  vtkSetMacro(VectorMode, int);
  vtkGetMacro(VectorMode, int);
  vtkSetMacro(VectorComponent, int);
  vtkGetMacro(VectorComponent, int);
  ///@}

  /// A tet whose |6 V| / (longest edge)^3 is below this is degenerate (default 1e-10).
  vtkSetMacro(DegenerateTolerance, double);
  vtkGetMacro(DegenerateTolerance, double);

  /**
   * A tet is flat when its smallest height (a vertex over the opposite face) is below this
   * fraction of the mesh's bounding-box diagonal (default 2^-20, about 1e-6): thinner than
   * what float coordinates of the mesh resolve, so a GPU's float face planes of it are
   * rounding noise. Degenerate tets are flat. The GPU mappers skip flat tets; the double
   * precision reference renders them.
   */
  vtkSetMacro(FlatTolerance, double);
  vtkGetMacro(FlatTolerance, double);

  /**
   * Build the model. Returns false (with vtkErrorMacro naming the cell, the
   * point or the array) when the input cannot be rendered at all; warnings
   * for what was fixed or dropped. A second call with an input whose MTime
   * has not changed (and the same settings) does nothing.
   */
  bool Build(vtkDataSet* input);

  ///@{
  /**
   * Treat the mesh as one whose tets may overlap even where no face is folded (default
   * off): parts that interpenetrate without sharing points, which the O(n) face matching
   * cannot see. The renderers then peel every boundary layer in the order rays enter them
   * (HasOverlaps()).
   */
  vtkSetMacro(AssumeOverlaps, bool);
  vtkGetMacro(AssumeOverlaps, bool);
  vtkBooleanMacro(AssumeOverlaps, bool);
  ///@}

  /// Whether tets of the model may overlap: folded faces were found, or AssumeOverlaps.
  bool HasOverlaps() const { return this->AssumeOverlaps || this->Info.OverlappingTets > 0; }

  /// Stamp of the last successful Build (changes whenever the model's data change).
  vtkMTimeType GetBuildTime() const { return this->BuildStamp.GetMTime(); }

  /**
   * Stamp of the last Build that changed the topology: the points, the tets, their
   * orientation, face neighbours, boundary and flat tets. A new scalar field on the same
   * cells (another array, or a time step of the same mesh, even in a new vtkUnstructuredGrid)
   * changes GetBuildTime only: Build then re-extracts the scalars and gradients and keeps
   * the rest, and whoever caches topology (face matching, boundary trees, sorts, GPU tet
   * buffers) keys it on this stamp. "The same cells" is decided by content: the extracted
   * points and tets (and the tolerances that shape the model) hash to the same 64-bit key.
   */
  vtkMTimeType GetTopologyTime() const { return this->TopologyStamp.GetMTime(); }

  /// Whether the last successful Build kept the previous topology (only the scalars changed).
  bool GetLastBuildKeptTopology() const { return this->KeptTopology; }

  /// True when Build would redo work for this input.
  bool NeedsRebuild(vtkDataSet* input) const;

  /// What Build found; counts plus the first offending id (-1 when none).
  struct Report
  {
    vtkIdType InputCells = 0;
    vtkIdType NonTetraCells = 0; // 3D cells that were tetrahedralized
    vtkIdType FirstNonTetraCell = -1;
    vtkIdType DroppedLowerDimCells = 0; // 0D/1D/2D cells dropped
    vtkIdType FirstDroppedCell = -1;
    std::string ConvertedCellKinds; // "2 vtkPolyhedron, 1 vtkQuadraticWedge"
    std::string DroppedCellKinds;   // "1 vtkTriangle, 3 vtkQuad"
    vtkIdType BadPolyhedra = 0;     // VTK_POLYHEDRON cells with an unusable face stream, dropped
    vtkIdType FirstBadPolyhedron = -1;
    std::string BadPolyhedronReason; // what is wrong with the first one
    vtkIdType DegenerateTets = 0;
    vtkIdType FirstDegenerateTet = -1;
    vtkIdType InvertedTets = 0; // fixed by swapping two vertices
    vtkIdType FirstInvertedTet = -1;
    vtkIdType NonManifoldFaces = 0;
    vtkIdType FirstNonManifoldTet = -1;
    vtkIdType FoldedFaces = 0; // both tets on the same side: made boundary on both sides
    vtkIdType FirstFoldedTet = -1;
    vtkIdType OverlappingTets = 0; // tets with a folded face
    vtkIdType UnusedPoints = 0;
    vtkIdType FirstUnusedPoint = -1;
    vtkIdType NaNScalars = 0;
    vtkIdType FirstNaNScalar = -1;
    vtkIdType BoundaryFaces = 0;
    std::string ScalarArray;         // name of the array used
    bool PointScalars = true;        // false: cell scalars
    bool IntegerCellScalars = false; // categorical candidates (material ids)
    std::string Summary() const;
  };
  const Report& GetReport() const { return this->Info; }
  /// The report as one line of text (for scripts and logs).
  std::string GetReportSummary() const { return this->Info.Summary(); }

  ///@{
  /// The model (valid after a successful Build).
  vtkIdType GetNumberOfTets() const { return static_cast<vtkIdType>(this->Tets.size() / 4); }
  vtkIdType GetNumberOfPoints() const { return static_cast<vtkIdType>(this->Points.size() / 3); }
  VTK_WRAPEXCLUDE const double* GetPoints() const { return this->Points.data(); }
  VTK_WRAPEXCLUDE const int32_t* GetTets() const { return this->Tets.data(); }
  VTK_WRAPEXCLUDE const int32_t* GetNeighbors() const { return this->Neighbors.data(); }
  /// Per point (HasPointScalars) or per tet; NaN marks a transparent value.
  VTK_WRAPEXCLUDE const double* GetScalars() const { return this->Scalars.data(); }
  bool HasPointScalars() const { return this->Info.PointScalars; }
  const double* GetScalarRange() const VTK_SIZEHINT(2) { return this->ScalarRange; }
  /// Per tet: gx, gy, gz, g0 in float (s(x) = g.x + g0).
  VTK_WRAPEXCLUDE const float* GetGradients() const { return this->Gradients.data(); }
  /// Boundary faces, as tet * 4 + face.
  const std::vector<int64_t>& GetBoundaryFaces() const { return this->Boundary; }
  /// The grid of tetrahedra the model was built from (the input, or its tetrahedralization).
  vtkUnstructuredGrid* GetTetrahedralGrid() const { return this->TetGrid; }
  ///@}

  ///@{
  /// Derived quantities, in double, from the points.
  void GetTetPoint(vtkIdType tet, int v, double x[3]) const;
  void GetFacePlane(vtkIdType tet, int face, double normal[3], double& offset) const;
  void GetTetGradient(vtkIdType tet, double g[3], double& g0) const;
  double GetTetSignedVolume(vtkIdType tet) const;
  void GetTetScalarRange(vtkIdType tet, double range[2]) const;
  void GetBounds(double bounds[6]) const;
  ///@}

  /// The flat tets (FlatTolerance), ascending: degenerate ones, which hold no segment of
  /// positive length, and ones thinner than float resolves, whose segments are that thin
  /// except for rays within that thickness of their plane.
  const std::vector<vtkIdType>& GetFlatTets() const { return this->FlatTetIds; }

  /// The longest tet edge (the longest segment a ray can have inside one tet).
  double GetLongestEdge() const { return this->LongestEdge; }

  /// Host bytes of the model divided by the tet count (what is allocated).
  double GetHostBytesPerTet() const;

protected:
  vtkTetraMesh();
  ~vtkTetraMesh() override;

  bool ExtractTets(vtkDataSet* input);
  bool ExtractScalars(vtkDataSet* input);
  /// Hash of the extracted points and tets and the settings that shape the topology.
  uint64_t ComputeTopologyKey() const;
  void OrientAndMeasure();
  void BuildNeighbors();
  /// Faces fa and fb (tet * 4 + face) hold the same points: -1 when their tets lie on
  /// opposite sides of it, +1 on the same side (folded), 0 when a tet is flat against it.
  int FaceSides(int64_t fa, int64_t fb) const;
  void BuildGradients();

  int ScalarMode;
  int ArrayAccessMode;
  int ArrayId = -1;
  char* ArrayName = nullptr;
  int VectorMode;
  int VectorComponent = 0;
  double DegenerateTolerance = 1e-10;
  double FlatTolerance = 1.0 / (1 << 20);
  bool AssumeOverlaps = false;
  std::vector<vtkIdType> FlatTetIds;

  std::vector<double> Points;
  std::vector<int32_t> Tets;
  std::vector<int32_t> Neighbors;
  std::vector<float> Gradients;
  std::vector<double> Scalars;
  std::vector<int64_t> Boundary;
  double ScalarRange[2] = { 0.0, 1.0 };
  double LongestEdge = 0.0;
  Report Info;
  vtkUnstructuredGrid* TetGrid = nullptr;

  vtkTimeStamp BuildStamp;
  vtkTimeStamp TopologyStamp;
  uint64_t TopologyKey = 0;
  bool KeptTopology = false;
  vtkDataSet* LastInput = nullptr;
  vtkMTimeType LastInputMTime = 0;
  vtkMTimeType LastSettingsMTime = 0;

private:
  vtkTetraMesh(const vtkTetraMesh&) = delete;
  void operator=(const vtkTetraMesh&) = delete;
};

#endif
