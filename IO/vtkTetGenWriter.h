// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetGenWriter
 * @brief   writes a vtkUnstructuredGrid of tetrahedra as TetGen .node / .ele files
 *
 * The counterpart of vtkTetGenReader, in TetGen 1.5's file formats (H. Si,
 * "TetGen, a Delaunay-based quality tetrahedral mesh generator", ACM TOMS
 * 41(2), 2015). Steps: (1) the input is checked first, so that nothing is
 * written for a grid TetGen cannot hold: every cell must be a VTK_TETRA
 * (the error names the first other cell and its type) and every coordinate
 * finite; (2) `<base>.node` gets the points and, as TetGen point attributes,
 * every component of every numeric point-data array; (3) `<base>.ele` gets
 * the tetrahedra and, as region attributes, every component of every
 * numeric cell-data array. A comment line in each file
 * (`# point_arrays: name/components ...`) keeps the array names, which
 * vtkTetGenReader restores; TetGen itself ignores comments. Values are
 * written with 17 significant digits, so a round trip is exact.
 * Indices start at IndexBase (1 by default, as TetGen's own output; 0 is
 * TetGen's -z).
 */
#ifndef vtkTetGenWriter_h
#define vtkTetGenWriter_h

#include "vtkAlgorithm.h"
#include "vtkTetraVolumeIOModule.h" // for export macro

#include <string> // for std::string

class vtkUnstructuredGrid;

class VTKTETRAVOLUMEIO_EXPORT vtkTetGenWriter : public vtkAlgorithm
{
public:
  static vtkTetGenWriter* New();
  vtkTypeMacro(vtkTetGenWriter, vtkAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The base name ("mesh" writes mesh.node and mesh.ele) or the .node / .ele path.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// First index in the files: 0 or 1 (default 1).
  vtkSetClampMacro(IndexBase, int, 0, 1);
  vtkGetMacro(IndexBase, int);

  /// Write the input; returns 1 on success, 0 (with an error) otherwise.
  int Write();

  ///@{
  /// The grid to write (or connect a pipeline with SetInputConnection).
  void SetInputData(vtkDataObject* input) { this->SetInputDataObject(0, input); }
  vtkUnstructuredGrid* GetInput();
  ///@}

  vtkTypeBool ProcessRequest(
    vtkInformation* request, vtkInformationVector** inInfo, vtkInformationVector* outInfo) override;

protected:
  vtkTetGenWriter();
  ~vtkTetGenWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  bool WriteData(vtkUnstructuredGrid* input);

  char* FileName = nullptr;
  int IndexBase = 1;
  bool Success = false;

private:
  vtkTetGenWriter(const vtkTetGenWriter&) = delete;
  void operator=(const vtkTetGenWriter&) = delete;
};

#endif
