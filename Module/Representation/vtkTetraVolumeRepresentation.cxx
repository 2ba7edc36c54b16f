// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraVolumeRepresentation.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataSetAttributes.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkInformation.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkPVView.h"
#include "vtkPointData.h"
#include "vtkRedistributeDataSetFilter.h"
#include "vtkTetraVolumeMapper.h"
#include "vtkUnsignedCharArray.h"
#include "vtkPVLODVolume.h"
#include "vtkVolumeRepresentationPreprocessor.h"

#include <algorithm>
#include <memory>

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

namespace
{
/// The grid the redistribution is given: the same points, cells and arrays as `in`, but
/// built from its types and connectivity alone, so it carries no polyhedron face arrays.
/// ParaView 5.11's vtkExtractCells (inside vtkRedistributeDataSetFilter's split) takes a grid
/// whose Faces / FaceLocations exist but are empty for one with polyhedra and reads
/// FaceLocations[cellId] out of bounds (README: parallel); a grid without them cannot.
/// Ghost cells were removed by the preprocessor; the ghost arrays are dropped too.
vtkSmartPointer<vtkUnstructuredGrid> CleanGrid(vtkUnstructuredGrid* in)
{
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (!in || in->GetNumberOfCells() == 0 || !in->GetPoints())
  {
    return out;
  }
  out->SetPoints(in->GetPoints());
  out->SetCells(in->GetCellTypesArray(), in->GetCells());
  out->GetPointData()->ShallowCopy(in->GetPointData());
  out->GetCellData()->ShallowCopy(in->GetCellData());
  out->GetPointData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  out->GetCellData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  return out;
}
}

int vtkTetraVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const int result = this->Superclass::RequestData(request, inputVector, outputVector);
  // Whatever the superclass returned here: the redistribution is collective.
  this->RedistributeForOrderedCompositing();
  return result;
}

void vtkTetraVolumeRepresentation::RedistributeForOrderedCompositing()
{
  this->DistributedPiece = nullptr;
  this->RankBox.Reset();
  auto* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  if (ranks < 2)
  {
    return; // serial: the superclass's piece as it is
  }
  const int rank = controller->GetLocalProcessId();

  auto clean = CleanGrid(
    vtkUnstructuredGrid::SafeDownCast(this->Preprocessor->GetOutputDataObject(0)));
  this->CellsBeforeRedistribution = clean->GetNumberOfCells();

  vtkNew<vtkRedistributeDataSetFilter> redistribute;
  redistribute->SetController(controller);
  redistribute->SetNumberOfPartitions(ranks);
  redistribute->SetBoundaryMode(vtkRedistributeDataSetFilter::SPLIT_BOUNDARY_CELLS);
  redistribute->SetGenerateGlobalCellIds(false);
  redistribute->SetPreservePartitionsInOutput(false);
  // Box i to rank i, for any number of ranks (the filter's own choice depends on whether
  // the count is a power of two).
  redistribute->SetAssigner(std::make_shared<diy::ContiguousAssigner>(ranks, ranks));
  redistribute->SetInputDataObject(clean);
  redistribute->Update();

  // The split clips cells at the boxes' planes (wedges, pyramids, ...): tetrahedra again.
  vtkNew<vtkDataSetTriangleFilter> tets;
  tets->TetrahedraOnlyOn();
  tets->SetInputConnection(redistribute->GetOutputPort());
  tets->Update();
  this->DistributedPiece = CleanGrid(tets->GetOutput());
  this->CellsAfterRedistribution = this->DistributedPiece->GetNumberOfCells();

  // The global bounds of the data (collective). The kd-tree boxes cover more than the data;
  // the view resets the camera to the union of the bounds it is given, so each box is
  // clipped to the data's bounds: the union is then the data's, as in serial.
  double local[6] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  if (clean->GetNumberOfCells() > 0)
  {
    double b[6];
    clean->GetBounds(b);
    for (int i = 0; i < 3; ++i)
    {
      local[2 * i] = b[2 * i];
      local[2 * i + 1] = -b[2 * i + 1];
    }
  }
  double global[6];
  controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);

  // Same cuts on every rank (computed collectively); none when every piece is empty.
  const auto& cuts = redistribute->GetCuts();
  if (static_cast<int>(cuts.size()) == ranks && global[0] <= -global[1])
  {
    double box[6];
    cuts[rank].GetBounds(box);
    for (int i = 0; i < 3; ++i)
    {
      box[2 * i] = std::max(box[2 * i], global[2 * i]);
      box[2 * i + 1] = std::min(box[2 * i + 1], -global[2 * i + 1]);
    }
    this->RankBox.SetBounds(box);
  }
}

int vtkTetraVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE() && this->DistributedPiece)
  {
    // Replace what the superclass gave the view: our piece, already in kd-tree order, and
    // this rank's box as the bounds the view orders the ranks by (the view reads the
    // geometry bounds for USE_BOUNDS_FOR_REDISTRIBUTION). The data is not redistributable,
    // so vtkPVRenderView's own redistribution passes it through.
    vtkPVRenderView::SetPiece(inInfo, this, this->DistributedPiece);
    double box[6];
    if (this->RankBox.IsValid())
    {
      this->RankBox.GetBounds(box);
    }
    else
    {
      this->DistributedPiece->GetBounds(box);
    }
    vtkPVRenderView::SetOrderedCompositingConfiguration(
      inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION, box);
    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix.GetPointer());
    vtkPVRenderView::SetGeometryBounds(inInfo, this, box, matrix.GetPointer());
  }
  return 1;
}

void vtkTetraVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->Method << "\n";
  os << indent << "IntegrationMode: " << this->IntegrationMode << "\n";
  os << indent << "UsesTetraVolumeMapper: " << this->GetUsesTetraVolumeMapper() << "\n";
  os << indent << "CellsBeforeRedistribution: " << this->CellsBeforeRedistribution << "\n";
  os << indent << "CellsAfterRedistribution: " << this->CellsAfterRedistribution << "\n";
}
