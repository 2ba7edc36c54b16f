// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkStructuredToTetrahedra
 * @brief   structured grids to a conforming mesh of tetrahedra, 6 per hexahedron
 *
 * Takes every grid kind of the classic classification (Cartesian and regular
 * vtkImageData, vtkRectilinearGrid, curvilinear vtkStructuredGrid such as a
 * PLOT3D block) and block-structured grids (a vtkMultiBlockDataSet of them)
 * and writes a vtkUnstructuredGrid of tetrahedra.
 *
 * Each hexahedron (i..i+1, j..j+1, k..k+1) is split into the 6 tetrahedra of
 * Kuhn's (Freudenthal's) triangulation: the monotone paths from corner
 * (0,0,0) to corner (1,1,1), one per permutation of the axes. All hexes share
 * the diagonal direction, so both hexes on a quad face cut it along the same
 * diagonal: the mesh is conforming (no T-junction faces). Tets are emitted
 * positively oriented. Blanked cells (vtkStructuredGrid::IsCellVisible) are
 * skipped. Point data is passed through, cell data is copied to the 6 tets
 * of each hex. Blocks of a multiblock input are appended with coincident
 * points merged (MergePoints, on by default) so that the mesh is connected
 * across block boundaries.
 */
#ifndef vtkStructuredToTetrahedra_h
#define vtkStructuredToTetrahedra_h

#include "vtkTetraVolumeIOModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

class VTKTETRAVOLUMEIO_EXPORT vtkStructuredToTetrahedra : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkStructuredToTetrahedra* New();
  vtkTypeMacro(vtkStructuredToTetrahedra, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Merge coincident points between blocks of a multiblock input (default on).
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);

protected:
  vtkStructuredToTetrahedra();
  ~vtkStructuredToTetrahedra() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool MergePoints = true;

private:
  vtkStructuredToTetrahedra(const vtkStructuredToTetrahedra&) = delete;
  void operator=(const vtkStructuredToTetrahedra&) = delete;
};

#endif
