// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraCPURayCastMapper.h"

#include "tvCPURayCaster.h"
#include "tvCameraFrame.h"
#include "tvIsoSurface.h"
#include "tvOpenGLImageComposite.h"
#include "tvPrintFields.h"
#include "tvShading.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkTetraCPURayCastMapper);

static_assert(tv::iso::Mirrors<vtkTetraCPURayCastMapper>(),
  "vtkTetraCPURayCastMapper::IsoSurfaceModes mirrors tv::iso::Modes (tvModes.h)");

vtkTetraCPURayCastMapper::vtkTetraCPURayCastMapper()
  : Kernel(new tv::CPURayCaster)
  , Composite(new tvOpenGLImageComposite)
{
  this->Texture = vtkTextureObject::New();
}

vtkTetraCPURayCastMapper::~vtkTetraCPURayCastMapper()
{
  this->Texture->Delete();
}

void vtkTetraCPURayCastMapper::ReleaseGraphicsResources(vtkWindow* w)
{
  this->Composite->ReleaseGraphicsResources(w);
  this->Texture->ReleaseGraphicsResources(w);
}

void vtkTetraCPURayCastMapper::DrawImage(vtkRenderer* ren, int w, int h)
{
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!win)
  {
    return;
  }
  if (this->Texture->GetContext() && this->Texture->GetContext() != win)
  {
    this->Texture->ReleaseGraphicsResources(this->Texture->GetContext()); // another context's
  }
  this->Texture->SetContext(win);
  this->Texture->SetMinificationFilter(vtkTextureObject::Linear);
  this->Texture->SetMagnificationFilter(vtkTextureObject::Linear);
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  if (!this->Texture->Create2DFromRaw(w, h, 4, VTK_FLOAT, this->Image.data()))
  {
    this->ReportError("The CPU ray caster's image (" + std::to_string(w) + " x " +
      std::to_string(h) + ") could not be made a float texture.");
    return;
  }
  int size[2], origin[2];
  ren->GetTiledSizeAndOrigin(&size[0], &size[1], &origin[0], &origin[1]);
  std::string error;
  if (!this->Composite->Blend(win, this->Texture, origin, size, error))
  {
    this->ReportError("Cannot draw the CPU ray caster's image: " + error + ".");
  }
}

double vtkTetraCPURayCastMapper::GetHostBytesPerTet() const
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  return nt ? this->Mesh->GetHostBytesPerTet() +
      static_cast<double>(this->Kernel->GetHostBytes()) / static_cast<double>(nt)
            : 0.0;
}

bool vtkTetraCPURayCastMapper::PrepareIsoSurfaces(vtkVolume* vol, int blendMode)
{
  this->LastIsoSurfaces = 0;
  tv::iso::Model iso;
  std::string error;
  if (!tv::iso::FromProperty(vol->GetProperty(), this->IsoSurfaceMode, iso, error))
  {
    this->ReportError("Cannot draw the isosurfaces: " + error + ".");
    return false;
  }
  if (iso.Active() && blendMode != tv::blend::Composite)
  {
    this->ReportError(std::string("Isosurfaces with the ") + tv::blend::ModeName(blendMode) +
      " blend mode are unsupported (composite only, as in the reference).");
    return false;
  }
  this->Kernel->SetIsoSurfaces(iso);
  this->LastIsoSurfaces = iso.Count;
  return true;
}

double vtkTetraCPURayCastMapper::ChooseSampleDistance(vtkRenderer* ren)
{
  const double rate = ren->GetRenderWindow()->GetDesiredUpdateRate();
  this->LastFrameInteractive =
    this->AutoAdjustSampleDistances && rate >= this->InteractiveUpdateRate;
  if (!this->LastFrameInteractive)
  {
    return this->ImageSampleDistance;
  }
  // The ray casting time goes with the number of rays, 1 / distance^2.
  const double lo = std::max(this->ImageSampleDistance, this->MinimumInteractiveSampleDistance);
  const double hi = std::max(lo, this->MaximumImageSampleDistance);
  const double fit = this->LastFullRayCastSeconds > 0.0
    ? this->ImageSampleDistance * std::sqrt(this->LastFullRayCastSeconds * rate)
    : lo;
  return std::min(std::max(fit, lo), hi);
}

void vtkTetraCPURayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->BrokenWalks = 0;
  this->CapturedImage.clear(); // a frame that draws nothing leaves no image
  if (!ren || !vol || !ren->GetRenderWindow() || !this->PrepareInput(vol))
  {
    return;
  }
  if (this->KernelMeshTime != this->Mesh->GetBuildTime())
  {
    std::string error;
    if (!this->Kernel->SetMesh(this->Mesh, error))
    {
      this->LastError = error;
      this->ReportError("The CPU ray caster cannot use the mesh: " + error + ".");
      return;
    }
    this->KernelMeshTime = this->Mesh->GetBuildTime();
    this->KernelTFTime = 0;
  }
  if (this->KernelTFTime != this->TransferFunctionTime)
  {
    this->Kernel->SetTransferFunction(*this->TransferFunction);
    this->KernelTFTime = this->TransferFunctionTime;
  }
  tv::blend::Params blend;
  this->GetBlendParams(vol, blend.Mode, blend.UnitDistance, blend.ScalarRange);
  this->Kernel->SetBlend(blend);
  if (!this->PrepareIsoSurfaces(vol, blend.Mode))
  {
    return;
  }
  int vw = 0, vh = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&vw, &vh, &x0, &y0);
  if (vw <= 0 || vh <= 0)
  {
    return;
  }
  this->LastImageSampleDistance = this->ChooseSampleDistance(ren);
  const int w = std::max(1, static_cast<int>(std::lround(vw / this->LastImageSampleDistance)));
  const int h = std::max(1, static_cast<int>(std::lround(vh / this->LastImageSampleDistance)));
  // The rays unproject NDC into the mesh's frame (the volume's matrix places it).
  tvCameraFrame camera;
  const double noShift[3] = { 0, 0, 0 };
  if (!camera.Compute(ren, vol->GetMatrix(), noShift))
  {
    return;
  }
  // The clipping planes in the rays' frame.
  tv::clip::Planes clip;
  if (!this->GetClipPlanes(camera.MeshToWorld, clip))
  {
    return;
  }
  this->Kernel->SetClipPlanes(clip);
  if (!this->SetShading(ren, vol, camera.MeshToWorld))
  {
    return;
  }
  // The depth of what is already drawn: every ray ends there.
  // (The buffers keep their size between frames: no allocation or clearing per frame; the
  // kernel writes every pixel of the image.)
  std::vector<float>& full = this->WindowDepth;
  full.resize(static_cast<size_t>(vw) * vh);
  ren->GetRenderWindow()->GetZbufferData(x0, y0, x0 + vw - 1, y0 + vh - 1, full.data());
  const float* depth = full.data();
  if (w != vw || h != vh)
  {
    this->Depth.resize(static_cast<size_t>(w) * h);
    depth = this->Depth.data();
    for (int j = 0; j < h; ++j)
    {
      const int fj = std::min(vh - 1, static_cast<int>((j + 0.5) * vh / h));
      for (int i = 0; i < w; ++i)
      {
        const int fi = std::min(vw - 1, static_cast<int>((i + 0.5) * vw / w));
        this->Depth[static_cast<size_t>(j) * w + i] = full[static_cast<size_t>(fj) * vw + fi];
      }
    }
  }
  this->Image.resize(static_cast<size_t>(w) * h * 4);
  tv::CPURayCaster::Frame f;
  f.InverseComposite = camera.ClipToMesh;
  f.Width = w;
  f.Height = h;
  f.WindowDepth = depth;
  f.RGBA = this->Image.data();
  f.Mode = this->LastIntegrationMode == Constant
    ? tv::CPURayCaster::Constant
    : (this->LastIntegrationMode == Exact ? tv::CPURayCaster::Exact
                                          : tv::CPURayCaster::PartialPreIntegrated);
  f.Termination = this->EarlyRayTermination;
  f.Threads = this->NumberOfThreads;
  const double t0 = vtkTimerLog::GetUniversalTime();
  this->BrokenWalks = this->Kernel->Render(f);
  this->LastRayCastMilliseconds = 1e3 * (vtkTimerLog::GetUniversalTime() - t0);
  if (!this->LastFrameInteractive)
  {
    this->LastFullRayCastSeconds = 1e-3 * this->LastRayCastMilliseconds;
  }
  if (this->BrokenWalks > 0)
  {
    vtkWarningMacro(<< this->BrokenWalks
                    << " rays had a broken walk (step bound or lost at an edge); their pixels "
                       "may be wrong.");
  }
  if (this->CaptureFloatImage)
  {
    this->CapturedImage = this->Image;
    this->CapturedSize[0] = w;
    this->CapturedSize[1] = h;
  }
  this->DrawImage(ren, w, h);
}

bool vtkTetraCPURayCastMapper::SetShading(
  vtkRenderer* ren, vtkVolume* vol, const double meshToWorld[16])
{
  tv::shade::Model model;
  if (!this->GetShading(ren, vol, meshToWorld, "The CPU ray caster", model))
  {
    return false;
  }
  this->Kernel->SetShading(model, this->Mesh);
  return true;
}

bool vtkTetraCPURayCastMapper::SupportsBlendMode(int mode) const
{
  return tv::blend::IsSupported(mode);
}

void vtkTetraCPURayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  tv::PrintFields(os, indent, "NumberOfThreads", this->NumberOfThreads, "IsoSurfaceMode",
    this->IsoSurfaceMode, "LastIsoSurfaces", this->LastIsoSurfaces, "EarlyRayTermination",
    this->EarlyRayTermination, "ImageSampleDistance", this->ImageSampleDistance,
    "AutoAdjustSampleDistances", this->AutoAdjustSampleDistances, "InteractiveUpdateRate",
    this->InteractiveUpdateRate, "MinimumInteractiveSampleDistance",
    this->MinimumInteractiveSampleDistance, "MaximumImageSampleDistance",
    this->MaximumImageSampleDistance, "LastImageSampleDistance", this->LastImageSampleDistance,
    "LastFrameInteractive", this->LastFrameInteractive, "BrokenWalks", this->BrokenWalks,
    "LastRayCastMilliseconds", this->LastRayCastMilliseconds);
}
