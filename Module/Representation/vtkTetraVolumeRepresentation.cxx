// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraVolumeRepresentation.h"

#include "tvPlaneSplit.h"
#include "tvPrintFields.h"
#include "tvScalarRangeOverride.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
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
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPVView.h"
#include "vtkPartitionedDataSet.h"
#include "vtkPointData.h"
#include "vtkRedistributeDataSetFilter.h"
#include "vtkStaticCleanUnstructuredGrid.h"
#include "vtkTetraVolumeMapper.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVersionMacros.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"
#include "vtkVolumeRepresentationPreprocessor.h"

#include <algorithm>
#include <cmath>
#include <memory>

// The properties' values pass to vtkTetraVolumeMapper unchanged: Method 0 Auto, 1 Ray Cast,
// 2 Cell Projection, 3 CPU Ray Cast (vtkTetraVolumeMapper::Methods); Integration 0..4
// (vtkTetraGPUVolumeMapper::IntegrationModes); BlendMode 0..4 (vtkVolumeMapper::BlendModes).
static_assert(
  int(vtkTetraVolumeRepresentation::METHOD_CPU_RAY_CAST) == int(vtkTetraVolumeMapper::CPURayCast),
  "Method values are vtkTetraVolumeMapper::Methods");
static_assert(
  int(vtkTetraVolumeRepresentation::INTEGRATION_EXACT) == int(vtkTetraGPUVolumeMapper::Exact),
  "Integration values are vtkTetraGPUVolumeMapper::IntegrationModes");
static_assert(
  int(vtkTetraVolumeRepresentation::BLEND_ADDITIVE) == int(vtkVolumeMapper::ADDITIVE_BLEND),
  "BlendMode values are vtkVolumeMapper::BlendModes");

vtkStandardNewMacro(vtkTetraVolumeRepresentation);

vtkTetraVolumeRepresentation::vtkTetraVolumeRepresentation()
  : TetraMapper(vtkSmartPointer<vtkTetraVolumeMapper>::New())
{
  this->AddVolumeMapper(TetraMapperName(), this->TetraMapper);
  this->Superclass::SetActiveVolumeMapper(TetraMapperName());
}

vtkTetraVolumeRepresentation::~vtkTetraVolumeRepresentation() = default;

void vtkTetraVolumeRepresentation::SetActiveVolumeMapper(const char*)
{
  this->Superclass::SetActiveVolumeMapper(TetraMapperName());
}

void vtkTetraVolumeRepresentation::SetShade(int shade)
{
  if (this->Property->GetShade() != shade)
  {
    this->Property->SetShade(shade);
    this->Modified();
  }
}

int vtkTetraVolumeRepresentation::GetShade()
{
  return this->Property->GetShade();
}

void vtkTetraVolumeRepresentation::SetAmbient(double v)
{
  this->Property->SetAmbient(v);
}

void vtkTetraVolumeRepresentation::SetDiffuse(double v)
{
  this->Property->SetDiffuse(v);
}

void vtkTetraVolumeRepresentation::SetSpecular(double v)
{
  this->Property->SetSpecular(v);
}

void vtkTetraVolumeRepresentation::SetSpecularPower(double v)
{
  this->Property->SetSpecularPower(v);
}

void vtkTetraVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  this->TetraMapper->SetMethod(this->Method);
  this->TetraMapper->SetIntegrationMode(this->IntegrationMode);
  this->TetraMapper->SetBlendMode(this->BlendMode);
  // The global range, while it is the range of the array being rendered (an array chosen
  // since the last redistribution falls back on each piece's own range).
  std::string name;
  int association = -1;
  this->GetRenderedArray(name, association);
  const bool valid = this->GlobalScalarRangeValid && name == this->GlobalScalarRangeArray &&
    association == this->GlobalScalarRangeAssociation;
  tv::range::HandOn(valid, this->GlobalScalarRange, this->TetraMapper.Get());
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

// VTK 9.3 changed vtkRedistributeDataSetFilter::SplitDataSet's signature (a partitioning
// strategy's PartitionInformation in place of the cuts). There the conforming split is not
// hooked in: the filter's own SPLIT_BOUNDARY_CELLS clips the boundary cells at the planes and
// they are tetrahedralized after the exchange, as before the split existed.
#if VTK_MAJOR_VERSION > 9 || (VTK_MAJOR_VERSION == 9 && VTK_MINOR_VERSION >= 3)
#define TV_CONFORMING_SPLIT 0
#else
#define TV_CONFORMING_SPLIT 1
#endif

namespace
{
/// vtkRedistributeDataSetFilter whose cells are first split at the planes between the
/// kd-tree's boxes (tv::SplitByAxisPlanes, conforming and the same on every rank), so that
/// each cell lies in one box and goes whole to the rank of the box holding its centre
/// (ASSIGN_TO_ONE_REGION). The cuts are generated as the filter generates them.
class vtkTetraSplitRedistribute : public vtkRedistributeDataSetFilter
{
public:
  static vtkTetraSplitRedistribute* New();
  vtkTypeMacro(vtkTetraSplitRedistribute, vtkRedistributeDataSetFilter);

  /// Distance within which a point counts as on a plane (the same on every rank).
  double Tolerance = 0.0;
  /// This rank's cells after the split, before the exchange.
  vtkIdType CellsAfterSplit = 0;

protected:
#if TV_CONFORMING_SPLIT
  vtkTetraSplitRedistribute()
  {
    this->SetBoundaryMode(ASSIGN_TO_ONE_REGION);
  }

  vtkSmartPointer<vtkPartitionedDataSet> SplitDataSet(
    vtkDataSet* dataset, const std::vector<vtkBoundingBox>& cuts) override
  {
    auto* grid = vtkUnstructuredGrid::SafeDownCast(dataset);
    if (!grid || grid->GetNumberOfCells() == 0)
    {
      this->CellsAfterSplit = 0;
      return this->Superclass::SplitDataSet(dataset, cuts);
    }
    vtkNew<vtkUnstructuredGrid> split;
    std::string why;
    if (!tv::SplitByAxisPlanes(grid, tv::InnerPlanes(cuts), this->Tolerance, split, why))
    {
      // Not expected (the input is tetrahedralized first); the cells then go whole, and
      // the seams are those of ASSIGN_TO_ONE_REGION. Local only: the exchange is unchanged.
      vtkErrorMacro("the split at the kd-tree planes failed: " << why << "; cells assigned whole.");
      this->CellsAfterSplit = grid->GetNumberOfCells();
      return this->Superclass::SplitDataSet(dataset, cuts);
    }
    this->CellsAfterSplit = split->GetNumberOfCells();
    return this->Superclass::SplitDataSet(split, cuts);
  }
#else
  vtkTetraSplitRedistribute()
  {
    this->SetBoundaryMode(SPLIT_BOUNDARY_CELLS);
  }
#endif

private:
  vtkTetraSplitRedistribute(const vtkTetraSplitRedistribute&) = delete;
  void operator=(const vtkTetraSplitRedistribute&) = delete;
};
vtkStandardNewMacro(vtkTetraSplitRedistribute);

/// `grid` as tetrahedra: itself when it has no other cells.
vtkSmartPointer<vtkUnstructuredGrid> Tetrahedra(vtkUnstructuredGrid* grid)
{
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      vtkNew<vtkDataSetTriangleFilter> tets;
      tets->TetrahedraOnlyOn();
      tets->SetInputData(grid);
      tets->Update();
      return CleanGrid(tets->GetOutput());
    }
  }
  return grid;
}

/// The global bounds of the pieces (collective; min and -max, as AllReduce MIN_OP gives).
void ReduceBounds(
  vtkMultiProcessController* controller, vtkUnstructuredGrid* piece, double global[6])
{
  double local[6] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  if (piece->GetNumberOfCells() > 0)
  {
    double b[6];
    piece->GetBounds(b);
    for (int i = 0; i < 3; ++i)
    {
      local[2 * i] = b[2 * i];
      local[2 * i + 1] = -b[2 * i + 1];
    }
  }
  controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
}

/// The union of `rank`'s kd-tree leaves, clipped to the data's bounds (`global`: min and
/// -max per axis); an invalid box when the leaves do not form a box.
vtkBoundingBox RankRegion(const std::vector<vtkBoundingBox>& cuts,
  const diy::ContiguousAssigner& assigner, int rank, const double global[6])
{
  vtkBoundingBox region;
  double volume = 0.0;
  for (int gid = 0; gid < static_cast<int>(cuts.size()); ++gid)
  {
    if (assigner.rank(gid) == rank)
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
    return vtkBoundingBox();
  }
  double box[6];
  region.GetBounds(box);
  for (int i = 0; i < 3; ++i)
  {
    box[2 * i] = std::max(box[2 * i], global[2 * i]);
    box[2 * i + 1] = std::min(box[2 * i + 1], -global[2 * i + 1]);
  }
  return vtkBoundingBox(box);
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

  auto clean = Tetrahedra(
    CleanGrid(vtkUnstructuredGrid::SafeDownCast(this->Preprocessor->GetOutputDataObject(0))));
  this->CellsBeforeRedistribution = clean->GetNumberOfCells();
  // The whole data's range of the rendered array: every rank samples the transfer function
  // over it, as a serial render of the whole data does (collective).
  this->ReduceScalarRange(controller, clean);
  // The global bounds of the data (collective): the split's tolerance, and the boxes below.
  double global[6];
  ReduceBounds(controller, clean, global);
  const bool any = global[0] <= -global[1];
  double diagonal = 0.0;
  for (int i = 0; any && i < 3; ++i)
  {
    diagonal += (global[2 * i] + global[2 * i + 1]) * (global[2 * i] + global[2 * i + 1]);
  }
  diagonal = std::sqrt(diagonal);

  // vtkRedistributeDataSetFilter's kd-tree has a power-of-two number of leaves (4 for 3
  // ranks). Ask for that many and deal them out in contiguous runs (diy's ContiguousAssigner):
  // where a rank gets two leaves they are siblings, so every rank's region is a box and the
  // regions form a kd-tree, which is what IceT's box ordering needs. (Asking for 3 partitions
  // with one box per rank lost the fourth leaf's cells.) The cells are split at the planes
  // between the leaves, conformingly, and each goes whole to its leaf (see
  // vtkTetraSplitRedistribute): the pieces tile the boxes, as the one mesh, so that each
  // rank's image is the serial image's part in its box.
  int leaves = 1;
  while (leaves < ranks)
  {
    leaves *= 2;
  }
  auto assigner = std::make_shared<diy::ContiguousAssigner>(ranks, leaves);
  vtkNew<vtkTetraSplitRedistribute> redistribute;
  redistribute->Tolerance = 1e-9 * diagonal;
  redistribute->SetController(controller);
  redistribute->SetNumberOfPartitions(leaves);
  redistribute->SetGenerateGlobalCellIds(false);
  redistribute->SetPreservePartitionsInOutput(false);
  redistribute->SetAssigner(assigner);
  redistribute->SetInputDataObject(clean);
  redistribute->Update();
  this->CellsAfterSplit = redistribute->CellsAfterSplit;
  // The pieces from different ranks (and the reader's pieces) come with their own copies of
  // the points they share; merged here (coincident positions: the split's new points are
  // the same bit for bit on every rank), the rank's cells share their faces again, as in
  // the one mesh, instead of meeting at pairs of boundary faces.
  vtkNew<vtkStaticCleanUnstructuredGrid> merge;
  merge->ToleranceIsAbsoluteOn();
  merge->SetAbsoluteTolerance(0.0);
  merge->RemoveUnusedPointsOn();
  // (Tetrahedra: what SPLIT_BOUNDARY_CELLS leaves where the conforming split is not hooked in;
  // the split's output is tetrahedra already.)
  merge->SetInputData(
    Tetrahedra(CleanGrid(vtkUnstructuredGrid::SafeDownCast(redistribute->GetOutputDataObject(0)))));
  merge->Update();
  this->DistributedPiece = CleanGrid(merge->GetOutput());
  this->CellsAfterRedistribution = this->DistributedPiece->GetNumberOfCells();

  // Same cuts on every rank (computed collectively); none when every piece is empty.
  // This rank's region: the union of its leaves, clipped to the data's bounds. The kd-tree
  // boxes cover more than the data; the view resets the camera to the union of the bounds it
  // is given, so the union is then the data's, as in serial.
  const auto& cuts = redistribute->GetCuts();
  if (static_cast<int>(cuts.size()) != leaves)
  {
    vtkErrorMacro("vtkRedistributeDataSetFilter made " << cuts.size() << " boxes for " << leaves
                                                       << " partitions; ranks left unordered.");
  }
  else if (any)
  {
    this->RankBox = RankRegion(cuts, *assigner, rank, global);
    if (!this->RankBox.IsValid())
    {
      vtkErrorMacro("rank " << rank << ": its kd-tree leaves do not form a box.");
    }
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
  vtkDataObject* piece = this->DistributedPiece ? this->DistributedPiece.Get()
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
  tv::PrintFields(os, indent, "Method", this->Method, "IntegrationMode", this->IntegrationMode,
    "BlendMode", this->BlendMode);
  // What the mapper drew the last frame with (vtkTetraVolumeMapper::Methods) and why.
  tv::PrintFields(os, indent, "LastMethod", this->TetraMapper->GetLastMethod(),
    "LastFallbackReason", this->TetraMapper->GetLastFallbackReason(), "CellsBeforeRedistribution",
    this->CellsBeforeRedistribution, "CellsAfterSplit", this->CellsAfterSplit,
    "CellsAfterRedistribution", this->CellsAfterRedistribution);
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
