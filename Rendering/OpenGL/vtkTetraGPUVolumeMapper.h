// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraGPUVolumeMapper
 * @brief   what the GPU tetrahedral mappers share: input validation, mesh, transfer function
 *
 * The base of vtkOpenGLCellProjectionMapper and vtkOpenGLTetraRayCastMapper.
 * It validates the input in one place (PrepareInput): the vtkUnstructuredGrid
 * becomes a vtkTetraMesh with the scalars that the mapper's scalar mode /
 * array selection picks (as vtkUnstructuredGridVolumeMapper does), component
 * 0 of the vtkVolumeProperty becomes a vtkTetraTransferFunction (colour,
 * attenuation = opacity / unit distance); both are rebuilt only when their
 * sources change. A failure is reported once per cause with vtkErrorMacro and
 * kept in GetLastError(), and nothing is drawn.
 *
 * It also holds what both report: the integration mode, the tets the current
 * transfer function makes fully transparent (culled: attenuation 0 over the
 * tet's scalar range), the float image of the last frame for measurements,
 * and bytes per tet on the GPU and the host.
 */
#ifndef vtkTetraGPUVolumeMapper_h
#define vtkTetraGPUVolumeMapper_h

#include "vtkNew.h"
#include "vtkTetraVolumeOpenGLModule.h" // for export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <string>
#include <vector>

class vtkFloatArray;
class vtkTetraIntegrationModeSelector;
class vtkTetraMesh;
class vtkTetraTransferFunction;
namespace tv
{
namespace clip
{
struct Planes;
}
namespace shade
{
struct Model;
}
}

class VTKTETRAVOLUMEOPENGL_EXPORT vtkTetraGPUVolumeMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  vtkTypeMacro(vtkTetraGPUVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How a ray segment (s_front, s_back, length) is integrated (the values of tvModes.h, which the
  /// shaders share).
  enum IntegrationModes
  {
    Auto = 0,                 ///< the cheapest mode meeting IntegrationTolerance (see below)
    Constant = 1,             ///< colour and attenuation averaged at the segment's ends
    PreIntegrated = 2,        ///< Roettger et al. 2000 (s_f, s_b, l) table
    PartialPreIntegrated = 3, ///< Moreland & Angel 2004 psi table
    Exact = 4                 ///< split at every TF node, closed form per piece
  };

  ///@{
  /// Integration mode (default Exact).
  vtkSetClampMacro(IntegrationMode, int, Auto, Exact);
  vtkGetMacro(IntegrationMode, int);
  static const char* GetIntegrationModeAsString(int mode);
  ///@}

  /// The mode the last frame used (Auto resolved).
  vtkGetMacro(LastIntegrationMode, int);

  ///@{
  /**
   * The scalar range over which a transfer function that is not piecewise linear is
   * sampled, the pre-integration table spans and Auto tests for a constant TF, in place of
   * the input's own range (vtkTetraMesh::GetScalarRange). Unset by default. For a piece of a
   * larger data set rendered on its own (one rank of a parallel render), the whole data set's
   * range gives every piece the transfer function a render of the whole would use.
   * SetScalarRangeOverride refuses (with an error) a range that is not finite with lo <= hi.
   */
  void SetScalarRangeOverride(double lo, double hi);
  void ClearScalarRangeOverride();
  bool GetScalarRangeOverride(double range[2]) const;
  ///@}
  /// The range the transfer function is built over: the override, else the mesh's.
  const double* GetTransferFunctionRange() const;

  ///@{
  /**
   * Image error the Auto mode may accept (premultiplied RGBA, vtkTetraImageMetrics'
   * max_abs; default 0 = off). With 0, Auto is Constant when the TF is constant over the
   * data range and Exact otherwise. With a tolerance > 0, Auto is the cheapest mode in the
   * order Constant, PreIntegrated, PartialPreIntegrated, Exact whose estimated error on the
   * current TF and mesh is <= the tolerance (vtkTetraIntegrationModeSelector, which
   * documents the order and what the estimate bounds). The estimate is redone only when the
   * TF, the mesh or the tolerance changes.
   */
  vtkSetClampMacro(IntegrationTolerance, double, 0.0, 1.0);
  vtkGetMacro(IntegrationTolerance, double);
  ///@}

  /// The estimated image error of the mode Auto picked with a tolerance (-1: no estimate made).
  vtkGetMacro(LastEstimatedError, double);

  /// The estimator behind a tolerance (its per-mode estimates and cost; see its class).
  vtkTetraIntegrationModeSelector* GetIntegrationModeSelector() const { return this->Selector; }

  ///@{
  /// Keep a float copy of the volume's premultiplied RGBA image of each frame (default off).
  vtkSetMacro(CaptureFloatImage, bool);
  vtkGetMacro(CaptureFloatImage, bool);
  vtkBooleanMacro(CaptureFloatImage, bool);
  ///@}

  /**
   * The last captured frame: width x height RGBA floats, premultiplied, row 0
   * at the bottom, the volume alone (before it is blended into the window).
   * Returns false when nothing was captured.
   */
  bool GetLastFloatImage(vtkFloatArray* rgba, int size[2]) const;

  /// Why the last frame drew nothing (empty when it drew).
  const std::string& GetLastError() const { return this->LastError; }

  /// The mesh model of the current input (after a frame).
  vtkTetraMesh* GetMesh() const { return this->Mesh; }

  ///@{
  /// Tets skipped because the TF makes them fully transparent (last frame).
  vtkGetMacro(CulledTets, vtkIdType);
  ///@}

  /**
   * Whether this method draws a blend mode (vtkVolumeMapper::BlendModes: COMPOSITE 0,
   * MAXIMUM_INTENSITY 1, MINIMUM_INTENSITY 2, AVERAGE_INTENSITY 3, ADDITIVE 4; the meaning
   * is vtkGPUVolumeRayCastMapper's on image data, tvBlendModes.h). A frame whose
   * BlendMode is not supported draws nothing and reports "unsupported". Default: composite.
   */
  virtual bool SupportsBlendMode(int mode) const;

  /**
   * Whether this method shades the volume (vtkVolumeProperty::ShadeOn with the composite
   * blend; the model is tvShading.h's). One that does not draws the volume unshaded and
   * warns once. Default: false; cell projection, the GPU ray caster and the CPU ray caster
   * all shade (GetShading gives them the frame's model).
   */
  virtual bool SupportsShading() const { return false; }

  /// What to do with the property's isovalues (the values of tv::iso::Modes, tvModes.h; each
  /// mapper checks the mirror with tv::iso::Mirrors).
  enum IsoSurfaceModes
  {
    IsoSurfacesOff = 0,        ///< ignore them: the volume alone (default)
    IsoSurfacesWithVolume = 1, ///< the surfaces inside the volume
    IsoSurfacesOnly = 2        ///< the surfaces alone (vtkVolumeMapper::ISOSURFACE_BLEND)
  };

  ///@{
  /// Isosurface mode (IsoSurfaceModes, default IsoSurfacesOff).
  vtkSetClampMacro(IsoSurfaceMode, int, IsoSurfacesOff, IsoSurfacesOnly);
  vtkGetMacro(IsoSurfaceMode, int);
  ///@}

  /// Isosurfaces the last frame drew.
  vtkGetMacro(LastIsoSurfaces, int);

  /// GPU bytes this mapper allocated for the mesh, per tet (last frame).
  virtual double GetGPUBytesPerTet() const = 0;
  /// Host bytes of the mesh model and this mapper's own per-tet data, per tet.
  virtual double GetHostBytesPerTet() const;

protected:
  vtkTetraGPUVolumeMapper();
  ~vtkTetraGPUVolumeMapper() override;

  /**
   * Validate and (re)build the mesh and the transfer function for this frame.
   * Returns false (error reported once, LastError set) when nothing can be drawn.
   */
  bool PrepareInput(vtkVolume* volume);

  /// Resolve Auto for the current TF over the mesh's scalar range (and the tolerance).
  int ResolveIntegrationMode();

  /**
   * Rebuild the culled set when the mesh or the TF changed; Visible[t] is 1
   * when tet t can contribute. Returns true when it was rebuilt.
   */
  bool UpdateVisibility();

  /// This frame's blend parameters: BlendMode, the unit distance, the TF's scalar range.
  void GetBlendParams(vtkVolume* volume, int& mode, double& unitDistance, double range[2]) const;

  /**
   * This frame's clipping planes (vtkAbstractMapper::ClippingPlanes, in world coordinates,
   * at most tv::clip::MaxPlanes = 6) in the frame of a method's rays: frameToWorld
   * (row-major 4x4) maps that frame's points to the world. False, with the error reported,
   * for more planes than that or a degenerate plane.
   */
  bool GetClipPlanes(const double frameToWorld[16], tv::clip::Planes& planes);

  /**
   * This frame's volume shading (tvShading.h): the property's Shade (composite blend only),
   * its coefficients and the renderer's lights, moved into the frame of a method's normals
   * (meshToWorld, row-major 4x4: that frame's points to the world). False, with the error
   * reported ("`who` cannot shade: ..."), for a positional light, more than
   * tv::shade::MaxLights lights or a matrix that is not a similarity.
   */
  bool GetShading(vtkRenderer* ren, vtkVolume* vol, const double meshToWorld[16], const char* who,
    tv::shade::Model& model);
  /// Report an error once per distinct message (a mapper renders every frame).
  void ReportError(const std::string& message);

  /// The mesh build (vtkTetraMesh::GetBuildTime) and transfer function that something
  /// derived from both (the culled set, Auto's estimate, per-cell colours) was made for.
  struct BuiltFor
  {
    vtkMTimeType Mesh = 0;
    vtkMTimeType TF = 0;
  };
  /// Whether b was made for this frame's mesh and transfer function.
  bool IsCurrent(const BuiltFor& b) const;
  /// Record that b is now made for this frame's mesh and transfer function.
  void MarkCurrent(BuiltFor& b) const;

  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<vtkTetraTransferFunction> TransferFunction;
  std::vector<unsigned char> Visible;
  vtkIdType CulledTets = 0;
  int IntegrationMode = Exact;
  int LastIntegrationMode = Exact;
  bool HasScalarRangeOverride = false;
  double ScalarRangeOverride[2] = { 0.0, 1.0 };
  vtkTimeStamp ScalarRangeOverrideTime;
  double IntegrationTolerance = 0.0;
  double LastEstimatedError = -1.0;
  vtkNew<vtkTetraIntegrationModeSelector> Selector;
  BuiltFor Selection;
  double SelectionTolerance = -1.0;
  int SelectedMode = Exact;
  bool CaptureFloatImage = false;
  std::vector<float> CapturedImage;
  int CapturedSize[2] = { 0, 0 };
  std::string LastError;
  std::string LastReportedError;
  bool WarnedShading = false; // the unsupported-shading warning was given
  int IsoSurfaceMode = IsoSurfacesOff;
  int LastIsoSurfaces = 0;
  vtkMTimeType TransferFunctionTime = 0;
  BuiltFor Visibility;

private:
  vtkTetraGPUVolumeMapper(const vtkTetraGPUVolumeMapper&) = delete;
  void operator=(const vtkTetraGPUVolumeMapper&) = delete;
};

#endif
