// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraVolumeMapper.h"

#include "tvBlendModes.h"
#include "tvModes.h"
#include "tvPrintFields.h"
#include "tvScalarRangeOverride.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraMesh.h"

#include "vtkAlgorithm.h"
#include "vtkAppendFilter.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

vtkStandardNewMacro(vtkTetraVolumeMapper);

// The clamps of SetIntegrationMode and SetIsoSurfaceMode span the modes of tvModes.h.
static_assert(tv::integration::First == 0 && tv::integration::Last == 4 && tv::iso::Off == 0 &&
    tv::iso::Only == 2,
  "vtkTetraVolumeMapper's mode clamps mirror tvModes.h");

namespace
{
// The fraction of a frame's rays whose CPU walk may break before Auto takes the GPU methods
// for the mesh's next frames.
constexpr double MaxBrokenWalkFraction = 1e-3;
}

vtkTetraVolumeMapper::vtkTetraVolumeMapper()
{
  this->RayCaster = vtkSmartPointer<vtkOpenGLTetraRayCastMapper>::New();
  this->Projector = vtkSmartPointer<vtkOpenGLCellProjectionMapper>::New();
  this->CPUCaster = vtkSmartPointer<vtkTetraCPURayCastMapper>::New();
}

vtkTetraVolumeMapper::~vtkTetraVolumeMapper() = default;

int vtkTetraVolumeMapper::FillInputPortInformation(int port, vtkInformation* info)
{
  this->Superclass::FillInputPortInformation(port, info);
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGridBase");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

void vtkTetraVolumeMapper::SetMaxTextureBufferSizeForTesting(long long texels)
{
  this->RayCaster->SetMaxTextureBufferSizeForTesting(texels);
  this->Modified();
}

vtkUnstructuredGridBase* vtkTetraVolumeMapper::PrepareGrid()
{
  if (this->GetNumberOfInputConnections(0) > 0)
  {
    this->GetInputAlgorithm()->Update();
  }
  vtkDataObject* input = this->GetInputDataObject(0, 0);
  if (auto* ug = vtkUnstructuredGridBase::SafeDownCast(input))
  {
    this->Merged = vtkUnstructuredGrid::SafeDownCast(ug);
    return ug;
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(input);
  if (!composite)
  {
    return nullptr;
  }
  if (this->Merged && input == this->MergedInput && input->GetMTime() == this->MergedInputTime)
  {
    return this->Merged;
  }
  vtkNew<vtkAppendFilter> append;
  append->MergePointsOn();
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(composite->NewIterator());
  int blocks = 0;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    auto* ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    if (ds && ds->GetNumberOfCells() > 0)
    {
      append->AddInputData(ds);
      ++blocks;
    }
  }
  if (blocks == 0)
  {
    return nullptr;
  }
  append->Update();
  this->Merged = vtkSmartPointer<vtkUnstructuredGrid>::New();
  this->Merged->ShallowCopy(append->GetOutput());
  this->MergedInput = input;
  this->MergedInputTime = input->GetMTime();
  return this->Merged;
}

double* vtkTetraVolumeMapper::GetBounds()
{
  vtkDataObject* input = this->GetInputDataObject(0, 0);
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    composite->GetBounds(this->Bounds);
    return this->Bounds;
  }
  if (!vtkUnstructuredGridBase::SafeDownCast(input))
  {
    vtkMath::UninitializeBounds(this->Bounds);
    return this->Bounds;
  }
  return this->Superclass::GetBounds();
}

void vtkTetraVolumeMapper::ForwardSettings(
  vtkUnstructuredGridVolumeMapper* m, vtkUnstructuredGridBase* grid)
{
  if (m->GetInput() != grid)
  {
    m->SetInputData(grid);
  }
  m->SetScalarMode(this->ScalarMode);
  m->SetBlendMode(this->BlendMode);
  m->SetClippingPlanes(this->ClippingPlanes);
  if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME && this->ArrayName)
  {
    m->SelectScalarArray(this->ArrayName);
  }
  else if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_ID)
  {
    m->SelectScalarArray(this->ArrayId);
  }
  if (auto* gpu = vtkTetraGPUVolumeMapper::SafeDownCast(m))
  {
    gpu->SetIsoSurfaceMode(this->IsoSurfaceMode);
    gpu->SetIntegrationMode(this->IntegrationMode);
    gpu->SetIntegrationTolerance(this->IntegrationTolerance);
    gpu->SetCaptureFloatImage(this->CaptureFloatImage);
    tv::range::HandOn(this->HasScalarRangeOverride, this->ScalarRangeOverride, gpu);
  }
}

void vtkTetraVolumeMapper::SetScalarRangeOverride(double lo, double hi)
{
  tv::range::SetOverride(this, this->HasScalarRangeOverride, this->ScalarRangeOverride, lo, hi);
}

void vtkTetraVolumeMapper::ClearScalarRangeOverride()
{
  tv::range::ClearOverride(this, this->HasScalarRangeOverride);
}

bool vtkTetraVolumeMapper::GetScalarRangeOverride(double range[2]) const
{
  return tv::range::GetOverride(this->HasScalarRangeOverride, this->ScalarRangeOverride, range);
}

void vtkTetraVolumeMapper::Fallback(int code, const std::string& why)
{
  this->LastFallbackReasonCode = code;
  this->LastFallbackReason = why;
  if (code != Requested && why != this->LastWarnedReason)
  {
    vtkWarningMacro(<< "Falling back to cell projection: " << why);
    this->LastWarnedReason = why;
  }
}

bool vtkTetraVolumeMapper::IsSoftwareGLRenderer(const std::string& glRenderer)
{
  std::string r(glRenderer);
  std::transform(r.begin(), r.end(), r.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* name : { "llvmpipe", "softpipe", "swr", "osmesa" })
  {
    if (r.find(name) != std::string::npos)
    {
      return true;
    }
  }
  return false;
}

bool vtkTetraVolumeMapper::GetSoftwareGLAllowed() const
{
  const char* env = std::getenv("TETRAVOLUME_ALLOW_SOFTWARE_GL");
  return this->AllowSoftwareGL || (env && *env && std::string(env) != "0");
}

double vtkTetraVolumeMapper::GetMeasuredMilliseconds(int method) const
{
  if (method == CPURayCast)
  {
    return this->MeasuredCPUMs;
  }
  return method == this->MeasuredGPUMethod && method != Auto ? this->MeasuredGPUMs : -1.0;
}

void vtkTetraVolumeMapper::DeclineCPU(const std::string& why, bool warn)
{
  this->LastCPUDeclinedReason = why;
  if (warn && why != this->LastWarnedCPUReason)
  {
    vtkWarningMacro(<< "Not ray casting on the CPU: " << why << ".");
    this->LastWarnedCPUReason = why;
  }
}

std::string vtkTetraVolumeMapper::CPUCannotRender(vtkUnstructuredGridBase* grid) const
{
  if (this->IsoSurfaceMode != tv::iso::Off && this->BlendMode != tv::blend::Composite)
  {
    return std::string("isosurfaces with the ") + tv::blend::ModeName(this->BlendMode) +
      " blend mode were asked for, which no method draws (composite only)";
  }
  if (this->IntegrationMode == tv::integration::PreIntegrated)
  {
    return "pre-integration (the (s_f, s_b, l) table of Roettger et al. 2000) was asked for, "
           "which the CPU ray caster does not have";
  }
  if (grid == this->CPUFailedGrid && grid->GetMTime() == this->CPUFailedGridTime)
  {
    return this->CPUFailedReason;
  }
  return std::string();
}

bool vtkTetraVolumeMapper::ChooseCPU(
  vtkRenderer* ren, vtkUnstructuredGridBase* grid, int& code, std::string& why)
{
  this->TimeThisGPUFrame = false;
  this->LastCPUDeclinedReason.clear();
  if (this->Method == CPURayCast)
  {
    code = Requested;
    why = "the CPU ray caster was requested (SetMethod)";
    return true;
  }
  auto* win = ren->GetRenderWindow();
  if (this->Method != Auto || !win)
  {
    return false;
  }
  win->MakeCurrent();
  const GLubyte* name = glGetString(GL_RENDERER);
  this->LastGLRenderer = name ? reinterpret_cast<const char*>(name) : "";
  const std::string cannot = this->CPUCannotRender(grid);
  if (!this->TreatGLAsHardwareForTesting && IsSoftwareGLRenderer(this->LastGLRenderer))
  {
    const std::string gl =
      "the GL is a software rasterizer (GL_RENDERER \"" + this->LastGLRenderer + "\")";
    if (this->GetSoftwareGLAllowed())
    {
      this->DeclineCPU(gl +
          ", and the GPU methods were asked for there (SetAllowSoftwareGL, "
          "TETRAVOLUME_ALLOW_SOFTWARE_GL)",
        false); // kept, not warned: the user asked for it
      return false;
    }
    if (!cannot.empty())
    {
      this->DeclineCPU(gl + ", but " + cannot);
      return false;
    }
    code = SoftwareGL;
    why = gl + ", which would emulate the GPU methods on the CPU";
    return true;
  }
  if (!this->TimeFirstFrames || !cannot.empty())
  {
    return false;
  }
  if (this->TimedFrames < 2)
  {
    this->TimeThisGPUFrame = true; // the GPU method's first two frames, the second timed
    return false;
  }
  if (this->TimedFrames < 4)
  {
    code = Timing;
    why = "a first frame of this mesh timing the CPU ray caster against the GPU method";
    return true;
  }
  if (this->MeasuredCPUMs >= 0.0 && this->MeasuredCPUMs < this->MeasuredGPUMs)
  {
    std::ostringstream s;
    s << "the CPU ray caster was measured faster on the first frames of this mesh ("
      << this->MeasuredCPUMs << " ms against " << this->MeasuredGPUMs << " ms for "
      << (this->MeasuredGPUMethod == RayCast ? "GPU ray casting" : "cell projection") << ")";
    code = MeasuredFaster;
    why = s.str();
    return true;
  }
  return false;
}

bool vtkTetraVolumeMapper::RenderCPUIfChosen(
  vtkRenderer* ren, vtkVolume* vol, vtkUnstructuredGridBase* grid)
{
  int code = NoFallback;
  std::string why;
  if (!this->ChooseCPU(ren, grid, code, why))
  {
    return false;
  }
  this->ForwardSettings(this->CPUCaster, grid);
  const double t0 = vtkTimerLog::GetUniversalTime();
  this->CPUCaster->Render(ren, vol);
  const std::string& error = this->CPUCaster->GetLastError();
  if (!error.empty() && this->Method == Auto)
  {
    // The caster refused the mesh: the GPU methods draw this frame and the next ones.
    this->CPUFailedGrid = grid;
    this->CPUFailedGridTime = grid->GetMTime();
    this->CPUFailedReason = "the CPU ray caster could not render this mesh (" + error + ")";
    this->DeclineCPU(this->CPUFailedReason);
    return false;
  }
  int vw = 0, vh = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&vw, &vh, &x0, &y0);
  const vtkIdType broken = this->CPUCaster->GetBrokenWalks();
  if (this->Method == Auto && broken > 0 &&
    static_cast<double>(broken) > MaxBrokenWalkFraction * std::max(1, vw) * std::max(1, vh))
  {
    // More than a stray ray (the caster warns of each frame's): the next frames of this mesh
    // take the GPU methods. A few rays lost at an edge do not send a mesh to a GPU emulated
    // on the CPU (measured: 1 ray of 262,144 on loxpost at 512 x 512, rmse 4e-8, where GPU
    // ray casting took about 5x as long a frame).
    this->CPUFailedGrid = grid;
    this->CPUFailedGridTime = grid->GetMTime();
    this->CPUFailedReason = "the CPU ray caster's walk broke on " + std::to_string(broken) +
      " rays of an earlier frame of this mesh";
  }
  if (code == Timing)
  {
    ren->GetRenderWindow()->WaitForCompletion();
    if (++this->TimedFrames == 4)
    {
      this->MeasuredCPUMs = 1e3 * (vtkTimerLog::GetUniversalTime() - t0);
    }
  }
  this->LastMethod = CPURayCast;
  this->LastFallbackReasonCode = code;
  this->LastFallbackReason = why;
  if (code != Requested && code != Timing && why != this->LastWarnedReason)
  {
    vtkWarningMacro(<< "Ray casting on the CPU: " << why << ".");
    this->LastWarnedReason = why;
  }
  return true;
}

void vtkTetraVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkUnstructuredGridBase* grid = this->PrepareGrid();
  if (!grid)
  {
    vtkErrorMacro(<< "No input: expected a vtkUnstructuredGrid or a composite of them.");
    return;
  }
  if ((this->StepBoundSeen || this->LayerBoundSeen) &&
    (grid != this->StepBoundGrid || grid->GetMTime() != this->StepBoundGridTime))
  {
    this->StepBoundSeen = false; // a new mesh: try ray casting again
    this->LayerBoundSeen = false;
    this->LayerBoundReason.clear();
  }
  if (grid != this->TimedGrid || grid->GetMTime() != this->TimedGridTime)
  {
    this->TimedGrid = grid; // a new mesh: time its first frames again
    this->TimedGridTime = grid->GetMTime();
    this->TimedFrames = 0;
    this->MeasuredGPUMs = this->MeasuredCPUMs = -1.0;
    this->MeasuredGPUMethod = Auto;
  }
  if (this->RenderCPUIfChosen(ren, vol, grid))
  {
    return;
  }
  const bool timing = this->TimeThisGPUFrame;
  const double t0 = vtkTimerLog::GetUniversalTime();
  this->RenderGPU(ren, vol, grid);
  if (timing)
  {
    ren->GetRenderWindow()->WaitForCompletion();
    if (++this->TimedFrames == 2)
    {
      this->MeasuredGPUMs = 1e3 * (vtkTimerLog::GetUniversalTime() - t0);
      this->MeasuredGPUMethod = this->LastMethod;
    }
  }
}

void vtkTetraVolumeMapper::RenderGPU(
  vtkRenderer* ren, vtkVolume* vol, vtkUnstructuredGridBase* grid)
{
  bool rayCast = this->Method != CellProjection;
  if (this->Method == CellProjection)
  {
    this->Fallback(Requested, "cell projection was requested (SetMethod)");
  }
  std::string why;
  if (rayCast && this->ForceFallbackReasonForTesting == MissingGLFeatures)
  {
    rayCast = false;
    this->Fallback(MissingGLFeatures, "the GL lacks what ray casting needs (forced for testing)");
  }
  else if (rayCast && !vtkOpenGLTetraRayCastMapper::IsSupported(ren->GetRenderWindow(), why))
  {
    rayCast = false;
    this->Fallback(MissingGLFeatures, why);
  }
  if (rayCast && this->IsoSurfaceMode != tv::iso::Off && this->BlendMode != tv::blend::Composite)
  {
    rayCast = false; // no method draws isosurfaces in another blend mode: see below
  }
  if (rayCast)
  {
    this->ForwardSettings(this->RayCaster, grid);
    if (!this->RayCaster->CheckLimits(ren, vol, why))
    {
      rayCast = false;
      this->Fallback(BufferLimits, why);
    }
  }
  if (rayCast && this->Method == Auto)
  {
    // What the mesh report says about overlapping and inverted tets enters the choice: the
    // ray caster is right for them only in its entry-order peel (HasOverlaps), which costs a
    // pass per layer; say so once per mesh.
    vtkTetraMesh* mesh = this->RayCaster->GetMesh();
    const auto& rep = mesh->GetReport();
    if (rep.InvertedTets > 0 || mesh->HasOverlaps())
    {
      std::ostringstream note;
      note << "the mesh has " << rep.InvertedTets << " inverted tets (reoriented) and "
           << rep.OverlappingTets << " overlapping tets (" << rep.FoldedFaces << " folded faces)";
      if (mesh->HasOverlaps())
      {
        note << ": ray casting peels its boundary layers in entry order (the union of the tets "
                "with multiplicity)";
      }
      if (note.str() != this->LastMeshNote)
      {
        vtkWarningMacro(<< "Ray casting: " << note.str() << ".");
        this->LastMeshNote = note.str();
      }
    }
  }
  if (rayCast && this->Method == Auto && !this->LayerBoundSeen &&
    (this->EstimateGrid != grid || this->EstimateGridTime != grid->GetMTime()))
  {
    // Before the first frame of a mesh: estimate its layers along the view, so that a mesh
    // of many layers is not walked through all of them once before cell projection takes
    // over. Overlapping tets keep ray casting (cell projection has no order for them).
    this->EstimateGrid = grid;
    this->EstimateGridTime = grid->GetMTime();
    this->LayerEstimate = this->RayCaster->EstimateLayers(ren, vol);
    if (this->LayerEstimate > this->RayCaster->GetMaxLayers() &&
      !this->RayCaster->GetMesh()->HasOverlaps())
    {
      rayCast = false;
      this->LayerBoundSeen = true;
      this->LayersSeen = this->LayerEstimate;
      this->StepBoundGrid = grid;
      this->StepBoundGridTime = grid->GetMTime();
      this->LayerBoundReason = "rays of this view cross about " +
        std::to_string(this->LayerEstimate) +
        " boundary layers (estimated before the first frame from the boundary faces), more "
        "than the ray caster's MaxLayers (" +
        std::to_string(this->RayCaster->GetMaxLayers()) +
        "); cell projection draws every tet in one pass";
      this->Fallback(LayerBound, this->LayerBoundReason);
    }
  }
  else if (rayCast && this->LayerBoundSeen && this->Method == Auto)
  {
    rayCast = false;
    this->Fallback(LayerBound,
      !this->LayerBoundReason.empty() ? this->LayerBoundReason
                                      : "rays crossed " + std::to_string(this->LayersSeen) +
          " boundary layers on an earlier frame of this mesh, more than the ray caster's "
          "MaxLayers (" +
          std::to_string(this->RayCaster->GetMaxLayers()) +
          "); cell projection draws every tet in one pass");
  }
  if (rayCast && this->StepBoundSeen && this->Method == Auto)
  {
    rayCast = false;
    this->Fallback(StepBound,
      "the ray-casting walk hit its step bound (" + std::to_string(this->StepBoundHitsSeen) +
        " rays) on an earlier frame of this mesh");
  }
  if (rayCast)
  {
    this->RayCaster->Render(ren, vol);
    this->LastMethod = RayCast;
    this->LastFallbackReasonCode = NoFallback;
    this->LastFallbackReason.clear();
    if ((this->RayCaster->GetLayerBoundHit() || this->RayCaster->GetLayersTruncated()) &&
      this->Method == Auto)
    {
      this->LayerBoundSeen = true; // the next frames of this mesh use cell projection
      this->LayersSeen = this->RayCaster->GetLastLayers();
      this->LayerBoundReason.clear();
      this->StepBoundGrid = grid;
      this->StepBoundGridTime = grid->GetMTime();
    }
    if (this->RayCaster->GetStepBoundHits() > 0 && this->Method == Auto)
    {
      this->StepBoundSeen = true; // the next frames of this mesh fall back
      this->StepBoundHitsSeen = this->RayCaster->GetStepBoundHits();
      this->StepBoundGrid = grid;
      this->StepBoundGridTime = grid->GetMTime();
    }
    return;
  }
  if (!this->CellProjectionDrawsBlendMode())
  {
    this->LastMethod = Auto;
    return;
  }
  this->ForwardSettings(this->Projector, grid);
  this->Projector->Render(ren, vol);
  this->LastMethod = CellProjection;
}

bool vtkTetraVolumeMapper::CellProjectionDrawsBlendMode()
{
  // Cell projection draws every blend mode (unsorted for all but composite), but the
  // others without isosurfaces, as the reference.
  std::string why;
  if (!tv::blend::IsSupported(this->BlendMode))
  {
    why = "blend mode " + std::to_string(this->BlendMode) + " is unsupported (0 to 4 are)";
  }
  else if (this->BlendMode != tv::blend::Composite && this->IsoSurfaceMode != tv::iso::Off)
  {
    why = std::string("isosurfaces with the ") + tv::blend::ModeName(this->BlendMode) +
      " blend mode are unsupported (composite only, as in vtkTetraReferenceRenderer)";
  }
  if (why.empty())
  {
    return true;
  }
  if (why != this->LastWarnedReason)
  {
    vtkErrorMacro(<< why << "; nothing is drawn.");
    this->LastWarnedReason = why;
  }
  return false;
}

bool vtkTetraVolumeMapper::GetLastFloatImage(vtkFloatArray* rgba, int size[2]) const
{
  vtkUnstructuredGridVolumeMapper* last = this->LastMethod == RayCast
    ? static_cast<vtkUnstructuredGridVolumeMapper*>(this->RayCaster)
    : (this->LastMethod == CPURayCast ? this->CPUCaster.Get() : this->Projector.Get());
  auto* gpu = vtkTetraGPUVolumeMapper::SafeDownCast(last);
  return gpu && this->LastMethod != Auto && gpu->GetLastFloatImage(rgba, size);
}

bool vtkTetraVolumeMapper::ReadBackLastFloatImage()
{
  if (this->LastMethod == CPURayCast)
  {
    return this->CaptureFloatImage; // the caster's image is on the host already
  }
  return this->LastMethod == RayCast && this->RayCaster->ReadBackLastFloatImage();
}

void vtkTetraVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->RayCaster->ReleaseGraphicsResources(window);
  this->Projector->ReleaseGraphicsResources(window);
  this->CPUCaster->ReleaseGraphicsResources(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkTetraVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  tv::PrintFields(os, indent, "Method", this->Method, "IntegrationMode", this->IntegrationMode,
    "IsoSurfaceMode", this->IsoSurfaceMode, "IntegrationTolerance", this->IntegrationTolerance);
  os << indent << "ScalarRangeOverride: ";
  tv::range::PrintOverride(os, this->HasScalarRangeOverride, this->ScalarRangeOverride);
  tv::PrintFields(
    os, indent, "LastMethod", this->LastMethod, "LastFallbackReason", this->LastFallbackReason);
  os << indent << "AllowSoftwareGL: " << this->AllowSoftwareGL
     << " (allowed: " << this->GetSoftwareGLAllowed() << ")\n";
  tv::PrintFields(os, indent, "TimeFirstFrames", this->TimeFirstFrames, "LastGLRenderer",
    this->LastGLRenderer, "LastCPUDeclinedReason", this->LastCPUDeclinedReason);
  os << indent << "MeasuredMilliseconds: GPU " << this->MeasuredGPUMs << ", CPU "
     << this->MeasuredCPUMs << "\n";
}
