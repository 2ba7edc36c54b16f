// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraVolumeRepresentation.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSetAttributes.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkInformation.h"
#include "vtkMath.h"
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
#include <cmath>
#include <memory>

// ============================================================================================
// The mapper behind 'Tetra Volume': vtkTetraVolumeMapper. The properties' values pass
// unchanged: Method 0 Auto, 1 Ray Cast, 2 Cell Projection, 3 CPU Ray Cast
// (vtkTetraVolumeMapper::Methods);
// Integration 0..4 (vtkTetraGPUVolumeMapper::IntegrationModes).
// ============================================================================================
vtkAbstractVolumeMapper* vtkTetraVolumeRepresentation::CreateTetraVolumeMapper()
{
  return vtkTetraVolumeMapper::New();
}

void vtkTetraVolumeRepresentation::ApplyScalarRange(
  vtkAbstractVolumeMapper* mapper, const double* range)
{
  if (auto* m = vtkTetraVolumeMapper::SafeDownCast(mapper))
  {
    if (range)
    {
      m->SetScalarRangeOverride(range[0], range[1]);
    }
    else
    {
      m->ClearScalarRangeOverride();
    }
  }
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
    // The global range, while it is the range of the array being rendered (an array chosen
    // since the last redistribution falls back on each piece's own range).
    std::string name;
    int association = -1;
    this->GetRenderedArray(name, association);
    const bool valid = this->GlobalScalarRangeValid && name == this->GlobalScalarRangeArray &&
      association == this->GlobalScalarRangeAssociation;
    ApplyScalarRange(this->TetraMapper, valid ? this->GlobalScalarRange : nullptr);
  }
}

void vtkTetraVolumeRepresentation::GetRenderedArray(std::string& name, int& association)
{
  name.clear();
  association = -1;
  vtkInformation* info = this->GetInputArrayInformation(0);
  if (info && info->Has(vtkDataObject::FIELD_ASSOCIATION()) &&
    info->Has(vtkDataObject::FIELD_NAME()))
  {
    name = info->Get(vtkDataObject::FIELD_NAME());
    association = info->Get(vtkDataObject::FIELD_ASSOCIATION());
  }
}

void vtkTetraVolumeRepresentation::ReduceScalarRange(
  vtkMultiProcessController* controller, vtkUnstructuredGrid* piece)
{
  // Collective: every rank makes this one AllReduce, whether or not its piece has the array
  // (a rank without it contributes an empty range).
  std::string name;
  int association = -1;
  this->GetRenderedArray(name, association);
  double local[2] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX }; // min, -max
  vtkDataArray* a = nullptr;
  if (piece && !name.empty())
  {
    if (association == vtkDataObject::FIELD_ASSOCIATION_POINTS)
    {
      a = piece->GetPointData()->GetArray(name.c_str());
    }
    else if (association == vtkDataObject::FIELD_ASSOCIATION_CELLS)
    {
      a = piece->GetCellData()->GetArray(name.c_str());
    }
  }
  if (a && a->GetNumberOfTuples() > 0)
  {
    // As vtkTetraMesh reads it: component 0 of a scalar, the magnitude of a vector; finite
    // values only.
    double r[2];
    a->GetFiniteRange(r, a->GetNumberOfComponents() > 1 ? -1 : 0);
    if (r[0] <= r[1])
    {
      local[0] = r[0];
      local[1] = -r[1];
    }
  }
  double global[2];
  controller->AllReduce(local, global, 2, vtkCommunicator::MIN_OP);
  this->GlobalScalarRangeValid = global[0] <= -global[1];
  this->GlobalScalarRange[0] = global[0];
  this->GlobalScalarRange[1] = -global[1];
  this->GlobalScalarRangeArray = name;
  this->GlobalScalarRangeAssociation = association;
}

namespace
{
/// The grid the redistribution is given: the same points, cells and arrays as `in`, but
/// built from its types and connectivity alone, so it carries no polyhedron face arrays.
/// ParaView 5.11's vtkExtractCells (inside vtkRedistributeDataSetFilter's split) takes a grid
/// whose Faces / FaceLocations exist but are empty for one with polyhedra and reads
/// FaceLocations[cellId] out of bounds (README: parallel); a grid without them cannot.
/// Ghost cells were removed by the preprocessor; the ghost arrays are dropped too.
/// More than one process in the global controller: the representation redistributes.
bool IsParallel()
{
  auto* controller = vtkMultiProcessController::GetGlobalController();
  return controller && controller->GetNumberOfProcesses() > 1;
}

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
  this->GlobalScalarRangeValid = false;
  if (!IsParallel())
  {
    return; // serial: the superclass's piece as it is
  }
  auto* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();

  auto clean = CleanGrid(
    vtkUnstructuredGrid::SafeDownCast(this->Preprocessor->GetOutputDataObject(0)));
  this->CellsBeforeRedistribution = clean->GetNumberOfCells();
  // The whole data's range of the rendered array: every rank samples the transfer function
  // over it, as a serial render of the whole data does (collective).
  this->ReduceScalarRange(controller, clean);

  // vtkRedistributeDataSetFilter's kd-tree has a power-of-two number of leaves (4 for 3
  // ranks). Ask for that many and deal them out in contiguous runs (diy's ContiguousAssigner):
  // where a rank gets two leaves they are siblings, so every rank's region is a box and the
  // regions form a kd-tree, which is what IceT's box ordering needs. (Asking for 3 partitions
  // with one box per rank lost the fourth leaf's cells.)
  int leaves = 1;
  while (leaves < ranks)
  {
    leaves *= 2;
  }
  auto assigner = std::make_shared<diy::ContiguousAssigner>(ranks, leaves);
  vtkNew<vtkRedistributeDataSetFilter> redistribute;
  redistribute->SetController(controller);
  redistribute->SetNumberOfPartitions(leaves);
  redistribute->SetBoundaryMode(vtkRedistributeDataSetFilter::SPLIT_BOUNDARY_CELLS);
  redistribute->SetGenerateGlobalCellIds(false);
  redistribute->SetPreservePartitionsInOutput(false);
  redistribute->SetAssigner(assigner);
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
  // This rank's region: the union of its leaves, clipped to the data's bounds.
  const auto& cuts = redistribute->GetCuts();
  if (static_cast<int>(cuts.size()) != leaves)
  {
    vtkErrorMacro("vtkRedistributeDataSetFilter made " << cuts.size() << " boxes for " << leaves
                                                       << " partitions; ranks left unordered.");
  }
  else if (global[0] <= -global[1])
  {
    vtkBoundingBox region;
    double volume = 0.0;
    for (int gid = 0; gid < leaves; ++gid)
    {
      if (assigner->rank(gid) == rank)
      {
        region.AddBox(cuts[gid]);
        double l[3];
        cuts[gid].GetLengths(l);
        volume += l[0] * l[1] * l[2];
      }
    }
    double l[3];
    region.GetLengths(l);
    if (std::abs(l[0] * l[1] * l[2] - volume) > 1e-9 * std::max(volume, 1e-300))
    {
      vtkErrorMacro("rank " << rank << ": its kd-tree leaves do not form a box.");
    }
    double box[6];
    region.GetBounds(box);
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
  if (request_type != vtkPVView::REQUEST_UPDATE() || !IsParallel())
  {
    return this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo);
  }
  // REQUEST_UPDATE in parallel. vtkUnstructuredGridVolumeRepresentation's would mark the data
  // redistributable (the view's own redistribution, which is what crashes) and hand the view
  // the preprocessor's output; vtkPVDataDeliveryManager::SetPiece keeps the first piece it is
  // given for a pipeline time (a second SetPiece is ignored), so that cannot be undone after
  // it. Its REQUEST_UPDATE is replaced here; its other requests are kept. vtkVolumeRepresentation
  // has no ProcessViewRequest of its own: this is vtkPVDataRepresentation's, which updates the
  // pipeline (RequestData, hence the redistribution, runs inside it).
  if (!this->vtkVolumeRepresentation::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  vtkDataObject* piece = this->DistributedPiece
    ? this->DistributedPiece.Get()
    : this->Preprocessor->GetOutputDataObject(0);
  outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
  // Our piece, already in kd-tree order, and this rank's box as the bounds the view orders
  // the ranks by (ParaView 5.11 reads the geometry bounds for USE_BOUNDS_FOR_REDISTRIBUTION,
  // so both are the box). The data is not marked redistributable: the view passes it through.
  vtkPVRenderView::SetPiece(inInfo, this, piece);
  double box[6];
  if (this->RankBox.IsValid())
  {
    this->RankBox.GetBounds(box);
  }
  else if (auto* ds = vtkDataSet::SafeDownCast(piece))
  {
    ds->GetBounds(box);
  }
  else
  {
    vtkMath::UninitializeBounds(box);
  }
  vtkPVRenderView::SetOrderedCompositingConfiguration(
    inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION, box);
  vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
  vtkNew<vtkMatrix4x4> matrix;
  this->Actor->GetMatrix(matrix.GetPointer());
  vtkPVRenderView::SetGeometryBounds(inInfo, this, box, matrix.GetPointer());
  this->Actor->SetMapper(nullptr); // set again at REQUEST_RENDER, as the superclass does
  return 1;
}

void vtkTetraVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->Method << "\n";
  os << indent << "IntegrationMode: " << this->IntegrationMode << "\n";
  os << indent << "UsesTetraVolumeMapper: " << this->GetUsesTetraVolumeMapper() << "\n";
  if (auto* m = vtkTetraVolumeMapper::SafeDownCast(this->TetraMapper))
  {
    // What the mapper drew the last frame with (vtkTetraVolumeMapper::Methods) and why.
    os << indent << "LastMethod: " << m->GetLastMethod() << "\n";
    os << indent << "LastFallbackReason: " << m->GetLastFallbackReason() << "\n";
  }
  os << indent << "CellsBeforeRedistribution: " << this->CellsBeforeRedistribution << "\n";
  os << indent << "CellsAfterRedistribution: " << this->CellsAfterRedistribution << "\n";
  os << indent << "GlobalScalarRange: ";
  if (this->GlobalScalarRangeValid)
  {
    os << this->GlobalScalarRange[0] << " " << this->GlobalScalarRange[1] << " ('"
       << this->GlobalScalarRangeArray << "')\n";
  }
  else
  {
    os << "(none)\n";
  }
}
