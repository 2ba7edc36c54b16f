// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOpenGLTetraRayCastMapper.h"

#include "tvBlendModes.h"
#include "tvBoundaryBVH.h"
#include "tvCameraFrame.h"
#include "tvIsoSurface.h"
#include "tvPrintFields.h"
#include "tvRayCastPasses.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <sstream>

struct vtkOpenGLTetraRayCastMapper::Internals
{
  tvRayCastPasses Passes;
  vtkMTimeType BVHMeshTime = 0;     // the topology the BVH was uploaded for
  vtkMTimeType VisibleMeshTime = 0; // the mesh the visibility flags were uploaded for
  tv::BVH HostTree;                 // the boundary faces' tree on the host (EstimateLayers)
  vtkMTimeType HostTreeTime = 0;
};

vtkStandardNewMacro(vtkOpenGLTetraRayCastMapper);

static_assert(tv::iso::Mirrors<vtkOpenGLTetraRayCastMapper>(),
  "vtkOpenGLTetraRayCastMapper::IsoSurfaceModes mirrors tv::iso::Modes (tvModes.h)");

vtkOpenGLTetraRayCastMapper::vtkOpenGLTetraRayCastMapper()
  : Impl(new Internals)
{
}

vtkOpenGLTetraRayCastMapper::~vtkOpenGLTetraRayCastMapper() = default;

bool vtkOpenGLTetraRayCastMapper::IsSupported(vtkRenderWindow* window, std::string& why)
{
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(window);
  if (!win)
  {
    why = "not an OpenGL render window";
    return false;
  }
  win->MakeCurrent();
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major < 3 || (major == 3 && minor < 3))
  {
    std::ostringstream s;
    s << "OpenGL " << major << "." << minor
      << " lacks what the ray caster needs (3.3: occlusion queries, float targets)";
    why = s.str();
    return false;
  }
  if (tvOpenGLMeshBuffers::GetMaxTextureBufferSize() <= 0)
  {
    why = "the GL reports no texture buffers";
    return false;
  }
  return true;
}

bool vtkOpenGLTetraRayCastMapper::CheckLimits(vtkRenderer* ren, vtkVolume* vol, std::string& why)
{
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    why = "not an OpenGL render window";
    return false;
  }
  if (!this->PrepareInput(vol))
  {
    why = this->LastError;
    return false;
  }
  win->MakeCurrent();
  const long long limit = this->MaxTextureBufferSizeForTesting > 0
    ? this->MaxTextureBufferSizeForTesting
    : tvOpenGLMeshBuffers::GetMaxTextureBufferSize();
  const long long nt = this->Mesh->GetNumberOfTets();
  const long long np = this->Mesh->GetNumberOfPoints();
  const long long nb = static_cast<long long>(this->Mesh->GetBoundaryFaces().size());
  const long long floatExact = 1LL << 24; // tet ids travel through float targets
  if (nt > limit || np > limit || nb > limit || nt >= floatExact)
  {
    std::ostringstream s;
    s << "mesh of " << nt << " tets, " << np << " points and " << nb
      << " boundary faces exceeds the buffer limit of " << std::min(limit, floatExact) << " texels";
    why = s.str();
    return false;
  }
  return true;
}

bool vtkOpenGLTetraRayCastMapper::SupportsBlendMode(int mode) const
{
  return tv::blend::IsSupported(mode);
}

double vtkOpenGLTetraRayCastMapper::GetGPUBytesPerTet() const
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  return nt == 0 ? 0.0
                 : static_cast<double>(this->Impl->Passes.GetGPUBytes()) / static_cast<double>(nt);
}

int vtkOpenGLTetraRayCastMapper::EstimateLayers(vtkRenderer* ren, vtkVolume* vol, int samples)
{
  tvCameraFrame f;
  const double zero[3] = { 0, 0, 0 };
  if (!ren || !ren->GetActiveCamera() || !this->PrepareInput(vol) ||
    !f.Compute(ren, vol->GetMatrix(), zero))
  {
    return 0;
  }
  Internals& I = *this->Impl;
  if (I.HostTreeTime != this->Mesh->GetTopologyTime())
  {
    std::vector<double> boxes;
    tv::BoundaryFaceBoxes(this->Mesh, boxes);
    I.HostTree.Build(boxes, 0.0);
    I.HostTreeTime = this->Mesh->GetTopologyTime();
  }
  int most = 0;
  samples = std::max(1, samples);
  for (int j = 0; j < samples; ++j)
  {
    for (int i = 0; i < samples; ++i)
    {
      const double x = 2.0 * (i + 0.5) / samples - 1.0, y = 2.0 * (j + 0.5) / samples - 1.0;
      double O[3], D[3];
      for (int k = 0; k < 3; ++k)
      {
        O[k] = f.NearO[k] + x * f.NearDx[k] + y * f.NearDy[k];
        D[k] = f.FarO[k] + x * f.FarDx[k] + y * f.FarDy[k] - O[k];
      }
      most = std::max(most, tv::CountEntries(this->Mesh, I.HostTree, O, D));
    }
  }
  return most;
}

bool vtkOpenGLTetraRayCastMapper::UploadInputs(vtkOpenGLRenderWindow* win, std::string& error)
{
  Internals& I = *this->Impl;
  tvRayCastPasses& P = I.Passes;
  if (!P.Mesh.Update(win, this->Mesh, true, error))
  {
    return false;
  }
  if (I.BVHMeshTime != this->Mesh->GetTopologyTime())
  {
    if (!P.UploadBVH(win, this->Mesh, error))
    {
      return false;
    }
    I.BVHMeshTime = this->Mesh->GetTopologyTime();
  }
  // The flags follow the mesh's culled set (the TF and the scalars).
  if (this->UpdateVisibility() || I.VisibleMeshTime != this->Mesh->GetBuildTime())
  {
    if (!P.UploadVisibility(win, this->Visible, error))
    {
      return false;
    }
    I.VisibleMeshTime = this->Mesh->GetBuildTime();
  }
  return P.TF.Update(win, *this->TransferFunction, error) &&
    P.Tables.Update(win, this->LastIntegrationMode, this->TransferFunction,
      this->GetTransferFunctionRange(),
      this->Mesh->GetLongestEdge() > 0 ? this->Mesh->GetLongestEdge() : 1.0, error);
}

bool vtkOpenGLTetraRayCastMapper::SetUpFrame(
  vtkRenderer* ren, vtkVolume* vol, tvRayCastFrame& f, std::string& error)
{
  Internals& I = *this->Impl;
  ren->GetTiledSizeAndOrigin(&f.Viewport[0], &f.Viewport[1], &f.Origin[0], &f.Origin[1]);
  if (f.Viewport[0] <= 0 || f.Viewport[1] <= 0)
  {
    return false; // nothing to draw, no error
  }
  // While the camera moves (the interactor raises the desired update rate), optionally cast
  // half the rays in each direction; the still frame that follows is full size.
  this->LastReduced =
    this->InteractiveReduction && f.Window->GetDesiredUpdateRate() > this->InteractiveUpdateRate;
  f.Width = this->LastReduced ? (f.Viewport[0] + 1) / 2 : f.Viewport[0];
  f.Height = this->LastReduced ? (f.Viewport[1] + 1) / 2 : f.Viewport[1];
  this->GetBlendParams(vol, f.Blend.Mode, f.Blend.UnitDistance, f.Blend.ScalarRange);
  if (!tv::iso::FromProperty(vol->GetProperty(), this->IsoSurfaceMode, f.Iso, error))
  {
    error = "cannot draw the isosurfaces: " + error;
    return false;
  }
  if (f.Iso.Active() && f.Blending())
  {
    error = std::string("isosurfaces with the ") + tv::blend::ModeName(f.Blend.Mode) +
      " blend mode are unsupported (composite only)";
    return false;
  }
  f.Camera.Compute(ren, vol->GetMatrix(), I.Passes.Mesh.GetShift());
  if (!this->GetClipPlanes(f.Camera.MeshToWorld, f.Clip) ||
    !this->GetShading(ren, vol, f.Camera.MeshToWorld, "The GPU ray caster", f.Shade))
  {
    return false; // GetClipPlanes or GetShading reported why
  }
  if (!I.Passes.Shading.Update(f.Window, this->Mesh, f.Shade, error))
  {
    return false;
  }
  if (!I.Passes.Prepare(f, error))
  {
    return false;
  }
  f.IntegrationMode = this->LastIntegrationMode;
  f.PointScalars = this->Mesh->HasPointScalars();
  f.Overlaps = this->Mesh->HasOverlaps();
  f.EmptySpaceSkipping = this->EmptySpaceSkipping;
  f.Termination = this->EarlyTerminationAlpha;
  f.MaxSteps = this->MaxStepsPerRay;
  if (f.MaxSteps <= 0)
  {
    const double c = std::cbrt(static_cast<double>(this->Mesh->GetNumberOfTets()));
    f.MaxSteps = static_cast<int>(std::min(4096.0 + 8.0 * c * c, 1.0e7));
  }
  // With the BVH, the walk finds every layer's entry itself: no entry or peel pass.
  f.InShader = this->BVHReentry && I.Passes.HasBVH();
  // Every peel pass takes, per pixel, a boundary face strictly after the last one in the
  // order the peel uses, so a ray has at most as many layers as there are boundary faces;
  // passes beyond MaxLayers go on (with a warning) up to that and HardLayerLimit.
  f.MaxLayers = this->MaxLayers;
  f.LayerLimit = std::max<long long>(
    1, std::min<long long>(HardLayerLimit, I.Passes.Mesh.GetNumberOfBoundaryFaces() + 1));
  return true;
}

void vtkOpenGLTetraRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    this->ReportError("The GPU ray caster needs an OpenGL render window.");
    return;
  }
  this->LastIsoSurfaces = 0;
  this->CapturedImage.clear(); // a frame that draws nothing leaves no image
  std::string error;
  if (!this->CheckLimits(ren, vol, error))
  {
    if (this->LastError.empty())
    {
      this->ReportError("Cannot ray cast the mesh: " + error + ".");
    }
    return;
  }
  tvRayCastFrame f;
  f.Window = win;
  if (!this->UploadInputs(win, error) || !this->SetUpFrame(ren, vol, f, error))
  {
    if (!error.empty())
    {
      this->ReportError("Cannot ray cast the mesh: " + error + ".");
    }
    return;
  }
  tvRayCastPasses::Result r;
  const bool drawn = this->Impl->Passes.Render(f, r, error);
  this->LastLayers = r.Layers;
  this->LayerBoundHit = r.LayerBoundHit;
  this->LayersTruncated = r.LayersTruncated;
  this->StepBoundHits = r.StepBoundHits;
  if (!drawn)
  {
    this->ReportError("Cannot ray cast the mesh: " + error + ".");
    return;
  }
  this->LastIsoSurfaces = f.Iso.Count;
  this->WarnAboutLayers(f);
  if (this->StepBoundHits > 0)
  {
    vtkWarningMacro(<< this->StepBoundHits << " rays hit the walk's step bound (" << f.MaxSteps
                    << ") or found no exit face.");
  }
  this->LastWindow = win;
  this->ReadBackResults(win);
}

void vtkOpenGLTetraRayCastMapper::WarnAboutLayers(const tvRayCastFrame& f)
{
  if (!this->LayerBoundHit && !this->LayersTruncated)
  {
    return;
  }
  std::ostringstream msg;
  if (this->LayersTruncated)
  {
    msg << "rays cross more than " << f.LayerLimit << " boundary layers (the hard limit of "
        << HardLayerLimit << " passes, or the mesh's "
        << this->Impl->Passes.Mesh.GetNumberOfBoundaryFaces()
        << " boundary faces): the image misses the layers behind them";
  }
  else if (f.InShader)
  {
    msg << "rays cross more boundary layers than MaxLayers (" << this->MaxLayers
        << "): the walk went on through " << this->LastLayers
        << " in all (one pass, each re-entry from the boundary faces' BVH)";
  }
  else
  {
    msg << "rays cross more boundary layers than MaxLayers (" << this->MaxLayers
        << "): peeling went on in further passes, " << this->LastLayers << " in all";
  }
  if (msg.str() != this->LastLayerWarning)
  {
    vtkWarningMacro(<< msg.str() << ".");
    this->LastLayerWarning = msg.str();
  }
}

void vtkOpenGLTetraRayCastMapper::ReadBackResults(vtkOpenGLRenderWindow* win)
{
  tvRayCastPasses& P = this->Impl->Passes;
  if (this->CaptureFloatImage)
  {
    this->ReadBackLastFloatImage();
  }
  if (!this->CollectStatistics)
  {
    return;
  }
  std::vector<float> stats;
  P.Read(win, tvRayCastPasses::Statistics, stats);
  this->LastStatistics = Statistics();
  this->SegmentLengths.resize(stats.size() / 4);
  for (size_t i = 0; i < this->SegmentLengths.size(); ++i)
  {
    this->LastStatistics.Steps += stats[4 * i];
    this->LastStatistics.IntegratedSteps += stats[4 * i + 1];
    this->LastStatistics.BackwardSteps += stats[4 * i + 3];
    this->LastStatistics.Rays += stats[4 * i] > 0.0f ? 1 : 0;
    this->SegmentLengths[i] = stats[4 * i + 2];
  }
}

bool vtkOpenGLTetraRayCastMapper::ReadBackLastFloatImage()
{
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(this->LastWindow);
  tvRayCastPasses& P = this->Impl->Passes;
  if (!win)
  {
    return false;
  }
  win->MakeCurrent();
  if (!P.Read(win, tvRayCastPasses::Color, this->CapturedImage))
  {
    return false;
  }
  this->CapturedSize[0] = P.GetWidth();
  this->CapturedSize[1] = P.GetHeight();
  return true;
}

void vtkOpenGLTetraRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  Internals& I = *this->Impl;
  this->LastWindow = nullptr;
  I.Passes.ReleaseGraphicsResources(window);
  I.BVHMeshTime = 0;
  I.VisibleMeshTime = 0;
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkOpenGLTetraRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  tv::PrintFields(os, indent, "MaxStepsPerRay", this->MaxStepsPerRay, "MaxLayers", this->MaxLayers,
    "BVHReentry", this->BVHReentry, "EarlyTerminationAlpha", this->EarlyTerminationAlpha,
    "EmptySpaceSkipping", this->EmptySpaceSkipping, "StepBoundHits", this->StepBoundHits,
    "LastLayers", this->LastLayers, "LayerBoundHit", this->LayerBoundHit, "LayersTruncated",
    this->LayersTruncated, "IsoSurfaceMode", this->IsoSurfaceMode, "LastIsoSurfaces",
    this->LastIsoSurfaces);
}
