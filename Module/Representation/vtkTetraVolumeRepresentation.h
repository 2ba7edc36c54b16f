// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraVolumeRepresentation
 * @brief   ParaView representation "Tetra Volume": unstructured grids through TetraVolume
 *
 * A vtkUnstructuredGridVolumeRepresentation (ParaView 5.11) whose volume mapper is
 * TetraVolume's vtkTetraVolumeMapper, with two more properties:
 *
 * - Method: Auto, Ray Cast, Cell Projection (vtkTetraVolumeMapper::SetMethod);
 * - Integration: Auto, Constant, Pre-Integrated, Partial Pre-Integrated, Exact
 *   (vtkTetraVolumeMapper::SetIntegrationMode).
 *
 * Everything else is the superclass's: non-tetrahedral cells are tetrahedralized by its
 * vtkVolumeRepresentationPreprocessor, the colour and opacity come from ParaView's colour
 * map editor (LookupTable -> SetColor, ScalarOpacityFunction -> SetScalarOpacity), and in
 * parallel it asks vtkPVRenderView for ordered compositing with the data redistributed so
 * that each rank's piece composites in visibility order.
 *
 * The mapper is made in one place, CreateTetraVolumeMapper() (see the .cxx). While it
 * returns nullptr (vtkTetraVolumeMapper not yet in the module), the representation renders
 * with the superclass's mapper, the one ParaView's own "Volume" representation uses
 * (vtkProjectedTetrahedraMapper), and Method / Integration are only stored;
 * GetUsesTetraVolumeMapper() says which case holds.
 */
#ifndef vtkTetraVolumeRepresentation_h
#define vtkTetraVolumeRepresentation_h

#include "vtkTetraVolumeRepresentationModule.h" // for export macro
#include "vtkUnstructuredGridVolumeRepresentation.h"

class vtkAbstractVolumeMapper;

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
    METHOD_CELL_PROJECTION = 2
  };
  enum IntegrationValue
  {
    INTEGRATION_AUTO = 0,
    INTEGRATION_CONSTANT = 1,
    INTEGRATION_PRE_INTEGRATED = 2,
    INTEGRATION_PARTIAL_PRE_INTEGRATED = 3,
    INTEGRATION_EXACT = 4
  };

  ///@{
  /// Method and integration of the TetraVolume mapper (stored only while there is none).
  vtkSetClampMacro(Method, int, METHOD_AUTO, METHOD_CELL_PROJECTION);
  vtkGetMacro(Method, int);
  vtkSetClampMacro(IntegrationMode, int, INTEGRATION_AUTO, INTEGRATION_EXACT);
  vtkGetMacro(IntegrationMode, int);
  ///@}

  /// 1 when the volume is drawn by vtkTetraVolumeMapper, 0 on the fallback mapper.
  int GetUsesTetraVolumeMapper() const { return this->TetraMapper ? 1 : 0; }

  /// Keeps the TetraVolume mapper active; ParaView's SelectMapper (inherited from the base
  /// proxy, not exposed) only chooses among ParaView's mappers on the fallback.
  void SetActiveVolumeMapper(const char* name) override;

  /// The name under which the TetraVolume mapper is registered (AddVolumeMapper).
  static const char* TetraMapperName() { return "Tetra Volume"; }

protected:
  vtkTetraVolumeRepresentation();
  ~vtkTetraVolumeRepresentation() override;

  /// Superclass's parameters (array, scalar mode, property), then Method / Integration.
  void UpdateMapperParameters() override;

  /// The TetraVolume mapper, or nullptr while the module has none (see the .cxx).
  static vtkAbstractVolumeMapper* CreateTetraVolumeMapper();
  /// Push Method / Integration to the mapper made by CreateTetraVolumeMapper.
  static void ApplyTetraVolumeSettings(vtkAbstractVolumeMapper* mapper, int method, int mode);

  int Method = METHOD_AUTO;
  int IntegrationMode = INTEGRATION_AUTO;
  vtkAbstractVolumeMapper* TetraMapper = nullptr;

private:
  vtkTetraVolumeRepresentation(const vtkTetraVolumeRepresentation&) = delete;
  void operator=(const vtkTetraVolumeRepresentation&) = delete;
};

#endif
