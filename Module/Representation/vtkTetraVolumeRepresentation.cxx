// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraVolumeRepresentation.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkObjectFactory.h"

// ============================================================================================
// Switching to vtkTetraVolumeMapper: the only change needed is in the two functions below.
// Replace their bodies with the code in the comments and include "vtkTetraVolumeMapper.h".
// Integration: the property's values 0..4 are vtkTetraGPUVolumeMapper::IntegrationModes
// (Auto, Constant, PreIntegrated, PartialPreIntegrated, Exact), so they pass unchanged.
// Method: 0 Auto, 1 Ray Cast, 2 Cell Projection; map them onto vtkTetraVolumeMapper's
// enumerators if its values differ. Nothing else (XML, CMake, tests) changes: the plugin
// tests then compare against their baseline instead of against ParaView's 'Volume'.
// ============================================================================================
vtkAbstractVolumeMapper* vtkTetraVolumeRepresentation::CreateTetraVolumeMapper()
{
  // return vtkTetraVolumeMapper::New();
  return nullptr; // vtkTetraVolumeMapper is not in the module yet: ParaView's mapper is used.
}

void vtkTetraVolumeRepresentation::ApplyTetraVolumeSettings(
  vtkAbstractVolumeMapper* mapper, int method, int mode)
{
  (void)mapper;
  (void)method;
  (void)mode;
  // if (auto* m = vtkTetraVolumeMapper::SafeDownCast(mapper))
  // {
  //   m->SetMethod(method);
  //   m->SetIntegrationMode(mode);
  // }
}
// ============================================================================================

vtkStandardNewMacro(vtkTetraVolumeRepresentation);

vtkTetraVolumeRepresentation::vtkTetraVolumeRepresentation()
{
  this->TetraMapper = CreateTetraVolumeMapper();
  if (this->TetraMapper)
  {
    this->AddVolumeMapper(TetraMapperName(), this->TetraMapper);
    this->Superclass::SetActiveVolumeMapper(TetraMapperName());
  }
}

vtkTetraVolumeRepresentation::~vtkTetraVolumeRepresentation()
{
  if (this->TetraMapper)
  {
    this->TetraMapper->Delete(); // the superclass's map holds its own reference
    this->TetraMapper = nullptr;
  }
}

void vtkTetraVolumeRepresentation::SetActiveVolumeMapper(const char* name)
{
  this->Superclass::SetActiveVolumeMapper(this->TetraMapper ? TetraMapperName() : name);
}

void vtkTetraVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  if (this->TetraMapper)
  {
    ApplyTetraVolumeSettings(this->TetraMapper, this->Method, this->IntegrationMode);
  }
}

void vtkTetraVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->Method << "\n";
  os << indent << "IntegrationMode: " << this->IntegrationMode << "\n";
  os << indent << "UsesTetraVolumeMapper: " << this->GetUsesTetraVolumeMapper() << "\n";
}
