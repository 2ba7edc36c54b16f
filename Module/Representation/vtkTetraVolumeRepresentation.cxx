// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraVolumeRepresentation.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkObjectFactory.h"
#include "vtkTetraVolumeMapper.h"

// ============================================================================================
// The mapper behind 'Tetra Volume': vtkTetraVolumeMapper. The properties' values pass
// unchanged: Method 0 Auto, 1 Ray Cast, 2 Cell Projection (vtkTetraVolumeMapper::Methods);
// Integration 0..4 (vtkTetraGPUVolumeMapper::IntegrationModes).
// ============================================================================================
vtkAbstractVolumeMapper* vtkTetraVolumeRepresentation::CreateTetraVolumeMapper()
{
  return vtkTetraVolumeMapper::New();
}

void vtkTetraVolumeRepresentation::ApplyTetraVolumeSettings(
  vtkAbstractVolumeMapper* mapper, int method, int mode)
{
  if (auto* m = vtkTetraVolumeMapper::SafeDownCast(mapper))
  {
    m->SetMethod(method);
    m->SetIntegrationMode(mode);
  }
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
