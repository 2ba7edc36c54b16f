// SPDX-License-Identifier: BSD-3-Clause
// VTK's own unstructured-grid volume mappers as tetra-bench methods:
//   vtk-projected-tetra  vtkProjectedTetrahedraMapper (Shirley & Tuchman 1990 projected
//                        tetrahedra, Wylie et al. 2002, cell-centre depth sort)
//   vtk-bunyk            vtkUnstructuredGridVolumeRayCastMapper (Bunyk et al. 1997 ray caster)
//                        with vtkUnstructuredGridLinearRayIntegrator (VTK's exact integrator
//                        for linear colour and attenuation); vtk-bunyk-default: the same
//                        mapper with the integrator it picks by itself
//   vtk-zsweep           vtkUnstructuredGridVolumeZSweepMapper (Farias et al. 2000) with the
//                        linear integrator
//   vtk-resample         ParaView's "Resample To Image" path: vtkResampleToImage at 128^3,
//                        then vtkGPUVolumeRayCastMapper with the same volume property
//
// What these leave in the framebuffer. The renderer clears to transparent black
// (background 0, background alpha 0) and each mapper blends over it:
// - projected tetra draws back to front with glBlendFuncSeparate(SRC_ALPHA,
//   ONE_MINUS_SRC_ALPHA, ONE, ONE_MINUS_SRC_ALPHA) into a float FBO that is then blitted
//   into the window's framebuffer: over transparent black the RGB channels hold
//   sum c_i a_i prod(1 - a_j) (premultiplied colour) and alpha the "over" accumulation
//   1 - prod(1 - a_i), i.e. exactly the premultiplied RGBA of the design;
// - Bunyk and ZSweep composite front to back on the CPU into an 8-bit premultiplied RGBA
//   image that vtkRayCastImageDisplayHelper draws with (ONE, ONE_MINUS_SRC_ALPHA):
//   over transparent black the framebuffer receives that image unchanged;
// - vtkGPUVolumeRayCastMapper composites front to back in its shader (premultiplied)
//   and blends with (ONE, ONE_MINUS_SRC_ALPHA): again the premultiplied RGBA.
// The window's framebuffer is RGBA8, so every one of them is read back as 8-bit values
// (quantisation alone gives an rmse of about 1/255/sqrt(12) = 0.0011 on covered pixels).
//
// Unit distance: the unstructured mappers use tau = opacity / unit distance (the design's
// model). vtkGPUVolumeRayCastMapper corrects opacity per sample as
// 1 - (1 - opacity)^(step / unit distance), i.e. tau = -ln(1 - opacity) / unit distance:
// the same for small opacities, larger near opacity 1 (the recipe's spike of 0.9 gets
// 2.3 / u instead of 0.9 / u). We hand it the same property, as ParaView does, so this
// difference is part of vtk-resample's measured error.
#include "tvBenchMethod.h"

#include "vtkTetraMesh.h"

#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkResampleToImage.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMPVOVisibilitySort.h"

#include <algorithm>

namespace tv
{
namespace
{

/// The part every VTK mapper method shares: a vtkVolume in the harness's renderer.
class VTKVolumeMethod : public BenchMethod
{
public:
  /// VTK's unstructured-grid mappers: vtkUnstructuredGridVolumeMapper::SetBlendMode is accepted
  /// and never read (VTK 9.2), so every mode but composite would draw composite.
  bool SupportsBlendMode(int mode, std::string& reason) const override
  {
    reason = "VTK's mapper accepts SetBlendMode but never reads it (VTK 9.2's "
             "vtkProjectedTetrahedraMapper, vtkUnstructuredGridVolumeRayCastMapper and "
             "vtkUnstructuredGridVolumeZSweepMapper draw composite in every mode)";
    return mode == 0;
  }

  /// VTK 9.2's unstructured-grid mappers accept AddClippingPlane and draw the whole volume
  /// (measured: a plane through the middle of a volume changes no pixel by more than 1/255).
  bool SupportsClipPlanes(std::string& reason) const override
  {
    reason = "VTK's mapper accepts AddClippingPlane but ignores the planes (VTK 9.2's "
             "vtkProjectedTetrahedraMapper, vtkUnstructuredGridVolumeRayCastMapper and "
             "vtkUnstructuredGridVolumeZSweepMapper draw the whole volume)";
    return false;
  }

  bool SupportsIsoSurfaces(std::string& reason) const override
  {
    reason = "VTK's unstructured-grid mappers draw no isosurfaces (vtkUnstructuredGridVolumeMapper "
             "has no ISOSURFACE blend mode)";
    return false;
  }

  bool Supported(const BenchContext& ctx, std::string& reason) override
  {
    return HasTetMesh(ctx, reason);
  }

  bool Setup(const BenchContext& ctx, std::string& error) override
  {
    this->Ctx = ctx;
    this->Mapper = this->MakeMapper(ctx, error);
    if (!this->Mapper)
    {
      return false;
    }
    SelectSceneArray(*ctx.Scene, this->Mapper);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(ctx.Scene->Property);
    ctx.Renderer->AddVolume(this->Volume);
    return true;
  }

  bool RenderFrame(const CameraPose& pose, std::string&) override
  {
    ApplyPose(pose, this->Ctx.Renderer->GetActiveCamera());
    this->Ctx.Window->Render();
    this->Ctx.Window->WaitForCompletion();
    return true;
  }

  bool ReadImage(std::vector<float>& rgba, std::string& error) override
  {
    const int w = this->Ctx.Width, h = this->Ctx.Height;
    vtkNew<vtkFloatArray> data;
    // Back buffer (front = 0): what the last Render drew, before any swap.
    if (!this->Ctx.Window->GetRGBAPixelData(0, 0, w - 1, h - 1, 0, data) ||
      data->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h)
    {
      error = "GetRGBAPixelData failed";
      return false;
    }
    rgba.assign(data->GetPointer(0), data->GetPointer(0) + 4 * static_cast<size_t>(w) * h);
    return true;
  }

  bool ReadbackIsFloat() const override { return false; }

  bool ChangeTransferFunction(int step, std::string&) override
  {
    return this->Nudge.Step(step, this->Ctx.Scene->Property);
  }

  BytesFigure GpuBytesPerTet() const override { return BytesFigure{ false, 0.0, this->GpuNote() }; }

  BytesFigure HostBytesPerTet() const override
  {
    return BytesFigure{ false, 0.0, "VTK's mapper does not report its allocations" };
  }

  void TearDown() override
  {
    if (this->Ctx.Renderer)
    {
      this->Ctx.Renderer->RemoveVolume(this->Volume);
    }
  }

protected:
  virtual vtkSmartPointer<vtkAbstractVolumeMapper> MakeMapper(
    const BenchContext& ctx, std::string& error) = 0;
  virtual std::string GpuNote() const { return "VTK's mapper does not report its GPU allocations"; }

  BenchContext Ctx;
  OpacityNudge Nudge;
  vtkSmartPointer<vtkAbstractVolumeMapper> Mapper;
  vtkNew<vtkVolume> Volume;
};

class ProjectedTetraMethod : public VTKVolumeMethod
{
public:
  /// withMPVO: our exact order instead of VTK's sort: vtkXMPVOVisibilitySort, which is plain
  /// MPVO on a convex mesh and adds XMPVO's boundary-face ordering on a non-convex one.
  explicit ProjectedTetraMethod(bool withMPVO = false)
    : WithMPVO(withMPVO)
  {
  }
  std::string Name() const override
  {
    return this->WithMPVO ? "vtk-projected-tetra-mpvo" : "vtk-projected-tetra";
  }

  bool Supported(const BenchContext& ctx, std::string& reason) override
  {
    if (!VTKVolumeMethod::Supported(ctx, reason))
    {
      return false;
    }
    vtkNew<vtkProjectedTetrahedraMapper> probe;
    if (!probe->IsSupported(ctx.Window))
    {
      reason = "vtkProjectedTetrahedraMapper::IsSupported is false on this OpenGL";
      return false;
    }
    return true;
  }

  std::vector<std::pair<std::string, std::string>> Notes() const override
  {
    if (this->WithMPVO)
    {
      return { { "sort", "vtkXMPVOVisibilitySort (MPVO on convex meshes, XMPVO otherwise)" } };
    }
    return { { "sort", "vtkCellCenterDepthSort (VTK's default)" } };
  }

protected:
  vtkSmartPointer<vtkAbstractVolumeMapper> MakeMapper(
    const BenchContext& ctx, std::string&) override
  {
    auto m = vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
    m->SetInputData(ctx.Mesh->GetTetrahedralGrid());
    if (this->WithMPVO)
    {
      vtkNew<vtkXMPVOVisibilitySort> sort;
      m->SetVisibilitySort(sort);
    }
    return m;
  }
  bool WithMPVO;
  std::string GpuNote() const override
  {
    return "VTK's mapper streams sorted tets to the GPU every frame and does not report its "
           "buffers";
  }
};

// A VTK CPU ray-casting mapper (Bunyk's or ZSweep) of the scene's mesh that casts one ray
// per pixel, always (no adjustment to a desired frame rate), with
// vtkUnstructuredGridLinearRayIntegrator when `linear`, else the integrator it picks itself.
template <class Mapper>
vtkSmartPointer<Mapper> OneRayPerPixel(const BenchContext& ctx, bool linear)
{
  auto m = vtkSmartPointer<Mapper>::New();
  m->SetInputData(ctx.Mesh->GetTetrahedralGrid());
  m->AutoAdjustSampleDistancesOff();
  m->SetImageSampleDistance(1.0f);
  if (linear)
  {
    vtkNew<vtkUnstructuredGridLinearRayIntegrator> integrator;
    m->SetRayIntegrator(integrator);
  }
  return m;
}

class BunykMethod : public VTKVolumeMethod
{
public:
  explicit BunykMethod(bool linear)
    : Linear(linear)
  {
  }
  std::string Name() const override { return this->Linear ? "vtk-bunyk" : "vtk-bunyk-default"; }

  std::vector<std::pair<std::string, std::string>> Notes() const override
  {
    std::string integrator = "vtkUnstructuredGridLinearRayIntegrator";
    if (!this->Linear)
    {
      auto* m = vtkUnstructuredGridVolumeRayCastMapper::SafeDownCast(this->Mapper);
      // The mapper picks its integrator on the first render (RealRayIntegrator, not public);
      // for linear interpolation VTK 9.2 picks vtkUnstructuredGridPreIntegration.
      integrator = m && m->GetRayIntegrator()
        ? m->GetRayIntegrator()->GetClassName()
        : "mapper's default (vtkUnstructuredGridPreIntegration "
          "for linear interpolation in VTK 9.2)";
    }
    return { { "integrator", integrator }, { "image_sample_distance", "1" } };
  }

protected:
  vtkSmartPointer<vtkAbstractVolumeMapper> MakeMapper(
    const BenchContext& ctx, std::string&) override
  {
    return OneRayPerPixel<vtkUnstructuredGridVolumeRayCastMapper>(ctx, this->Linear);
  }
  std::string GpuNote() const override
  {
    return "CPU ray caster: no GPU buffers for the mesh (only the image texture)";
  }

private:
  bool Linear;
};

class ZSweepMethod : public VTKVolumeMethod
{
public:
  std::string Name() const override { return "vtk-zsweep"; }
  std::vector<std::pair<std::string, std::string>> Notes() const override
  {
    return { { "integrator", "vtkUnstructuredGridLinearRayIntegrator" },
      { "image_sample_distance", "1" } };
  }

protected:
  vtkSmartPointer<vtkAbstractVolumeMapper> MakeMapper(
    const BenchContext& ctx, std::string&) override
  {
    return OneRayPerPixel<vtkUnstructuredGridVolumeZSweepMapper>(ctx, true);
  }
  std::string GpuNote() const override
  {
    return "CPU sweep: no GPU buffers for the mesh (only the image texture)";
  }
};

class ResampleMethod : public VTKVolumeMethod
{
public:
  static constexpr int Samples = 128;
  std::string Name() const override { return "vtk-resample"; }

  /// vtkGPUVolumeRayCastMapper on the resampled image draws every mode (VTK's own meaning).
  bool SupportsBlendMode(int mode, std::string& reason) const override
  {
    reason = "not a vtkVolumeMapper::BlendModes value";
    return mode >= 0 && mode <= 4;
  }

  /// vtkGPUVolumeRayCastMapper on the resampled image honours clipping planes (VTK's own).
  bool SupportsClipPlanes(std::string&) const override { return true; }

  /// It shades, but its own model: not comparable with the exact one (tvShading.h).
  bool SupportsShading(std::string& reason) const override
  {
    reason = "vtkGPUVolumeRayCastMapper shades the resampled image with its own central-difference "
             "gradients and lighting, not the mesh's gradients";
    return false;
  }

  bool Supported(const BenchContext& ctx, std::string& reason) override
  {
    if (!VTKVolumeMethod::Supported(ctx, reason))
    {
      return false;
    }
    vtkNew<vtkGPUVolumeRayCastMapper> probe;
    if (!probe->IsRenderSupported(ctx.Window, ctx.Scene->Property))
    {
      reason = "vtkGPUVolumeRayCastMapper::IsRenderSupported is false on this OpenGL";
      return false;
    }
    return true;
  }

  std::vector<std::pair<std::string, std::string>> Notes() const override
  {
    return { { "resample", std::to_string(Samples) + "^3, points outside the mesh masked out" },
      { "sample_distance", std::to_string(this->SampleDistance) },
      { "opacity_model", "tau = -ln(1 - opacity) / unit distance (VTK's GPU ray caster)" } };
  }

protected:
  vtkSmartPointer<vtkAbstractVolumeMapper> MakeMapper(
    const BenchContext& ctx, std::string& error) override
  {
    this->Resample->SetInputDataObject(ctx.Mesh->GetTetrahedralGrid());
    this->Resample->SetSamplingDimensions(Samples, Samples, Samples);
    this->Resample->UseInputBoundsOn();
    // The resampling is part of the pipeline (and of the first frame's cost): update it
    // lazily through the mapper's input connection, but build the mask from it here.
    this->Resample->Update();
    vtkImageData* img = this->Resample->GetOutput();
    if (!img || !img->GetPointData()->GetArray(ctx.Scene->Array.c_str()))
    {
      error = "vtkResampleToImage produced no array " + ctx.Scene->Array;
      return nullptr;
    }
    // Points outside the mesh get scalar 0 from the probe: mask them out (binary mask from
    // vtkValidPointMask) so that outside stays empty, as the design's model says.
    vtkDataArray* valid = img->GetPointData()->GetArray(this->Resample->GetMaskArrayName());
    auto m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    m->SetInputConnection(this->Resample->GetOutputPort());
    m->SetBlendMode(ctx.Scene->BlendMode);
    m->SetClippingPlanes(MakeClipPlanes(*ctx.Scene));
    if (valid)
    {
      this->Mask->CopyStructure(img);
      vtkNew<vtkUnsignedCharArray> mk;
      // VTK looks the mask's array up with the volume's own scalar mode and array name.
      mk->SetName(ctx.Scene->Array.c_str());
      mk->SetNumberOfTuples(valid->GetNumberOfTuples());
      for (vtkIdType i = 0; i < valid->GetNumberOfTuples(); ++i)
      {
        mk->SetValue(i, valid->GetTuple1(i) != 0.0 ? 255 : 0);
      }
      this->Mask->GetPointData()->SetScalars(mk);
      m->SetMaskInput(this->Mask);
      m->SetMaskTypeToBinary();
    }
    double sp[3];
    img->GetSpacing(sp);
    this->SampleDistance = 0.5 * std::min({ sp[0], sp[1], sp[2] });
    m->AutoAdjustSampleDistancesOff();
    m->LockSampleDistanceToInputSpacingOff();
    m->SetSampleDistance(static_cast<float>(this->SampleDistance));
    return m;
  }

  std::string GpuNote() const override
  {
    return "a 128^3 volume texture (not per tet); VTK's mapper does not report its GPU allocations";
  }

public:
  bool Setup(const BenchContext& ctx, std::string& error) override
  {
    if (!VTKVolumeMethod::Setup(ctx, error))
    {
      return false;
    }
    // vtkResampleToImage writes point data even for cell scalars.
    this->Mapper->SetScalarModeToUsePointFieldData();
    return true;
  }

private:
  vtkNew<vtkResampleToImage> Resample;
  vtkNew<vtkImageData> Mask;
  double SampleDistance = 0.0;
};

} // namespace

std::unique_ptr<BenchMethod> MakeVTKProjectedTetraMethod()
{
  return std::make_unique<ProjectedTetraMethod>(false);
}
std::unique_ptr<BenchMethod> MakeVTKProjectedTetraMPVOMethod()
{
  return std::make_unique<ProjectedTetraMethod>(true);
}
std::unique_ptr<BenchMethod> MakeVTKBunykMethod(bool linearIntegrator)
{
  return std::make_unique<BunykMethod>(linearIntegrator);
}
std::unique_ptr<BenchMethod> MakeVTKZSweepMethod()
{
  return std::make_unique<ZSweepMethod>();
}
std::unique_ptr<BenchMethod> MakeVTKResampleMethod()
{
  return std::make_unique<ResampleMethod>();
}

} // namespace tv
