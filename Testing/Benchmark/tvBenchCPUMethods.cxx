// SPDX-License-Identifier: BSD-3-Clause
// The module's CPU ray caster as tetra-bench methods:
//   cpu-constant, cpu-partial, cpu-exact   vtkTetraCPURayCastMapper (tvCPURayCaster.h) in each
//       integration mode, on tetra-bench --threads N threads (default: all cores; the result's
//       "threads" field says how many ran).
// Images are the mapper's float image of the frame (premultiplied, the volume alone, before
// it is drawn into the window), copied outside the ray casting; the frame time includes the
// depth readback and the drawing.
// first_interactive_ms: a frame of pose 1 with the window at an interactive DesiredUpdateRate
// (15), cast at the reduced resolution the mapper picks ("interactive_sample_distance").
#include "tvBenchMethod.h"

#include "vtkTetraCPURayCastMapper.h"
#include "vtkTetraMesh.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <sstream>
#include <thread>

namespace tv
{
namespace
{
class CPURayCastMethod : public MapperBenchMethod<vtkTetraCPURayCastMapper>
{
public:
  CPURayCastMethod(const char* name, int mode)
    : MapperBenchMethod("no float image from the CPU ray caster")
    , MethodName(name)
    , Mode(mode)
  {
  }

  std::string Name() const override { return this->MethodName; }

  bool Supported(const BenchContext& ctx, std::string& reason) override
  {
    return HasTetMesh(ctx, reason);
  }

  bool SupportsBlendMode(int mode, std::string& reason) const override
  {
    reason = "not a blend mode it draws";
    return this->Mapper->SupportsBlendMode(mode);
  }

  bool SupportsIsoSurfaces(std::string&) const override { return true; }

  bool Setup(const BenchContext& ctx, std::string&) override
  {
    this->Ctx = ctx;
    this->Mapper->SetIntegrationMode(this->Mode);
    this->Mapper->SetIsoSurfaceMode(ctx.Scene->IsoSurfaceMode);
    this->Mapper->SetBlendMode(ctx.Scene->BlendMode);
    this->Mapper->SetNumberOfThreads(BenchThreads());
    this->Mapper->CaptureFloatImageOn();
    AddSceneVolume(ctx, this->Mapper.Get(), ctx.Mesh->GetTetrahedralGrid(), this->Volume);
    return true;
  }

  // While the camera moves: the render window at vtkRenderWindowInteractor's default
  // DesiredUpdateRate (15 frames per second); the mapper picks a reduced resolution.
  bool BeginInteraction() override
  {
    this->StillRate = this->Ctx.Window->GetDesiredUpdateRate();
    this->Ctx.Window->SetDesiredUpdateRate(15.0);
    return true;
  }

  void EndInteraction() override
  {
    this->InteractiveDistance = this->Mapper->GetLastImageSampleDistance();
    this->Ctx.Window->SetDesiredUpdateRate(this->StillRate);
  }

  BytesFigure GpuBytesPerTet() const override
  {
    return BytesFigure{ true, 0.0, "no GPU memory (the image is drawn as one texture)" };
  }

  BytesFigure HostBytesPerTet() const override
  {
    BytesFigure f;
    f.Known = true;
    f.BytesPerTet = this->Mapper->GetHostBytesPerTet();
    const double model = this->Mapper->GetMesh()->GetHostBytesPerTet();
    std::ostringstream os;
    os.precision(3);
    os << std::fixed << "vtkTetraMesh model " << model << " B plus the caster's "
       << f.BytesPerTet - model << " B per tet: its per-tet records (32 B), float points and "
       << "scalars, boundary-face BVH, the BVH of the faces around the skipped empty space, "
       << "the last frame's entry faces binned per tile (and the tets' BVH when the camera is "
       << "inside)";
    f.Note = os.str();
    return f;
  }

  std::vector<std::pair<std::string, std::string>> Notes() const override
  {
    return { { "integration",
      vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(
        this->Mapper->GetLastIntegrationMode()) } };
  }

  std::vector<std::pair<std::string, double>> NumericNotes() const override
  {
    const int n =
      BenchThreads() > 0 ? BenchThreads() : static_cast<int>(std::thread::hardware_concurrency());
    return { { "threads", static_cast<double>(n) },
      { "ray_cast_ms", this->Mapper->GetLastRayCastMilliseconds() },
      { "interactive_sample_distance", this->InteractiveDistance } };
  }

private:
  std::string MethodName;
  int Mode;
  double StillRate = 0.0001;
  double InteractiveDistance = 0.0;
};
}

std::unique_ptr<BenchMethod> MakeCPURayCastMethod(int mode)
{
  const char* name = mode == 1 ? "cpu-constant" : (mode == 3 ? "cpu-partial" : "cpu-exact");
  return std::unique_ptr<BenchMethod>(new CPURayCastMethod(name, mode));
}
} // namespace tv
