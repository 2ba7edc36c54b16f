// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraGPUVolumeMapper.h"

#include "tvBlendModes.h"
#include "tvClipPlanes.h"
#include "tvModes.h"
#include "tvPrintFields.h"
#include "tvScalarRangeOverride.h"
#include "tvShading.h"

#include "vtkTetraIntegrationModeSelector.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstring>

vtkTetraGPUVolumeMapper::vtkTetraGPUVolumeMapper() = default;
vtkTetraGPUVolumeMapper::~vtkTetraGPUVolumeMapper() = default;

// The public enum mirrors the values the shaders and kernels share.
static_assert(tv::integration::Mirrors<vtkTetraGPUVolumeMapper>() &&
    tv::SameValue(vtkTetraGPUVolumeMapper::Auto, tv::integration::Auto),
  "vtkTetraGPUVolumeMapper::IntegrationModes mirrors tv::integration::Mode (tvModes.h)");

const char* vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(int mode)
{
  return tv::integration::ModeName(mode);
}

void vtkTetraGPUVolumeMapper::ReportError(const std::string& message)
{
  this->LastError = message;
  if (message != this->LastReportedError)
  {
    vtkErrorMacro(<< message);
    this->LastReportedError = message;
  }
}

void vtkTetraGPUVolumeMapper::SetScalarRangeOverride(double lo, double hi)
{
  if (tv::range::SetOverride(this, this->HasScalarRangeOverride, this->ScalarRangeOverride, lo, hi))
  {
    this->ScalarRangeOverrideTime.Modified();
  }
}

void vtkTetraGPUVolumeMapper::ClearScalarRangeOverride()
{
  if (tv::range::ClearOverride(this, this->HasScalarRangeOverride))
  {
    this->ScalarRangeOverrideTime.Modified();
  }
}

bool vtkTetraGPUVolumeMapper::GetScalarRangeOverride(double range[2]) const
{
  return tv::range::GetOverride(this->HasScalarRangeOverride, this->ScalarRangeOverride, range);
}

const double* vtkTetraGPUVolumeMapper::GetTransferFunctionRange() const
{
  return this->HasScalarRangeOverride ? this->ScalarRangeOverride : this->Mesh->GetScalarRange();
}

bool vtkTetraGPUVolumeMapper::PrepareInput(vtkVolume* volume)
{
  this->LastError.clear();
  vtkUnstructuredGridBase* input = this->GetInput();
  if (!input)
  {
    this->ReportError("No input.");
    return false;
  }
  vtkVolumeProperty* property = volume ? volume->GetProperty() : nullptr;
  if (!property)
  {
    this->ReportError("The volume has no vtkVolumeProperty.");
    return false;
  }
  if (!this->SupportsBlendMode(this->BlendMode))
  {
    this->ReportError("Blend mode " + std::to_string(this->BlendMode) + " (" +
      tv::blend::ModeName(this->BlendMode) + ") is unsupported by this method; nothing is drawn.");
    return false;
  }
  if (property->GetShade(0) && this->BlendMode == tv::blend::Composite &&
    !this->SupportsShading() && !this->WarnedShading)
  {
    vtkWarningMacro("Shading the volume (vtkVolumeProperty::ShadeOn) is unsupported by "
      << this->GetClassName() << "; the volume is drawn unshaded.");
    this->WarnedShading = true;
  }
  this->Mesh->SetScalarMode(this->ScalarMode);
  this->Mesh->SetArrayAccessMode(this->ArrayAccessMode);
  this->Mesh->SetArrayId(this->ArrayId);
  this->Mesh->SetArrayName(this->ArrayName);
  if (this->Mesh->NeedsRebuild(input))
  {
    // vtkTetraMesh reports its own errors; keep the message for GetLastError().
    if (!this->Mesh->Build(input))
    {
      this->LastError = "the input cannot be rendered (see the vtkTetraMesh error)";
      return false;
    }
  }
  vtkMTimeType tfTime = std::max(property->GetMTime(), this->Mesh->GetBuildTime());
  tfTime = std::max(tfTime, this->ScalarRangeOverrideTime.GetMTime());
  if (auto* c = property->GetRGBTransferFunction(0))
  {
    tfTime = std::max(tfTime, c->GetMTime());
  }
  if (auto* o = property->GetScalarOpacity(0))
  {
    tfTime = std::max(tfTime, o->GetMTime());
  }
  if (tfTime != this->TransferFunctionTime || this->TransferFunction->GetNumberOfNodes() == 0)
  {
    if (!this->TransferFunction->Build(property, this->GetTransferFunctionRange()))
    {
      this->LastError = "the volume property cannot be used (see the transfer-function error)";
      this->TransferFunctionTime = 0;
      return false;
    }
    this->TransferFunctionTime = tfTime;
  }
  this->LastIntegrationMode = this->ResolveIntegrationMode();
  return true;
}

int vtkTetraGPUVolumeMapper::ResolveIntegrationMode()
{
  this->LastEstimatedError = -1.0;
  if (this->IntegrationMode != Auto)
  {
    return this->IntegrationMode;
  }
  const double* r = this->GetTransferFunctionRange();
  if (this->TransferFunction->IsConstantOver(r[0], r[1]))
  {
    this->LastEstimatedError = this->IntegrationTolerance > 0.0 ? 0.0 : -1.0;
    return Constant;
  }
  if (!(this->IntegrationTolerance > 0.0))
  {
    return Exact;
  }
  // The estimate costs a pass over a sample of the mesh: redo it only on a change.
  if (!this->IsCurrent(this->Selection) || this->SelectionTolerance != this->IntegrationTolerance)
  {
    this->Selector->SetTolerance(this->IntegrationTolerance);
    this->SelectedMode = this->Selector->Select(this->Mesh, this->TransferFunction);
    this->MarkCurrent(this->Selection);
    this->SelectionTolerance = this->IntegrationTolerance;
  }
  this->LastEstimatedError = this->Selector->GetEstimatedError(this->SelectedMode);
  return this->SelectedMode;
}

bool vtkTetraGPUVolumeMapper::UpdateVisibility()
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  if (this->IsCurrent(this->Visibility) && static_cast<vtkIdType>(this->Visible.size()) == nt)
  {
    return false;
  }
  // One independent test per tet (its scalar range against the TF), in parallel: on a TF
  // edit this is the only per-tet work before the frame.
  this->Visible.assign(nt, 1);
  vtkTetraMesh* mesh = this->Mesh;
  vtkTetraTransferFunction* tf = this->TransferFunction;
  unsigned char* visible = this->Visible.data();
  vtkSMPTools::For(0, nt,
    [mesh, tf, visible](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        double r[2];
        mesh->GetTetScalarRange(t, r);
        visible[t] = tf->MaxAttenuation(r[0], r[1]) > 0.0 ? 1 : 0;
      }
    });
  // Flat tets (vtkTetraMesh::GetFlatTets): degenerate ones hold no segment of positive
  // length, the others are thinner than float resolves; skipping them keeps their float
  // planes (rounding noise) out of the fragment stages.
  for (vtkIdType t : mesh->GetFlatTets())
  {
    visible[t] = 0;
  }
  this->CulledTets =
    static_cast<vtkIdType>(std::count(this->Visible.begin(), this->Visible.end(), 0));
  this->MarkCurrent(this->Visibility);
  return true;
}

bool vtkTetraGPUVolumeMapper::IsCurrent(const BuiltFor& b) const
{
  return b.Mesh == this->Mesh->GetBuildTime() && b.TF == this->TransferFunctionTime;
}

void vtkTetraGPUVolumeMapper::MarkCurrent(BuiltFor& b) const
{
  b.Mesh = this->Mesh->GetBuildTime();
  b.TF = this->TransferFunctionTime;
}

bool vtkTetraGPUVolumeMapper::GetLastFloatImage(vtkFloatArray* rgba, int size[2]) const
{
  if (!rgba || this->CapturedImage.empty())
  {
    return false;
  }
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(this->CapturedImage.size() / 4));
  std::memcpy(
    rgba->GetPointer(0), this->CapturedImage.data(), this->CapturedImage.size() * sizeof(float));
  size[0] = this->CapturedSize[0];
  size[1] = this->CapturedSize[1];
  return true;
}

double vtkTetraGPUVolumeMapper::GetHostBytesPerTet() const
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  return nt ? this->Mesh->GetHostBytesPerTet() + this->Visible.capacity() / static_cast<double>(nt)
            : 0.0;
}

void vtkTetraGPUVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMode: " << GetIntegrationModeAsString(this->IntegrationMode) << "\n";
  os << indent << "IntegrationTolerance: " << this->IntegrationTolerance << "\n";
  os << indent << "ScalarRangeOverride: ";
  tv::range::PrintOverride(os, this->HasScalarRangeOverride, this->ScalarRangeOverride);
  tv::PrintFields(os, indent, "LastEstimatedError", this->LastEstimatedError, "CaptureFloatImage",
    this->CaptureFloatImage, "CulledTets", this->CulledTets, "LastError", this->LastError);
}

bool vtkTetraGPUVolumeMapper::SupportsBlendMode(int mode) const
{
  return mode == tv::blend::Composite;
}

bool vtkTetraGPUVolumeMapper::GetClipPlanes(const double frameToWorld[16], tv::clip::Planes& planes)
{
  tv::clip::Planes world;
  std::string error;
  if (!tv::clip::FromCollection(this->ClippingPlanes, world, error))
  {
    this->ReportError("Cannot clip: " + error + ".");
    return false;
  }
  planes = tv::clip::Transform(world, frameToWorld);
  return true;
}

bool vtkTetraGPUVolumeMapper::GetShading(vtkRenderer* ren, vtkVolume* vol,
  const double meshToWorld[16], const char* who, tv::shade::Model& model)
{
  model = tv::shade::Model();
  tv::shade::FromProperty(vol ? vol->GetProperty() : nullptr, model);
  model.Active = model.Active && this->BlendMode == tv::blend::Composite;
  std::string error;
  if (model.Active &&
    (!tv::shade::FromLights(ren->GetLights(), ren->GetActiveCamera(), model, error) ||
      !tv::shade::ToMeshFrame(meshToWorld, model, error)))
  {
    this->ReportError(std::string(who) + " cannot shade: " + error + "; nothing is drawn.");
    return false;
  }
  return true;
}

void vtkTetraGPUVolumeMapper::GetBlendParams(
  vtkVolume* volume, int& mode, double& unitDistance, double range[2]) const
{
  mode = this->BlendMode;
  vtkVolumeProperty* p = volume ? volume->GetProperty() : nullptr;
  unitDistance = p ? p->GetScalarOpacityUnitDistance(0) : 1.0;
  const double* r = this->GetTransferFunctionRange();
  range[0] = r[0];
  range[1] = r[1];
}
