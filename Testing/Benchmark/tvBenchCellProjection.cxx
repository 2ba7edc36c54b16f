// SPDX-License-Identifier: BSD-3-Clause
// vtkOpenGLCellProjectionMapper (GPU cell projection, Weiler et al. 2003) as tetra-bench
// methods, one per integration mode:
//   cp-constant  Constant             colour and attenuation averaged at the segment's ends
//   cp-preint    PreIntegrated        Roettger et al. 2000 (s_f, s_b, l) table
//   cp-partial   PartialPreIntegrated Moreland & Angel 2004 psi table, split at TF nodes
//   cp-exact     Exact                split at TF nodes, closed form per piece on the GPU
// Every blend mode: the -mip scene variants draw unsorted (the sort note says "none"), with
// exact per-segment kernels whatever the integration mode.
// The image is the mapper's own float capture (its RGBA32F target: the volume alone,
// premultiplied, row 0 at the bottom), so no 8-bit quantisation enters its error.
#include "tvBenchMethod.h"

#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkTetraMesh.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <sstream>

namespace tv
{
namespace
{
class CellProjectionMethod : public MapperBenchMethod<vtkOpenGLCellProjectionMapper>
{
public:
  explicit CellProjectionMethod(int mode)
    : MapperBenchMethod("the mapper captured no float image of the window's size")
    , Mode(mode)
  {
  }

  std::string Name() const override
  {
    switch (this->Mode)
    {
      case vtkTetraGPUVolumeMapper::Constant:
        return "cp-constant";
      case vtkTetraGPUVolumeMapper::PreIntegrated:
        return "cp-preint";
      case vtkTetraGPUVolumeMapper::PartialPreIntegrated:
        return "cp-partial";
      default:
        return "cp-exact";
    }
  }

  bool Supported(const BenchContext& ctx, std::string& reason) override
  {
    if (!ctx.Scene || !ctx.Scene->Grid)
    {
      reason = "no mesh";
      return false;
    }
    return true;
  }

  bool SupportsBlendMode(int mode, std::string& reason) const override
  {
    reason = "not a blend mode it draws";
    return this->Mapper->SupportsBlendMode(mode);
  }

  bool SupportsIsoSurfaces(std::string&) const override { return true; }

  bool Setup(const BenchContext& ctx, std::string& error) override
  {
    this->Ctx = ctx;
    this->Mapper->SetIntegrationMode(this->Mode);
    this->Mapper->SetBlendMode(ctx.Scene->BlendMode);
    this->Mapper->SetIsoSurfaceMode(ctx.Scene->IsoSurfaceMode);
    this->Mapper->CaptureFloatImageOn();
    AddSceneVolume(ctx, this->Mapper.Get(), ctx.Scene->Grid, this->Volume);
    error.clear();
    return true;
  }

  BytesFigure GpuBytesPerTet() const override
  {
    return BytesFigure{ this->Mapper->GetMesh()->GetNumberOfTets() > 0,
      this->Mapper->GetGPUBytesPerTet(),
      "points + tets (+ cell scalars, + the normals with Shade) buffer textures and the order "
      "buffer, as allocated; for a mesh with overlapping tets also the neighbours and the "
      "per-pixel fragment pool" };
  }

  BytesFigure HostBytesPerTet() const override
  {
    return BytesFigure{ this->Mapper->GetMesh()->GetNumberOfTets() > 0,
      this->Mapper->GetHostBytesPerTet(), "vtkTetraMesh model + visibility flags" };
  }

  std::vector<std::pair<std::string, std::string>> Notes() const override
  {
    std::vector<std::pair<std::string, std::string>> notes;
    const vtkIdType nt = this->Mapper->GetMesh()->GetNumberOfTets();
    notes.emplace_back("sort", this->Mapper->GetLastSortName());
    notes.emplace_back("culled_tets", std::to_string(this->Mapper->GetCulledTets()));
    notes.emplace_back("drawn_tets", std::to_string(this->Mapper->GetLastDrawnTets()));
    notes.emplace_back("tets", std::to_string(nt));
    std::ostringstream s;
    s << this->Mapper->GetLastSortSeconds() * 1000.0;
    notes.emplace_back("sort_ms", s.str());
    if (this->Mode == vtkTetraGPUVolumeMapper::PreIntegrated)
    {
      std::ostringstream t;
      t << this->Mapper->GetLastTableBuildSeconds() * 1000.0;
      notes.emplace_back("preint_table_build_ms", t.str());
    }
    return notes;
  }

  void TearDown() override
  {
    MapperBenchMethod::TearDown();
    this->Mapper->ReleaseGraphicsResources(this->Ctx.Window);
  }

private:
  int Mode;
};
}

std::unique_ptr<BenchMethod> MakeCellProjectionMethod(int mode)
{
  return std::unique_ptr<BenchMethod>(new CellProjectionMethod(mode));
}
} // namespace tv
