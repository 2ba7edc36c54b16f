// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvBenchMethod.h
 * @brief One rendering method of tetra-bench (and of the image tests): the
 *        interface every method implements, and the method table.
 *
 * A method is set up once on a scene and on an offscreen render window that
 * the harness owns (Setup), then renders frames for camera poses of the
 * scene's path (RenderFrame), reads its last image back (ReadImage) and
 * re-renders after a transfer-function edit (ChangeTransferFunction + a
 * frame). The harness (tvBenchRun.h) does the timing, the accuracy against the
 * reference and the JSON; a method only renders.
 *
 * Images are premultiplied RGBA floats in [0, 1], width x height, row 0 at
 * the bottom (the project's image convention). A method tells whether its
 * image came from a float buffer or from an 8-bit framebuffer (ReadbackIsFloat).
 *
 * The method table is in tvBenchMethods.cxx (one entry per method).
 */
#ifndef tvBenchMethod_h
#define tvBenchMethod_h

#include "tvScenes.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPlaneCollection.h" // the scenes' clipping planes (MakeClipPlanes)
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

class vtkRenderWindow;
class vtkRenderer;
class vtkTetraMesh;
class vtkPiecewiseFunction;

namespace tv
{

/// What the harness hands to a method's Setup.
struct BenchContext
{
  const tv::Scene* Scene = nullptr;
  /// The scene's mesh model, built once by the harness (the same tets for every method).
  vtkTetraMesh* Mesh = nullptr;
  vtkRenderWindow* Window = nullptr; // offscreen, Width x Height, alpha bit planes
  vtkRenderer* Renderer = nullptr;   // black background, alpha 0
  int Width = 0, Height = 0;
};

/// A memory figure: a value, or none with the reason why it is not known.
struct BytesFigure
{
  bool Known = false;
  double BytesPerTet = 0.0;
  std::string Note; // how it was obtained, or why it is unknown
};

class BenchMethod
{
public:
  virtual ~BenchMethod() = default;

  /// The method's name as in docs/design.md section 6 (e.g. "vtk-bunyk").
  virtual std::string Name() const = 0;

  /// False (with `reason`) when the method cannot run on this scene or window.
  virtual bool Supported(const BenchContext& ctx, std::string& reason) = 0;

  /**
   * Whether the method draws the scene's blend mode (vtkVolumeMapper::BlendModes); false
   * with `reason` when it does not (the harness reports "unsupported"). Default: composite.
   */
  virtual bool SupportsBlendMode(int mode, std::string& reason) const
  {
    reason = "draws composite only";
    return mode == 0;
  }

  /**
   * Whether the method honours the scene's clipping planes (vtkAbstractMapper::
   * SetClippingPlanes); false with `reason` when it does not (the harness reports
   * "unsupported"). Default: it does not.
   */
  virtual bool SupportsClipPlanes(std::string& reason) const
  {
    reason = "ignores clipping planes";
    return false;
  }

  /**
   * Whether the method draws the scene's isosurfaces (Scene::IsoSurfaceMode, the property's
   * isovalues as tvIsoSurface.h models them); false with `reason` when it does not (the
   * harness reports "unsupported"). Default: it does not.
   */
  virtual bool SupportsIsoSurfaces(std::string& reason) const
  {
    reason = "draws no isosurfaces";
    return false;
  }

  /**
   * Whether the method shades the volume (the property's ShadeOn, composite; tvShading.h);
   * false with `reason` when it does not (the harness reports "unsupported"). Default: no.
   */
  virtual bool SupportsShading(std::string& reason) const
  {
    reason = "does not shade the volume";
    return false;
  }

  /// Build the pipeline (mapper, volume) in ctx.Renderer; no rendering yet.
  virtual bool Setup(const BenchContext& ctx, std::string& error) = 0;

  /// Render one frame for `pose` and wait until it is finished (glFinish).
  virtual bool RenderFrame(const CameraPose& pose, std::string& error) = 0;

  /// The last frame's image: w*h*4 premultiplied floats, row 0 bottom.
  virtual bool ReadImage(std::vector<float>& rgba, std::string& error) = 0;

  /// True when ReadImage reads a float buffer, false when it reads 8-bit values.
  virtual bool ReadbackIsFloat() const = 0;

  /**
   * Edit the transfer function slightly (step 0) or restore it (step 1), so
   * that the next frame pays for whatever a TF change costs. False when the
   * method has no TF-dependent state to time (with `why`).
   */
  virtual bool ChangeTransferFunction(int step, std::string& why) = 0;

  /**
   * Make the next frames those of a moving camera (the window's interactive update rate),
   * for `first_interactive_ms`; false when the method renders the same while moving.
   * EndInteraction goes back to still frames.
   */
  virtual bool BeginInteraction() { return false; }
  virtual void EndInteraction() {}

  /// GPU and host memory for the mesh, per tet (what is allocated, or unknown with a reason).
  virtual BytesFigure GpuBytesPerTet() const = 0;
  virtual BytesFigure HostBytesPerTet() const = 0;

  /// Extra facts for the JSON (e.g. "integrator"), as key/value strings.
  virtual std::vector<std::pair<std::string, std::string>> Notes() const { return {}; }

  /// Extra numeric facts for the JSON (e.g. "threads"), stored as numbers.
  virtual std::vector<std::pair<std::string, double>> NumericNotes() const { return {}; }

  /// True for the exact reference (its images are the ground truth, cached; see
  /// tvBenchReference.h).
  virtual bool IsReference() const { return false; }

  /// Remove what Setup added to the renderer.
  virtual void TearDown() {}
};

/// Supported's first check: the scene and its tetrahedral mesh are there, else false with
/// "no mesh".
bool HasTetMesh(const BenchContext& ctx, std::string& reason);

/// RenderFrame of a method with one mapper: the pose, a frame, glFinish; false with the
/// mapper's error when the frame left one (GetLastError).
template <class Mapper>
bool RenderMapperFrame(
  const BenchContext& ctx, Mapper* mapper, const CameraPose& pose, std::string& error)
{
  ApplyPose(pose, ctx.Renderer->GetActiveCamera());
  ctx.Window->Render();
  ctx.Window->WaitForCompletion();
  if (!mapper->GetLastError().empty())
  {
    error = mapper->GetLastError();
    return false;
  }
  return true;
}

/// ReadImage of a method whose mapper captures its float image (GetLastFloatImage): that
/// image, which must have the window's size, else false with `missing` as the error.
template <class Mapper>
bool ReadMapperFloatImage(const BenchContext& ctx, Mapper* mapper, std::vector<float>& rgba,
  std::string& error, const char* missing)
{
  vtkNew<vtkFloatArray> data;
  int size[2] = { 0, 0 };
  if (!mapper->GetLastFloatImage(data, size) || size[0] != ctx.Width || size[1] != ctx.Height)
  {
    error = missing;
    return false;
  }
  rgba.assign(
    data->GetPointer(0), data->GetPointer(0) + 4 * static_cast<size_t>(size[0]) * size[1]);
  return true;
}

using BenchMethodFactory = std::function<std::unique_ptr<BenchMethod>()>;

struct BenchMethodEntry
{
  const char* Name;
  BenchMethodFactory Make;
  bool InAll;          // part of "--method all"
  const char* Summary; // one line for --help
};

/// The method table, in the order "all" runs it.
const std::vector<BenchMethodEntry>& BenchMethods();

/// The entry named `name`, or nullptr.
const BenchMethodEntry* FindBenchMethod(const std::string& name);

///@{
/// Factories of the methods (one per class; see tvBenchMethods.cxx).
std::unique_ptr<BenchMethod> MakeReferenceMethod();
std::unique_ptr<BenchMethod> MakeVTKProjectedTetraMethod();
std::unique_ptr<BenchMethod> MakeVTKProjectedTetraMPVOMethod();
std::unique_ptr<BenchMethod> MakeVTKBunykMethod(bool linearIntegrator);
std::unique_ptr<BenchMethod> MakeVTKZSweepMethod();
std::unique_ptr<BenchMethod> MakeVTKResampleMethod();
/// vtkOpenGLCellProjectionMapper in integration mode `mode`
/// (vtkTetraGPUVolumeMapper::IntegrationModes).
std::unique_ptr<BenchMethod> MakeCellProjectionMethod(int mode);
/// vtkOpenGLTetraRayCastMapper in one integration mode (tvBenchRayCastMethods.cxx).
std::unique_ptr<BenchMethod> MakeRayCastMethod(int integrationMode, bool emptySpaceSkipping);
/// vtkTetraCPURayCastMapper in integration mode `mode` (tvBenchCPUMethods.cxx).
std::unique_ptr<BenchMethod> MakeCPURayCastMethod(int mode);
/// vtkTetraVolumeMapper (tvBenchRayCastMethods.cxx).
std::unique_ptr<BenchMethod> MakeAutoMethod();
/// vtkTetraVolumeMapper with an integration tolerance (tvBenchRayCastMethods.cxx).
std::unique_ptr<BenchMethod> MakeAutoToleranceMethod(double tolerance);
///@}

/// Threads of the CPU methods (tetra-bench --threads; 0: all cores).
int& BenchThreads();

/// A small edit of one interior opacity node, and its exact undo.
class OpacityNudge
{
public:
  void Apply(vtkVolumeProperty* property);
  void Restore();
  /// BenchMethod::ChangeTransferFunction's two steps: 0 applies the edit, 1 undoes it.
  bool Step(int step, vtkVolumeProperty* property)
  {
    if (step == 0)
    {
      this->Apply(property);
    }
    else
    {
      this->Restore();
    }
    return true;
  }
  ~OpacityNudge() { this->Restore(); }

private:
  vtkPiecewiseFunction* Function = nullptr;
  int Node = -1;
  double Saved[4] = { 0, 0, 0, 0 };
};

/// Setup's common part: `mapper` draws `input` with the scene's clip planes, array and
/// property, as a volume added to the renderer.
template <class Mapper>
void AddSceneVolume(
  const BenchContext& ctx, Mapper* mapper, vtkUnstructuredGrid* input, vtkVolume* volume)
{
  mapper->SetInputData(input);
  mapper->SetClippingPlanes(MakeClipPlanes(*ctx.Scene));
  SelectSceneArray(*ctx.Scene, mapper);
  volume->SetMapper(mapper);
  volume->SetProperty(ctx.Scene->Property);
  ctx.Renderer->AddVolume(volume);
}

/// A method drawn by one mapper that captures its float image: a frame per pose
/// (RenderMapperFrame), that image (ReadMapperFloatImage, `missing` as the error when there is
/// none), the opacity nudge as the TF edit, clip planes drawn, the volume removed on TearDown.
template <class MapperT>
class MapperBenchMethod : public BenchMethod
{
public:
  explicit MapperBenchMethod(const char* missing)
    : Missing(missing)
  {
  }

  bool SupportsClipPlanes(std::string&) const override { return true; }

  bool SupportsShading(std::string& reason) const override
  {
    reason = "does not shade the volume yet (it would draw it unshaded)";
    return this->Mapper->SupportsShading();
  }

  bool RenderFrame(const CameraPose& pose, std::string& error) override
  {
    return RenderMapperFrame(this->Ctx, this->Mapper.Get(), pose, error);
  }

  bool ReadImage(std::vector<float>& rgba, std::string& error) override
  {
    return ReadMapperFloatImage(this->Ctx, this->Mapper.Get(), rgba, error, this->Missing);
  }

  bool ReadbackIsFloat() const override { return true; }

  bool ChangeTransferFunction(int step, std::string&) override
  {
    return this->Nudge.Step(step, this->Ctx.Scene->Property);
  }

  void TearDown() override
  {
    if (this->Ctx.Renderer)
    {
      this->Ctx.Renderer->RemoveVolume(this->Volume);
    }
  }

protected:
  BenchContext Ctx;
  OpacityNudge Nudge;
  vtkNew<MapperT> Mapper;
  vtkNew<vtkVolume> Volume;

private:
  const char* Missing;
};

} // namespace tv

#endif
