// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraVolumeRepresentation
 * @brief   ParaView representation "Tetra Volume": unstructured grids through TetraVolume
 *
 * A vtkUnstructuredGridVolumeRepresentation (ParaView 5.11) whose volume mapper is
 * TetraVolume's vtkTetraVolumeMapper, with three more properties:
 *
 * - Method: Auto, Ray Cast, Cell Projection, CPU Ray Cast (vtkTetraVolumeMapper::SetMethod);
 * - Integration: Auto, Constant, Pre-Integrated, Partial Pre-Integrated, Exact
 *   (vtkTetraVolumeMapper::SetIntegrationMode);
 * - BlendMode: Composite, Maximum Intensity, Minimum Intensity, Average Intensity, Additive
 *   (vtkVolumeMapper::BlendModes, as the 'Volume' representation of image data offers them;
 *   vtkTetraVolumeMapper::SetBlendMode).
 *
 * Everything else is the superclass's: non-tetrahedral cells are tetrahedralized by its
 * vtkVolumeRepresentationPreprocessor, the colour and opacity come from ParaView's colour
 * map editor (LookupTable -> SetColor, ScalarOpacityFunction -> SetScalarOpacity).
 *
 * In parallel (more than one process in the global controller) the representation
 * redistributes its data itself instead of letting vtkPVRenderView do it (see
 * RedistributeForOrderedCompositing): every rank, whatever its piece holds, runs the same
 * vtkRedistributeDataSetFilter over the leaves of a kd-tree (the power of two >= the number
 * of ranks; two sibling leaves to some ranks), with boundary cells split at the leaves'
 * planes, then tetrahedralizes what the split left. Each rank's cells then lie inside its
 * box, so IceT's box order is the visibility order of the pieces. The view is handed this
 * piece (ProcessViewRequest replaces the superclass's REQUEST_UPDATE), told not to
 * redistribute it (USE_BOUNDS_FOR_REDISTRIBUTION) and given the rank's box to order by. The
 * rendered array's range over all ranks is reduced there too and given to the mapper
 * (vtkTetraVolumeMapper::SetScalarRangeOverride), so every rank builds the transfer function
 * a serial render of the whole data builds.
 *
 * The mapper is registered with the superclass (AddVolumeMapper) under TetraMapperName() and
 * kept active: ParaView's own mappers are never selected.
 */
#ifndef vtkTetraVolumeRepresentation_h
#define vtkTetraVolumeRepresentation_h

#include "vtkBoundingBox.h"                     // for RankBox
#include "vtkSmartPointer.h"                    // for DistributedPiece
#include "vtkTetraVolumeRepresentationModule.h" // for export macro
#include "vtkUnstructuredGrid.h"                // for DistributedPiece
#include "vtkUnstructuredGridVolumeRepresentation.h"

#include <string> // for GlobalScalarRangeArray

class vtkMultiProcessController;
class vtkTetraVolumeMapper;

class VTKTETRAVOLUMEREPRESENTATION_EXPORT vtkTetraVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkTetraVolumeRepresentation* New();
  vtkTypeMacro(vtkTetraVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The property values (the XML's enumerations).
  enum MethodValue
  {
    METHOD_AUTO = 0,
    METHOD_RAY_CAST = 1,
    METHOD_CELL_PROJECTION = 2,
    METHOD_CPU_RAY_CAST = 3
  };
  enum IntegrationValue
  {
    INTEGRATION_AUTO = 0,
    INTEGRATION_CONSTANT = 1,
    INTEGRATION_PRE_INTEGRATED = 2,
    INTEGRATION_PARTIAL_PRE_INTEGRATED = 3,
    INTEGRATION_EXACT = 4
  };

  enum BlendModeValue
  {
    BLEND_COMPOSITE = 0,
    BLEND_MAXIMUM_INTENSITY = 1,
    BLEND_MINIMUM_INTENSITY = 2,
    BLEND_AVERAGE_INTENSITY = 3,
    BLEND_ADDITIVE = 4
  };

  ///@{
  /// Method, integration and blend mode of the TetraVolume mapper.
  vtkSetClampMacro(Method, int, METHOD_AUTO, METHOD_CPU_RAY_CAST);
  vtkGetMacro(Method, int);
  vtkSetClampMacro(IntegrationMode, int, INTEGRATION_AUTO, INTEGRATION_EXACT);
  vtkGetMacro(IntegrationMode, int);
  vtkSetClampMacro(BlendMode, int, BLEND_COMPOSITE, BLEND_ADDITIVE);
  vtkGetMacro(BlendMode, int);
  ///@}

  ///@{
  /// Shading of the volume (vtkVolumeProperty::SetShade and its lighting coefficients, as
  /// ParaView's Volume representation of image data has them): forwarded to the volume's
  /// property. Every method of vtkTetraVolumeMapper shades the volume.
  void SetShade(int shade);
  int GetShade();
  void SetAmbient(double v);
  void SetDiffuse(double v);
  void SetSpecular(double v);
  void SetSpecularPower(double v);
  ///@}

  /// Keeps the TetraVolume mapper active whatever name is asked for: ParaView's
  /// SelectMapper (inherited from the base proxy, not exposed) would choose one of its own.
  void SetActiveVolumeMapper(const char* name) override;

  /// The name under which the TetraVolume mapper is registered (AddVolumeMapper).
  static const char* TetraMapperName() { return "Tetra Volume"; }

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  /// This rank's piece after the last redistribution (nullptr in serial).
  vtkUnstructuredGrid* GetDistributedPiece() { return this->DistributedPiece; }
  /// Number of cells of this rank's piece before the last redistribution, after its split
  /// at the kd-tree planes, and after the redistribution.
  vtkGetMacro(CellsBeforeRedistribution, vtkIdType);
  vtkGetMacro(CellsAfterSplit, vtkIdType);
  vtkGetMacro(CellsAfterRedistribution, vtkIdType);

protected:
  vtkTetraVolumeRepresentation();
  ~vtkTetraVolumeRepresentation() override;

  /// Superclass's parameters (array, scalar mode, property), then Method / Integration /
  /// BlendMode and the global scalar range.
  void UpdateMapperParameters() override;

  /// Superclass (preprocessor), then, in parallel, RedistributeForOrderedCompositing.
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Collective: every rank calls it with the same controller whatever its piece holds (an
  /// empty or missing piece takes part as an empty grid); no branch taken on one rank only
  /// changes the calls made. Sets DistributedPiece and RankBox.
  void RedistributeForOrderedCompositing();

  /// The array the superclass tells the mapper to render (empty name, -1: none).
  void GetRenderedArray(std::string& name, int& association);
  /// Collective: the range of the rendered array over every rank's piece (GlobalScalarRange).
  void ReduceScalarRange(vtkMultiProcessController* controller, vtkUnstructuredGrid* piece);

  int Method = METHOD_AUTO;
  int IntegrationMode = INTEGRATION_AUTO;
  int BlendMode = BLEND_COMPOSITE;
  vtkSmartPointer<vtkTetraVolumeMapper> TetraMapper;
  vtkSmartPointer<vtkUnstructuredGrid> DistributedPiece;
  vtkBoundingBox RankBox;
  vtkIdType CellsBeforeRedistribution = 0;
  vtkIdType CellsAfterSplit = 0;
  vtkIdType CellsAfterRedistribution = 0;
  bool GlobalScalarRangeValid = false;
  double GlobalScalarRange[2] = { 0.0, 1.0 };
  std::string GlobalScalarRangeArray;
  int GlobalScalarRangeAssociation = -1;

private:
  vtkTetraVolumeRepresentation(const vtkTetraVolumeRepresentation&) = delete;
  void operator=(const vtkTetraVolumeRepresentation&) = delete;
};

#endif
