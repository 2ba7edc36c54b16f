// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraVolumeMapper
 * @brief   the tetrahedral volume mapper a user picks: GPU ray casting, or cell projection
 *
 * Renders a vtkUnstructuredGrid (or a composite of them, as ParaView hands
 * over) with the best method this GL and this mesh allow:
 *
 * 1. Input: a composite input (vtkMultiBlockDataSet, vtkPartitionedDataSet...)
 *    is merged into one grid (vtkAppendFilter, coincident points merged), so
 *    that the walk and the visibility order cross block boundaries; it is
 *    re-merged only when the input changes.
 * 2. Method (SetMethod): Auto (default) takes vtkOpenGLTetraRayCastMapper
 *    (Weiler et al. 2003) where it can run, and falls back to cell projection
 *    where it cannot: a GL without the features it needs, a mesh over the GL's
 *    buffer limits, a walk that hit its step bound on the previous frame, or
 *    isosurfaces asked for (SetIsoSurfaceMode, the property's
 *    vtkVolumeProperty::GetIsoSurfaceValues: the ray caster draws no
 *    isosurfaces, the cell projection does), or a previous frame whose rays
 *    crossed more than the ray caster's MaxLayers boundary layers, or, before
 *    the first frame of a mesh without overlapping tets, more than MaxLayers
 *    layers estimated along the view (vtkOpenGLTetraRayCastMapper::
 *    EstimateLayers: boundary faces entered by 16 x 16 sample rays; the walk's
 *    cost grows with the layers, cell projection's does not). A mesh
 *    whose report has overlapping tets (vtkTetraMesh::HasOverlaps, folded
 *    faces) keeps ray casting, which then peels in entry order and agrees
 *    with the reference; cell projection's visibility order of overlapping
 *    tets is not defined (measured rmse 0.0087 on the crumpled scene), so it
 *    is not the choice there. The mesh's inverted and overlapping counts and
 *    the mode are logged once per mesh.
 *    The reason is logged once (vtkWarningMacro) and kept
 *    (GetLastFallbackReason). The fallback is vtkOpenGLCellProjectionMapper
 *    (GPU cell projection in visibility order) when the module has it, VTK's
 *    vtkProjectedTetrahedraMapper in vtkXMPVOVisibilitySort order otherwise.
 * 3. Integration (SetIntegrationMode, passed to the GPU mappers): Auto
 *    (default) resolves to Constant when the transfer function is constant
 *    over the data range and Exact otherwise; with SetIntegrationTolerance(t > 0),
 *    to the cheapest mode whose estimated image error is <= t
 *    (vtkTetraIntegrationModeSelector).
 *
 * 4. Blend modes (SetBlendMode, vtkVolumeMapper::BlendModes 0 to 4, the meaning of
 *    vtkGPUVolumeRayCastMapper on image data): the ray caster draws them all; cell
 *    projection only composite. A frame in another mode that the ray caster cannot draw
 *    (any of the fallbacks above) goes to vtkTetraCPURayCastMapper, which draws them all,
 *    exactly; with SetMethod(CellProjection) or isosurfaces such a frame draws nothing and
 *    reports the mode as unsupported.
 *
 * A transfer-function edit re-renders without any table rebuild (Exact mode
 * integrates the nodes directly).
 */
#ifndef vtkTetraVolumeMapper_h
#define vtkTetraVolumeMapper_h

#include "vtkOpenGLTetraRayCastMapper.h" // for vtkSmartPointer member
#include "vtkTetraCPURayCastMapper.h"    // for vtkSmartPointer member
#include "vtkSmartPointer.h"
#include "vtkTetraVolumeModule.h" // for export macro
#include "vtkUnstructuredGrid.h"  // for vtkSmartPointer member
#include "vtkUnstructuredGridVolumeMapper.h"

#include <string>

class vtkFloatArray;

class VTKTETRAVOLUME_EXPORT vtkTetraVolumeMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkTetraVolumeMapper* New();
  vtkTypeMacro(vtkTetraVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The input: a vtkUnstructuredGrid, or a composite data set of them.
  using Superclass::SetInputData;
  void SetInputData(vtkDataObject* input) { this->SetInputDataInternal(0, input); }
  ///@}

  enum Methods
  {
    Auto = 0,          ///< ray casting where it can run, cell projection otherwise
    RayCast = 1,       ///< vtkOpenGLTetraRayCastMapper only
    CellProjection = 2, ///< the cell-projection fallback only
    CPURayCast = 3      ///< vtkTetraCPURayCastMapper (what Auto falls back to for a blend mode)
  };

  enum FallbackReasons
  {
    NoFallback = 0,
    MissingGLFeatures = 1, ///< the GL lacks what the ray caster needs
    BufferLimits = 2,      ///< the mesh exceeds the GL's buffer-texture limits
    StepBound = 3,         ///< the ray caster's walk hit its step bound on the previous frame
    Requested = 4,         ///< SetMethod(CellProjection)
    IsoSurfaces = 5,       ///< isosurfaces were asked for, which only cell projection draws
    LayerBound = 6         ///< rays crossed more than the ray caster's MaxLayers boundary layers
  };

  ///@{
  /// The method (default Auto).
  vtkSetClampMacro(Method, int, Auto, CPURayCast);
  vtkGetMacro(Method, int);
  ///@}

  ///@{
  /// Integration mode of the GPU mappers (vtkTetraGPUVolumeMapper::IntegrationModes; default Auto).
  vtkSetClampMacro(IntegrationMode, int, 0, 4);
  vtkGetMacro(IntegrationMode, int);
  ///@}

  ///@{
  /**
   * Isosurfaces of the property's isovalues (vtkOpenGLCellProjectionMapper::
   * IsoSurfaceModes: 0 off (default), 1 with the volume, 2 alone); anything but
   * off renders by cell projection.
   */
  vtkSetClampMacro(IsoSurfaceMode, int, 0, 2);
  vtkGetMacro(IsoSurfaceMode, int);
  ///@}

  ///@{
  /// Image error Auto integration may accept (vtkTetraGPUVolumeMapper::SetIntegrationTolerance;
  /// default 0 = off: Constant for a constant TF, Exact otherwise).
  vtkSetClampMacro(IntegrationTolerance, double, 0.0, 1.0);
  vtkGetMacro(IntegrationTolerance, double);
  ///@}

  ///@{
  /// The scalar range the GPU mappers build the transfer function over, in place of the
  /// input's (vtkTetraGPUVolumeMapper::SetScalarRangeOverride; unset by default).
  void SetScalarRangeOverride(double lo, double hi);
  void ClearScalarRangeOverride();
  bool GetScalarRangeOverride(double range[2]) const;
  ///@}

  /// The method the last frame used (RayCast, CellProjection or CPURayCast; Auto before any
  /// frame or when the frame drew nothing).
  vtkGetMacro(LastMethod, int);

  /// Why the last frame did not ray cast (NoFallback when it did).
  vtkGetMacro(LastFallbackReasonCode, int);
  const std::string& GetLastFallbackReason() const { return this->LastFallbackReason; }

  ///@{
  /// Keep a float copy of each frame (see vtkTetraGPUVolumeMapper; GPU mappers only).
  vtkSetMacro(CaptureFloatImage, bool);
  vtkGetMacro(CaptureFloatImage, bool);
  vtkBooleanMacro(CaptureFloatImage, bool);
  ///@}
  /// The float image of the last frame; false when the method that drew it has none.
  bool GetLastFloatImage(vtkFloatArray* rgba, int size[2]) const;
  /// Read the last ray-cast frame's float image back now (see vtkOpenGLTetraRayCastMapper).
  bool ReadBackLastFloatImage();

  ///@{
  /// Testing hooks: act as if the GL lacked the ray caster's features (MissingGLFeatures;
  /// NoFallback: off), or had this buffer-texture limit. (A step-bound fallback is tested
  /// for real, with GetRayCastMapper()->SetMaxStepsPerRay.)
  vtkSetMacro(ForceFallbackReasonForTesting, int);
  vtkGetMacro(ForceFallbackReasonForTesting, int);
  void SetMaxTextureBufferSizeForTesting(long long texels);
  ///@}

  /// The mappers behind it (for their own settings and statistics).
  vtkOpenGLTetraRayCastMapper* GetRayCastMapper() const { return this->RayCaster; }
  vtkUnstructuredGridVolumeMapper* GetCellProjectionMapper() const { return this->Projector; }

  /// The grid that was rendered (the input, or the merged blocks).
  vtkUnstructuredGrid* GetRenderedGrid() const { return this->Merged; }

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  /// Bounds of the input (composite inputs included).
  double* GetBounds() override;
  using Superclass::GetBounds;

protected:
  vtkTetraVolumeMapper();
  ~vtkTetraVolumeMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

  /// The input as one unstructured grid (merged when composite); nullptr when none.
  vtkUnstructuredGridBase* PrepareGrid();
  void ForwardSettings(vtkUnstructuredGridVolumeMapper* m, vtkUnstructuredGridBase* grid);
  void Fallback(int code, const std::string& why);
  /// A frame the ray caster does not draw, in a blend mode cell projection lacks (see above).
  void RenderBlendModeFallback(vtkRenderer* ren, vtkVolume* vol, vtkUnstructuredGridBase* grid);

  int Method = Auto;
  int IntegrationMode = 0;
  int IsoSurfaceMode = 0;
  double IntegrationTolerance = 0.0;
  bool HasScalarRangeOverride = false;
  double ScalarRangeOverride[2] = { 0.0, 1.0 };
  int LastMethod = Auto;
  int LastFallbackReasonCode = NoFallback;
  std::string LastFallbackReason;
  std::string LastWarnedReason;
  bool LayerBoundSeen = false; // set with StepBoundGrid / StepBoundGridTime
  int LayersSeen = 0;
  int LayerEstimate = -1; // boundary layers estimated before the first frame of a mesh
  std::string LayerBoundReason; // why LayerBoundSeen, when the estimate set it
  vtkUnstructuredGridBase* EstimateGrid = nullptr;
  vtkMTimeType EstimateGridTime = 0;
  std::string LastMeshNote;
  bool StepBoundSeen = false;
  long long StepBoundHitsSeen = 0;
  vtkUnstructuredGridBase* StepBoundGrid = nullptr;
  vtkMTimeType StepBoundGridTime = 0;
  bool CaptureFloatImage = false;
  int ForceFallbackReasonForTesting = NoFallback;
  vtkMTimeType MergedInputTime = 0;
  vtkDataObject* MergedInput = nullptr;

  vtkSmartPointer<vtkOpenGLTetraRayCastMapper> RayCaster;
  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> Projector;
  vtkSmartPointer<vtkTetraCPURayCastMapper> CPURayCaster;
  vtkSmartPointer<vtkUnstructuredGrid> Merged;

private:
  vtkTetraVolumeMapper(const vtkTetraVolumeMapper&) = delete;
  void operator=(const vtkTetraVolumeMapper&) = delete;
};

#endif
