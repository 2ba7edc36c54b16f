// SPDX-License-Identifier: BSD-3-Clause
// The method table of tetra-bench: the one registration point of the methods.
#include "tvBenchMethod.h"

#include "vtkPiecewiseFunction.h"
#include "vtkTetraMesh.h"
#include "vtkVolumeProperty.h"

namespace tv
{

const std::vector<BenchMethodEntry>& BenchMethods()
{
  // Adding a method = one entry here plus its class:
  //  1. write a class deriving from tv::BenchMethod (tvBenchMethod.h) in its own
  //     Testing/Benchmark/tvBench<Something>.cxx (picked up by the glob in
  //     Testing/Benchmark/CMakeLists.txt), with a factory std::unique_ptr<BenchMethod> MakeX();
  //  2. declare the factory in tvBenchMethod.h;
  //  3. add { "name", MakeX, inAll, "summary" } below, in the order "--method all" runs it.
  // The harness (tvBenchRun.cxx) does the timing, accuracy, isolation and JSON; a method
  // only sets up, renders a pose, reads its image back and edits its TF. The names are
  // docs/design.md section 6's: later entries are vtk-projected-tetra-mpvo (VTK's mapper with
  // vtkMPVOVisibilitySort), cp-constant, cp-preint, cp-partial, cp-exact
  // (vtkOpenGLCellProjectionMapper's modes), rc-constant, rc-preint, rc-partial, rc-exact
  // (vtkOpenGLTetraRayCastMapper's modes) and auto (vtkTetraVolumeMapper).
  static const std::vector<BenchMethodEntry> table = {
    { "reference", MakeReferenceMethod, true,
      "vtkTetraReferenceRenderer: exact CPU reference (views 0 and 1, cached)" },
    { "vtk-projected-tetra", MakeVTKProjectedTetraMethod, true,
      "vtkProjectedTetrahedraMapper (cell-centre sort)" },
    { "vtk-projected-tetra-mpvo", MakeVTKProjectedTetraMPVOMethod, true,
      "vtkProjectedTetrahedraMapper with our exact order (MPVO; XMPVO if non-convex)" },
    { "vtk-bunyk", [] { return MakeVTKBunykMethod(true); }, true,
      "vtkUnstructuredGridVolumeRayCastMapper + vtkUnstructuredGridLinearRayIntegrator" },
    { "vtk-bunyk-default", [] { return MakeVTKBunykMethod(false); }, false,
      "vtkUnstructuredGridVolumeRayCastMapper with the integrator it picks itself" },
    { "vtk-zsweep", MakeVTKZSweepMethod, true,
      "vtkUnstructuredGridVolumeZSweepMapper + vtkUnstructuredGridLinearRayIntegrator" },
    { "vtk-resample", MakeVTKResampleMethod, true,
      "vtkResampleToImage 128^3 + vtkGPUVolumeRayCastMapper (ParaView's Resample To Image)" },
    { "cp-constant", [] { return MakeCellProjectionMethod(1); }, true,
      "vtkOpenGLCellProjectionMapper, Constant (colour and attenuation averaged at the ends)" },
    { "cp-preint", [] { return MakeCellProjectionMethod(2); }, true,
      "vtkOpenGLCellProjectionMapper, PreIntegrated (Roettger et al. 2000 table)" },
    { "cp-partial", [] { return MakeCellProjectionMethod(3); }, true,
      "vtkOpenGLCellProjectionMapper, PartialPreIntegrated (Moreland & Angel 2004 psi table)" },
    { "cp-exact", [] { return MakeCellProjectionMethod(4); }, true,
      "vtkOpenGLCellProjectionMapper, Exact (split at every TF node on the GPU)" },
    { "rc-constant", [] { return MakeRayCastMethod(1, true); }, true,
      "vtkOpenGLTetraRayCastMapper, Constant integration" },
    { "rc-preint", [] { return MakeRayCastMethod(2, true); }, true,
      "vtkOpenGLTetraRayCastMapper, PreIntegrated (3D table)" },
    { "rc-partial", [] { return MakeRayCastMethod(3, true); }, true,
      "vtkOpenGLTetraRayCastMapper, PartialPreIntegrated (psi table)" },
    { "rc-exact", [] { return MakeRayCastMethod(4, true); }, true,
      "vtkOpenGLTetraRayCastMapper, Exact (split at TF nodes, closed form)" },
    { "rc-exact-noskip", [] { return MakeRayCastMethod(4, false); }, false,
      "rc-exact without empty-space skipping (what skipping saves)" },
    { "cpu-constant", [] { return MakeCPURayCastMethod(1); }, true,
      "vtkTetraCPURayCastMapper, Constant (multithreaded CPU ray casting)" },
    { "cpu-partial", [] { return MakeCPURayCastMethod(3); }, true,
      "vtkTetraCPURayCastMapper, PartialPreIntegrated (psi table)" },
    { "cpu-exact", [] { return MakeCPURayCastMethod(4); }, true,
      "vtkTetraCPURayCastMapper, Exact (split at TF nodes, closed form)" },
    { "auto", MakeAutoMethod, true,
      "vtkTetraVolumeMapper (CPU ray casting on software GL, else GPU ray casting, else cell "
      "projection)" },
    { "auto-tol", [] { return MakeAutoToleranceMethod(1.0 / 255.0); }, false,
      "vtkTetraVolumeMapper with an integration tolerance of 1/255 (the cheapest mode "
      "estimated to meet it; see \"integration\", \"estimated_error\")" },
  };
  return table;
}

bool HasTetMesh(const BenchContext& ctx, std::string& reason)
{
  if (!ctx.Scene || !ctx.Mesh || !ctx.Mesh->GetTetrahedralGrid())
  {
    reason = "no mesh";
    return false;
  }
  return true;
}

int& BenchThreads()
{
  static int threads = 0;
  return threads;
}

const BenchMethodEntry* FindBenchMethod(const std::string& name)
{
  for (const auto& e : BenchMethods())
  {
    if (name == e.Name)
    {
      return &e;
    }
  }
  return nullptr;
}

void OpacityNudge::Apply(vtkVolumeProperty* property)
{
  this->Restore();
  vtkPiecewiseFunction* f = property ? property->GetScalarOpacity() : nullptr;
  if (!f || f->GetSize() == 0)
  {
    return;
  }
  // An interior node (the middle one) goes up by 0.01; Restore puts the saved value back
  // bit for bit (the reference cache key hashes the nodes).
  this->Function = f;
  this->Node = f->GetSize() / 2;
  f->GetNodeValue(this->Node, this->Saved);
  double v[4] = { this->Saved[0], this->Saved[1] + 0.01, this->Saved[2], this->Saved[3] };
  f->SetNodeValue(this->Node, v);
}

void OpacityNudge::Restore()
{
  if (this->Function && this->Node >= 0)
  {
    this->Function->SetNodeValue(this->Node, this->Saved);
  }
  this->Function = nullptr;
  this->Node = -1;
}

} // namespace tv
