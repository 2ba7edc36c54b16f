// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvScenes.h
 * @brief The named scenes of the design (section 3), defined once for the
 *        benchmark, the demo and the image tests.
 *
 * A scene is a mesh, the scalar array to render, a volume property (colour
 * TF, opacity TF with real structure, unit distance), a camera path and an
 * image size. The TF recipe depends only on the array's values (its 5th to 95th percentile), so any
 * mesh file gets the same kind of TF (MakeMeshScene).
 */
#ifndef tvScenes_h
#define tvScenes_h

#include "vtkSmartPointer.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

class vtkAbstractVolumeMapper;
class vtkCamera;
class vtkDataObject;
class vtkDataSet;
class vtkDataArray;
class vtkPlaneCollection;
class vtkTetraMesh;
class vtkIdList;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

namespace tv
{

struct CameraPose
{
  double Position[3] = { 0, 0, 1 };
  double FocalPoint[3] = { 0, 0, 0 };
  double ViewUp[3] = { 0, 1, 0 };
  double ViewAngle = 30.0;
  bool Parallel = false;
  double ParallelScale = 1.0;
  double Near = 0.01, Far = 100.0; // clipping range
};

struct Scene
{
  std::string Name;
  std::string Description;
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  std::string Array; // scalar array (point data unless CellScalars)
  bool CellScalars = false;
  vtkSmartPointer<vtkVolumeProperty> Property;
  int Width = 512, Height = 512;
  // Camera path: an orbit about Center at Distance, starting at Azimuth0 (degrees).
  double Center[3] = { 0, 0, 0 };
  double Radius = 1.0;       // bounding-sphere radius of the mesh
  double Distance = 3.0;     // eye distance from Center
  double Elevation = 20.0;   // degrees
  double Azimuth0 = 30.0;    // degrees
  double AzimuthStep = 15.0; // degrees per frame
  bool Parallel = false;
  bool Inside = false;    // the eye stays inside the mesh (near plane small)
  int BlendMode = 0;      // vtkVolumeMapper::BlendModes (tv::blend::Mode); 0: composite
  int IsoSurfaceMode = 0; // tv::iso::Modes: the property's isovalues drawn (0: off)
  int Shading = 0;        // the property's ShadeOn (tvShading.h): 0 off, 1 flat normals, 2 smooth
  std::vector<CameraPose> Poses; // explicit poses (used instead of the orbit when set)
  // Clipping planes (world): origin and normal each; the normal points to the kept side.
  std::vector<std::array<double, 6>> ClipPlanes;

  /// Pose k of the path.
  CameraPose Pose(int k) const;
};

/// The standard scenes of the design, in order.
std::vector<std::string> StandardSceneNames();
/// The adversarial scenes of the stability suite.
std::vector<std::string> StabilitySceneNames();
/// The feature variants of the features suite (blend modes, clipping planes, isosurfaces,
/// shading: `<scene>-mip`, `-clip`, `-iso`, `-shade`).
std::vector<std::string> FeatureSceneNames();
/// Every scene the registry knows (standard, extra, stability and feature), less the large ones.
std::vector<std::string> AllSceneNames();
/// The large generated scenes (big10m: 10M tets), built only when named: in no list above.
std::vector<std::string> LargeSceneNames();

/// Build scene `name`; false with `error` set when it cannot be built.
bool MakeScene(const std::string& name, Scene& scene, std::string& error);

/// A scene from a mesh file (.vtu, .vtk, .node) with the TF recipe on `array`.
bool MakeMeshScene(
  const std::string& file, const std::string& array, Scene& scene, std::string& error);

/// The range the TF recipe spans for an array: from its 5th to its 95th percentile (of the
/// magnitude for a vector array; NaN and infinities left out), else its range.
void RecipeRange(vtkDataArray* a, double r[2]);

/// The TF recipe (several nodes and a narrow spike) over [lo, hi]; unit distance from the mesh
/// size.
vtkSmartPointer<vtkVolumeProperty> MakeRecipeProperty(double lo, double hi, double unitDistance);

/// Build `mesh` (vtkTetraMesh) from the scene's grid with the scene's array (point or cell
/// data, by name); false when the mesh rejects it (it reports why).
bool BuildSceneMesh(const Scene& scene, vtkTetraMesh* mesh);

/// The tets of a structured data set (or a multiblock of them) by vtkStructuredToTetrahedra.
vtkSmartPointer<vtkUnstructuredGrid> SplitToTetrahedra(vtkDataObject* structured);

/// Point scalars `name` = f(x) over the data set's points, made its active scalars.
void SetPointField(
  vtkDataSet* data, const char* name, const std::function<double(const double x[3])>& f);

/// Select the scene's array (point or cell data, by name) on a volume mapper.
void SelectSceneArray(const Scene& scene, vtkAbstractVolumeMapper* mapper);

/// The scene's clipping planes as a collection for SetClippingPlanes (null when it has none).
vtkSmartPointer<vtkPlaneCollection> MakeClipPlanes(const Scene& scene);

/// A perspective pose from `eye` towards `at` with the clipping range [near, far] (the
/// other fields at their defaults: view up +y, 30 degrees).
CameraPose LookAt(
  const std::array<double, 3>& eye, const std::array<double, 3>& at, double near, double far);

/// Set a VTK camera to a pose (including its clipping range).
void ApplyPose(const CameraPose& pose, vtkCamera* camera);

/// Fill the scene's framing (center, radius, distance) from its grid's bounds.
void FrameScene(Scene& scene);

/// The data folder (Testing/Data): $TETRAVOLUME_DATA_DIR when set, else the source tree's.
std::string DataDir();

/// The cache folder (TetGen meshes, reference images): $TETRAVOLUME_CACHE_DIR when set, else
/// the build's cache/.
std::string CacheDir();

/// Path of a data file shipped in Testing/Data (under DataDir()).
std::string DataFile(const std::string& relative);

/// Structured grids: (n+1)^3 points over [0,1]^3 with the analytic field, 6 tets per cube.
vtkSmartPointer<vtkUnstructuredGrid> MakeGridMesh(int n);

/// The centroid c of tet `cell` of `grid` (the mean of its first 4 points); its point ids in
/// `ids`.
void TetCentroid(vtkUnstructuredGrid* grid, vtkIdType cell, vtkIdList* ids, double c[3]);

/// A scene builder: fills the grid, array and property of a scene (see tvSceneBuilders.h).
using SceneBuilder = bool (*)(Scene&, std::string&);

} // namespace tv

#endif
