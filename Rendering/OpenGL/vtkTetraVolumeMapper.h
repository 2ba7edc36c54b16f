// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraVolumeMapper
 * @brief   the tetrahedral volume mapper a user picks: GPU ray casting, cell projection, or
 *          CPU ray casting
 *
 * Renders a vtkUnstructuredGrid (or a composite of them, as ParaView hands
 * over) with the best method this GL and this mesh allow:
 *
 * 1. Input: a composite input (vtkMultiBlockDataSet, vtkPartitionedDataSet...)
 *    is merged into one grid (vtkAppendFilter, coincident points merged), so
 *    that the walk and the visibility order cross block boundaries; it is
 *    re-merged only when the input changes.
 * 2. Method (SetMethod): Auto (default), on a GPU (see 3 for the CPU ray caster), takes
 *    vtkOpenGLTetraRayCastMapper
 *    (Weiler et al. 2003) where it can run, and falls back to cell projection
 *    where it cannot: a GL without the features it needs, a mesh over the GL's
 *    buffer limits, a walk that hit its step bound on the previous frame, or
 *    a previous frame whose rays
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
 *    (GPU cell projection in visibility order).
 * 3. CPU ray casting (vtkTetraCPURayCastMapper, the exact multithreaded caster). Auto takes
 *    it, with the reason logged once (vtkWarningMacro) and kept (GetLastFallbackReason,
 *    codes SoftwareGL and MeasuredFaster), in two cases:
 *    - the window's GL is a software rasterizer (GL_RENDERER names llvmpipe, softpipe, SWR
 *      or OSMesa, case-insensitive; IsSoftwareGLRenderer), where the GPU algorithms are
 *      emulated on the CPU. SetAllowSoftwareGL(true), or the environment variable
 *      TETRAVOLUME_ALLOW_SOFTWARE_GL set to anything but "" or "0", keeps the GPU methods
 *      there (the rules of 2 then decide as on a GPU);
 *    - on any other GL, with TimeFirstFrames on (default), the first frames of a mesh time
 *      both: two frames with the GPU method the rules of 2 pick, two with the CPU caster,
 *      each candidate's second frame timed (wall clock, render and glFinish, after its
 *      one-time setup: mesh upload and shaders, or the caster's per-mesh data); the
 *      faster is kept for the next frames of that mesh (GetMeasuredMilliseconds).
 *    The CPU caster draws the isosurfaces (SetIsoSurfaceMode, forwarded to it) and has no
 *    (s_f, s_b, l) pre-integration table, so with SetIntegrationMode(PreIntegrated) Auto
 *    keeps the GPU methods; so it does for a mesh the caster refused (vtkTetraCPURayCastMapper::
 *    GetLastError) or whose walk broke on more than 1/1000 of a frame's rays. Why auto did not take
 * the caster on a software GL is logged once and kept (GetLastCPUDeclinedReason).
 *    The property's Shade changes no choice: every method shades the volume with the
 *    reference's model (tvShading.h).
 * 4. Integration (SetIntegrationMode, passed to the GPU mappers and the CPU caster): Auto
 *    (default) resolves to Constant when the transfer function is constant
 *    over the data range and Exact otherwise; with SetIntegrationTolerance(t > 0),
 *    to the cheapest mode whose estimated image error is <= t
 *    (vtkTetraIntegrationModeSelector).
 *
 * 5. Blend modes (SetBlendMode, vtkVolumeMapper::BlendModes 0 to 4, the meaning of
 *    vtkGPUVolumeRayCastMapper on image data): every method draws them all, exactly. A
 *    frame in another mode than composite that the ray caster cannot draw (any of the
 *    fallbacks above) goes to cell projection, which draws it without a visibility sort;
 *    with isosurfaces such a frame draws nothing and reports the mode as unsupported (the
 *    reference has no isosurfaces in those modes either).
 * 6. Isosurfaces (SetIsoSurfaceMode, the property's vtkVolumeProperty::GetIsoSurfaceValues):
 *    passed to every method, which all draw them (composite only), so they change no
 *    choice of 2.
 *
 * A transfer-function edit re-renders without any table rebuild (Exact mode
 * integrates the nodes directly).
 */
#ifndef vtkTetraVolumeMapper_h
#define vtkTetraVolumeMapper_h

#include "vtkOpenGLTetraRayCastMapper.h" // for vtkSmartPointer member
#include "vtkSmartPointer.h"
#include "vtkTetraCPURayCastMapper.h"   // for vtkSmartPointer member
#include "vtkTetraVolumeOpenGLModule.h" // for export macro
#include "vtkUnstructuredGrid.h"        // for vtkSmartPointer member
#include "vtkUnstructuredGridVolumeMapper.h"

#include <string>

class vtkFloatArray;

class VTKTETRAVOLUMEOPENGL_EXPORT vtkTetraVolumeMapper : public vtkUnstructuredGridVolumeMapper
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
    Auto = 0,           ///< see the class documentation
    RayCast = 1,        ///< vtkOpenGLTetraRayCastMapper only
    CellProjection = 2, ///< the cell-projection fallback only
    CPURayCast = 3      ///< vtkTetraCPURayCastMapper only
  };

  enum FallbackReasons
  {
    NoFallback = 0,
    MissingGLFeatures = 1, ///< the GL lacks what the ray caster needs
    BufferLimits = 2,      ///< the mesh exceeds the GL's buffer-texture limits
    StepBound = 3,         ///< the ray caster's walk hit its step bound on the previous frame
    Requested = 4,         ///< SetMethod(CellProjection) or SetMethod(CPURayCast)
    IsoSurfaces = 5,       ///< no longer given: both GPU methods draw isosurfaces
    LayerBound = 6,        ///< rays crossed more than the ray caster's MaxLayers boundary layers
    SoftwareGL = 7,        ///< the GL is a software rasterizer: the CPU ray caster drew
    MeasuredFaster = 8,    ///< the CPU ray caster was measured faster on the first frames
    Timing = 9,            ///< a first frame of a mesh timing the CPU ray caster
    Shading = 10           ///< no longer given: every method shades the volume
  };

  ///@{
  /// The method (default Auto).
  vtkSetClampMacro(Method, int, Auto, CPURayCast);
  vtkGetMacro(Method, int);
  ///@}

  ///@{
  /// Integration mode of the GPU mappers (vtkTetraGPUVolumeMapper::IntegrationModes,
  /// the values of tvModes.h; default Auto).
  vtkSetClampMacro(IntegrationMode, int, 0, 4);
  vtkGetMacro(IntegrationMode, int);
  ///@}

  ///@{
  /**
   * Isosurfaces of the property's isovalues (vtkOpenGLCellProjectionMapper::
   * IsoSurfaceModes, the values of tvModes.h: 0 off (default), 1 with the volume,
   * 2 alone), drawn by the GPU ray caster and cell projection alike.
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

  ///@{
  /**
   * Keep the GPU methods on a software GL (default off: Auto takes the CPU ray caster
   * there). The environment variable TETRAVOLUME_ALLOW_SOFTWARE_GL (anything but "" or "0")
   * does the same for every mapper (GetSoftwareGLAllowed says whether either holds).
   */
  vtkSetMacro(AllowSoftwareGL, bool);
  vtkGetMacro(AllowSoftwareGL, bool);
  vtkBooleanMacro(AllowSoftwareGL, bool);
  bool GetSoftwareGLAllowed() const;
  ///@}

  ///@{
  /// On a hardware GL, time the GPU method and the CPU ray caster on a mesh's first frames
  /// and keep the faster (default on; see the class documentation).
  vtkSetMacro(TimeFirstFrames, bool);
  vtkGetMacro(TimeFirstFrames, bool);
  vtkBooleanMacro(TimeFirstFrames, bool);
  ///@}

  /**
   * Milliseconds measured for a method on the current mesh's first frames (RayCast or
   * CellProjection: the GPU method the rules picked; CPURayCast); -1 when not measured.
   */
  double GetMeasuredMilliseconds(int method) const;

  /// Whether a GL_RENDERER string names a software rasterizer (llvmpipe, softpipe, SWR,
  /// OSMesa; case-insensitive).
  static bool IsSoftwareGLRenderer(const std::string& glRenderer);

  /// GL_RENDERER of the window of the last frame (empty before any frame).
  const std::string& GetLastGLRenderer() const { return this->LastGLRenderer; }

  /// Why Auto did not take the CPU ray caster on a software GL on the last frame (empty when
  /// it did, or when the GL is not software).
  const std::string& GetLastCPUDeclinedReason() const { return this->LastCPUDeclinedReason; }

  /// The method the last frame used (RayCast, CellProjection or CPURayCast; Auto before any
  /// frame).
  vtkGetMacro(LastMethod, int);

  /// Why the last frame did not ray cast on the GPU (NoFallback when it did).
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
  /// NoFallback: off), or had this buffer-texture limit, or were not a software rasterizer
  /// (TreatGLAsHardwareForTesting: the first-frame timing runs on a software GL). (A
  /// step-bound fallback is tested for real, with GetRayCastMapper()->SetMaxStepsPerRay.)
  vtkSetMacro(ForceFallbackReasonForTesting, int);
  vtkGetMacro(ForceFallbackReasonForTesting, int);
  vtkSetMacro(TreatGLAsHardwareForTesting, bool);
  vtkGetMacro(TreatGLAsHardwareForTesting, bool);
  void SetMaxTextureBufferSizeForTesting(long long texels);
  ///@}

  /// The mappers behind it (for their own settings and statistics).
  vtkOpenGLTetraRayCastMapper* GetRayCastMapper() const { return this->RayCaster; }
  vtkUnstructuredGridVolumeMapper* GetCellProjectionMapper() const { return this->Projector; }
  vtkTetraCPURayCastMapper* GetCPURayCastMapper() const { return this->CPUCaster; }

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
  /// Whether cell projection draws this frame's blend mode (with the isosurface mode); if
  /// not, an error saying why ("unsupported").
  bool CellProjectionDrawsBlendMode();
  /// The CPU ray caster's turn: true when it drew this frame.
  bool RenderCPUIfChosen(vtkRenderer* ren, vtkVolume* vol, vtkUnstructuredGridBase* grid);
  /// Whether Auto takes the CPU caster on this frame, and why (code and reason).
  bool ChooseCPU(vtkRenderer* ren, vtkUnstructuredGridBase* grid, int& code, std::string& why);
  /// Render with the GPU method the rules pick (GPU ray casting, else cell projection).
  void RenderGPU(vtkRenderer* ren, vtkVolume* vol, vtkUnstructuredGridBase* grid);
  /// Keep why Auto did not take the CPU caster on a software GL (and warn once, if `warn`).
  void DeclineCPU(const std::string& why, bool warn = true);
  /// Why the CPU caster cannot render what this scene asks for (empty when it can).
  std::string CPUCannotRender(vtkUnstructuredGridBase* grid) const;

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
  int LayerEstimate = -1;       // boundary layers estimated before the first frame of a mesh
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
  bool TreatGLAsHardwareForTesting = false;
  bool AllowSoftwareGL = false;
  bool TimeFirstFrames = true;
  std::string LastGLRenderer;
  std::string LastCPUDeclinedReason;
  std::string LastWarnedCPUReason;
  // The first-frame timing of one mesh: frames rendered so far, and the timed frames.
  vtkUnstructuredGridBase* TimedGrid = nullptr;
  vtkMTimeType TimedGridTime = 0;
  int TimedFrames = 0;
  bool TimeThisGPUFrame = false;
  double MeasuredGPUMs = -1.0;
  int MeasuredGPUMethod = Auto;
  double MeasuredCPUMs = -1.0;
  // A mesh the CPU caster refused or broke a walk on: the GPU methods for it.
  vtkUnstructuredGridBase* CPUFailedGrid = nullptr;
  vtkMTimeType CPUFailedGridTime = 0;
  std::string CPUFailedReason;
  vtkMTimeType MergedInputTime = 0;
  vtkDataObject* MergedInput = nullptr;

  vtkSmartPointer<vtkOpenGLTetraRayCastMapper> RayCaster;
  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> Projector;
  vtkSmartPointer<vtkTetraCPURayCastMapper> CPUCaster;
  vtkSmartPointer<vtkUnstructuredGrid> Merged;

private:
  vtkTetraVolumeMapper(const vtkTetraVolumeMapper&) = delete;
  void operator=(const vtkTetraVolumeMapper&) = delete;
};

#endif
