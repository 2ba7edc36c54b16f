// SPDX-License-Identifier: BSD-3-Clause
// The module's GPU ray caster and its automatic mapper as tetra-bench methods:
//   rc-constant, rc-preint, rc-partial, rc-exact   vtkOpenGLTetraRayCastMapper (Weiler et al.
//       2003 walk through face adjacency, Espinha & Celes compact data) in each integration
//       mode; rc-exact-noskip: rc-exact without empty-space skipping (what skipping saves)
//   auto   vtkTetraVolumeMapper (the CPU ray caster on a software GL, else GPU ray casting where
//          it can run, cell projection otherwise); "auto_method" says which one drew, and
//          when the CPU caster did, "threads" and "ray_cast_ms" are given as for cpu-exact
//   auto-tol  auto with an integration tolerance (the cheapest mode estimated to meet it)
// Images are read back from the mapper's RGBA32F target (premultiplied, the volume alone),
// outside the timed frames (ReadBackLastFloatImage), so no readback is in ms_per_frame.
#include "tvBenchMethod.h"

#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraCPURayCastMapper.h"
#include "vtkTetraMesh.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <sstream>
#include <thread>

namespace tv
{
namespace
{
class RayCastMethod : public BenchMethod
{
public:
  RayCastMethod(
    const char* name, int mode, bool automatic, bool skipping = true, double tolerance = 0.0)
    : MethodName(name)
    , Mode(mode)
    , Automatic(automatic)
    , Skipping(skipping)
    , Tolerance(tolerance)
  {
  }

  std::string Name() const override { return this->MethodName; }

  bool Supported(const BenchContext& ctx, std::string& reason) override
  {
    if (!HasTetMesh(ctx, reason))
    {
      return false;
    }
    if (!this->Automatic && !vtkOpenGLTetraRayCastMapper::IsSupported(ctx.Window, reason))
    {
      return false;
    }
    return true;
  }

  // The ray caster shades the volume (and vtkTetraVolumeMapper passes Shade to every method).
  bool SupportsShading(std::string&) const override { return true; }

  bool SupportsBlendMode(int mode, std::string& reason) const override
  {
    // vtkTetraVolumeMapper draws every mode the ray caster does (by the CPU ray caster where
    // ray casting falls back).
    reason = "not a blend mode it draws";
    return this->RC->SupportsBlendMode(mode);
  }

  bool SupportsClipPlanes(std::string&) const override { return true; }

  // The ray caster draws them (and vtkTetraVolumeMapper passes them to it).
  bool SupportsIsoSurfaces(std::string&) const override { return true; }

  bool Setup(const BenchContext& ctx, std::string&) override
  {
    this->Ctx = ctx;
    vtkUnstructuredGridVolumeMapper* m = nullptr;
    if (this->Automatic)
    {
      m = this->Auto;
      this->Auto->SetIntegrationMode(this->Mode);
      this->Auto->SetIntegrationTolerance(this->Tolerance);
      this->Auto->SetIsoSurfaceMode(ctx.Scene->IsoSurfaceMode);
      this->Auto->GetCPURayCastMapper()->SetNumberOfThreads(BenchThreads());
    }
    else
    {
      m = this->RC;
      this->RC->SetIntegrationMode(this->Mode);
      this->RC->SetEmptySpaceSkipping(this->Skipping);
    }
    m->SetBlendMode(ctx.Scene->BlendMode);
    this->RC->SetIsoSurfaceMode(ctx.Scene->IsoSurfaceMode);
    this->Auto->SetIsoSurfaceMode(ctx.Scene->IsoSurfaceMode);
    AddSceneVolume(ctx, m, ctx.Mesh->GetTetrahedralGrid(), this->Volume);
    return true;
  }

  bool RenderFrame(const CameraPose& pose, std::string& error) override
  {
    ApplyPose(pose, this->Ctx.Renderer->GetActiveCamera());
    this->Ctx.Window->Render();
    this->Ctx.Window->WaitForCompletion();
    vtkTetraGPUVolumeMapper* gpu = this->GPU();
    if (gpu && !gpu->GetLastError().empty())
    {
      error = gpu->GetLastError();
      return false;
    }
    return true;
  }

  bool ReadImage(std::vector<float>& rgba, std::string& error) override
  {
    bool ok =
      this->Automatic ? this->Auto->ReadBackLastFloatImage() : this->RC->ReadBackLastFloatImage();
    if (!ok && this->Automatic && this->Auto->GetLastMethod() != vtkTetraVolumeMapper::RayCast)
    {
      // Auto drew this view with cell projection or the CPU caster, which capture only within
      // a frame: draw the same view again with the capture on (outside the timed frames).
      this->Auto->CaptureFloatImageOn();
      this->Ctx.Window->Render();
      this->Ctx.Window->WaitForCompletion();
      this->Auto->CaptureFloatImageOff();
      ok = true;
    }
    vtkNew<vtkFloatArray> a;
    int size[2] = { 0, 0 };
    ok = ok &&
      (this->Automatic ? this->Auto->GetLastFloatImage(a, size)
                       : this->RC->GetLastFloatImage(a, size));
    if (!ok || size[0] != this->Ctx.Width || size[1] != this->Ctx.Height)
    {
      error = "no float image of the window's size from the mapper";
      return false;
    }
    rgba.assign(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
    return true;
  }

  bool ReadbackIsFloat() const override { return true; }

  bool ChangeTransferFunction(int step, std::string&) override
  {
    return this->Nudge.Step(step, this->Ctx.Scene->Property);
  }

  BytesFigure GpuBytesPerTet() const override
  {
    BytesFigure f;
    vtkOpenGLTetraRayCastMapper* rc =
      this->Automatic ? this->Auto->GetRayCastMapper() : this->RC.Get();
    if (this->RanOnCPU())
    {
      f.Known = true;
      f.BytesPerTet = 0.0;
      f.Note = "auto ran the CPU ray caster: no GPU memory (the image is drawn as one texture)";
      return f;
    }
    if (this->Automatic && this->Auto->GetLastMethod() != vtkTetraVolumeMapper::RayCast)
    {
      f.Note = "auto fell back to cell projection: " + this->Auto->GetLastFallbackReason();
      return f;
    }
    f.Known = true;
    f.BytesPerTet = rc->GetGPUBytesPerTet();
    f.Note = "allocated mesh buffers: points (16 B each), tets and neighbours (16 + 16 B), "
             "boundary faces (4 B each), visibility flags (1 B), with Shade the normals (16 B per "
             "tet, flat, or per point, smooth); per-pixel targets not counted";
    return f;
  }

  BytesFigure HostBytesPerTet() const override
  {
    BytesFigure f;
    vtkOpenGLTetraRayCastMapper* rc =
      this->Automatic ? this->Auto->GetRayCastMapper() : this->RC.Get();
    f.Known = true;
    if (this->RanOnCPU())
    {
      f.BytesPerTet = this->Auto->GetCPURayCastMapper()->GetHostBytesPerTet();
      f.Note = "auto ran the CPU ray caster: vtkTetraMesh model plus the caster's per-tet data";
      return f;
    }
    f.BytesPerTet = rc->GetHostBytesPerTet();
    f.Note = "vtkTetraMesh model plus the visibility flags";
    return f;
  }

  std::vector<std::pair<std::string, std::string>> Notes() const override
  {
    vtkOpenGLTetraRayCastMapper* rc =
      this->Automatic ? this->Auto->GetRayCastMapper() : this->RC.Get();
    vtkTetraGPUVolumeMapper* drew = this->RanOnCPU()
      ? static_cast<vtkTetraGPUVolumeMapper*>(this->Auto->GetCPURayCastMapper())
      : static_cast<vtkTetraGPUVolumeMapper*>(rc);
    std::vector<std::pair<std::string, std::string>> n = {
      { "integration",
        vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(drew->GetLastIntegrationMode()) },
      { "step_bound_hits", std::to_string(rc->GetStepBoundHits()) },
      { "layers", std::to_string(rc->GetLastLayers()) },
      { "culled_tets", std::to_string(rc->GetCulledTets()) },
      { "empty_space_skipping", rc->GetEmptySpaceSkipping() ? "on" : "off" },
    };
    if (this->Automatic)
    {
      const int last = this->Auto->GetLastMethod();
      n.emplace_back("auto_method",
        last == vtkTetraVolumeMapper::RayCast
          ? "ray casting"
          : (last == vtkTetraVolumeMapper::CPURayCast ? "cpu ray casting" : "cell projection"));
      if (this->Tolerance > 0.0)
      {
        std::ostringstream t, e;
        t << this->Tolerance;
        e << this->GPU()->GetLastEstimatedError();
        n.emplace_back("integration_tolerance", t.str());
        n.emplace_back("estimated_error", e.str());
      }
      if (!this->Auto->GetLastFallbackReason().empty())
      {
        n.emplace_back("fallback_reason", this->Auto->GetLastFallbackReason());
      }
    }
    return n;
  }

  std::vector<std::pair<std::string, double>> NumericNotes() const override
  {
    if (!this->RanOnCPU())
    {
      return {};
    }
    const int n =
      BenchThreads() > 0 ? BenchThreads() : static_cast<int>(std::thread::hardware_concurrency());
    return { { "threads", static_cast<double>(n) },
      { "ray_cast_ms", this->Auto->GetCPURayCastMapper()->GetLastRayCastMilliseconds() } };
  }

  void TearDown() override
  {
    if (this->Ctx.Renderer)
    {
      this->Ctx.Renderer->RemoveVolume(this->Volume);
    }
  }

private:
  bool RanOnCPU() const
  {
    return this->Automatic && this->Auto->GetLastMethod() == vtkTetraVolumeMapper::CPURayCast;
  }

  /// The mapper whose errors and estimates count: the one auto drew with, or RC.
  vtkTetraGPUVolumeMapper* GPU() const
  {
    if (this->RanOnCPU())
    {
      return this->Auto->GetCPURayCastMapper();
    }
    return this->Automatic ? static_cast<vtkTetraGPUVolumeMapper*>(this->Auto->GetRayCastMapper())
                           : static_cast<vtkTetraGPUVolumeMapper*>(this->RC.Get());
  }

  std::string MethodName;
  int Mode;
  bool Automatic;
  bool Skipping;
  double Tolerance;
  BenchContext Ctx;
  OpacityNudge Nudge;
  vtkNew<vtkOpenGLTetraRayCastMapper> RC;
  vtkNew<vtkTetraVolumeMapper> Auto;
  vtkNew<vtkVolume> Volume;
};
}

std::unique_ptr<BenchMethod> MakeRayCastMethod(int integrationMode, bool emptySpaceSkipping)
{
  const char* name = "rc-exact";
  switch (integrationMode)
  {
    case vtkTetraGPUVolumeMapper::Constant:
      name = "rc-constant";
      break;
    case vtkTetraGPUVolumeMapper::PreIntegrated:
      name = "rc-preint";
      break;
    case vtkTetraGPUVolumeMapper::PartialPreIntegrated:
      name = "rc-partial";
      break;
    default:
      name = emptySpaceSkipping ? "rc-exact" : "rc-exact-noskip";
      break;
  }
  return std::unique_ptr<BenchMethod>(
    new RayCastMethod(name, integrationMode, false, emptySpaceSkipping));
}

std::unique_ptr<BenchMethod> MakeAutoMethod()
{
  return std::unique_ptr<BenchMethod>(
    new RayCastMethod("auto", vtkTetraGPUVolumeMapper::Auto, true));
}

std::unique_ptr<BenchMethod> MakeAutoToleranceMethod(double tolerance)
{
  return std::unique_ptr<BenchMethod>(
    new RayCastMethod("auto-tol", vtkTetraGPUVolumeMapper::Auto, true, true, tolerance));
}

} // namespace tv
