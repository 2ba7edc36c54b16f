// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraCPURayCastMapper.h"

#include "tvCPURayCaster.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkRayCastImageDisplayHelper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTimerLog.h"
#include "vtkVolume.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkTetraCPURayCastMapper);

vtkTetraCPURayCastMapper::vtkTetraCPURayCastMapper()
  : Kernel(new tv::CPURayCaster)
{
  this->Display = vtkRayCastImageDisplayHelper::New();
  if (this->Display)
  {
    this->Display->PreMultipliedColorsOn();
  }
}

vtkTetraCPURayCastMapper::~vtkTetraCPURayCastMapper()
{
  if (this->Display)
  {
    this->Display->Delete();
  }
}

void vtkTetraCPURayCastMapper::ReleaseGraphicsResources(vtkWindow*) {}

double vtkTetraCPURayCastMapper::GetHostBytesPerTet() const
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  return nt ? this->Mesh->GetHostBytesPerTet() +
      static_cast<double>(this->Kernel->GetHostBytes()) / static_cast<double>(nt)
            : 0.0;
}

namespace
{
// Window depth in [0, 1] of the nearest corner of the volume's bounds (0 when the eye is
// inside them), the depth vtkUnstructuredGridVolumeRayCastMapper draws its image at.
float NearestBoundsDepth(vtkRenderer* ren, vtkVolume* vol, double aspect)
{
  double b[6];
  vol->GetBounds(b);
  vtkCamera* cam = ren->GetActiveCamera();
  vtkMatrix4x4* m = cam->GetCompositeProjectionTransformMatrix(aspect, 0.0, 1.0);
  double minZ = 1.0;
  for (int c = 0; c < 8; ++c)
  {
    double p[4] = { b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + ((c >> 2) & 1)], 1.0 }, q[4];
    m->MultiplyPoint(p, q);
    if (!(q[3] > 0.0))
    {
      return 0.0f;
    }
    minZ = std::min(minZ, q[2] / q[3]);
  }
  return static_cast<float>(std::min(std::max(minZ, 0.0), 1.0));
}
}

void vtkTetraCPURayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->BrokenWalks = 0;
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
  int vw = 0, vh = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&vw, &vh, &x0, &y0);
  if (vw <= 0 || vh <= 0)
  {
    return;
  }
  const int w = std::max(1, static_cast<int>(std::lround(vw / this->ImageSampleDistance)));
  const int h = std::max(1, static_cast<int>(std::lround(vh / this->ImageSampleDistance)));
  const double aspect = static_cast<double>(vw) / vh;
  // World (the volume's model matrix) to NDC, and its inverse for the rays.
  vtkNew<vtkMatrix4x4> fwd, inv;
  vtkMatrix4x4::Multiply4x4(
    ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0),
    vol->GetMatrix(), fwd);
  vtkMatrix4x4::Invert(fwd, inv);
  double m[16];
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      m[4 * r + c] = inv->GetElement(r, c);
    }
  }
  // The depth of what is already drawn: every ray ends there.
  std::vector<float> full(static_cast<size_t>(vw) * vh);
  ren->GetRenderWindow()->GetZbufferData(x0, y0, x0 + vw - 1, y0 + vh - 1, full.data());
  if (w == vw && h == vh)
  {
    this->Depth.swap(full);
  }
  else
  {
    this->Depth.resize(static_cast<size_t>(w) * h);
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
  this->Image.assign(static_cast<size_t>(w) * h * 4, 0.0f);
  tv::CPURayCaster::Frame f;
  f.InverseComposite = m;
  f.Width = w;
  f.Height = h;
  f.WindowDepth = this->Depth.data();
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
  if (!this->Display)
  {
    return;
  }
  this->Bytes.resize(this->Image.size());
  for (size_t i = 0; i < this->Image.size(); ++i)
  {
    const float v = std::min(std::max(this->Image[i], 0.0f), 1.0f);
    this->Bytes[i] = static_cast<unsigned char>(v * 255.0f + 0.5f);
  }
  int memSize[2] = { w, h }, viewSize[2] = { vw, vh }, inUse[2] = { w, h }, origin[2] = { 0, 0 };
  this->Display->RenderTexture(vol, ren, memSize, viewSize, inUse, origin,
    NearestBoundsDepth(ren, vol, aspect), this->Bytes.data());
}

bool vtkTetraCPURayCastMapper::SupportsBlendMode(int mode) const
{
  return tv::blend::IsSupported(mode);
}

void vtkTetraCPURayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "EarlyRayTermination: " << this->EarlyRayTermination << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "BrokenWalks: " << this->BrokenWalks << "\n";
  os << indent << "LastRayCastMilliseconds: " << this->LastRayCastMilliseconds << "\n";
}
