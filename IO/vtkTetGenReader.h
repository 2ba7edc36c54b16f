// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetGenReader
 * @brief   reads TetGen's .node / .ele (and .face) files into a vtkUnstructuredGrid
 *
 * The file formats are those of TetGen 1.5 (H. Si, "TetGen, a Delaunay-based
 * quality tetrahedral mesh generator", ACM TOMS 41(2), 2015; file formats in
 * its user manual, section 5):
 *
 * - `.node`: a header `<#points> <dimension=3> <#attributes> <#markers 0|1>`,
 *   then one line per point `<index> <x> <y> <z> [attributes] [marker]`.
 * - `.ele`: a header `<#tets> <nodes per tet 4|10> <#region attributes>`,
 *   then one line per tet `<index> <n1> <n2> <n3> <n4> [...] [attributes]`.
 * - `.face` (optional): a header `<#faces> <#markers 0|1>`, then
 *   `<index> <n1> <n2> <n3> [marker] [adjacent tets]`.
 *
 * Steps: (1) each file is split into lines, `#` starts a comment, blank
 * lines are skipped; (2) the header is checked (counts, dimension); (3) the
 * indices are 0- or 1-based, as the first point's index says (TetGen's
 * rule), and every later index must follow on; (4) every number is parsed
 * in full and checked (finite coordinates, node references in range;
 * attributes may be nan or inf, which vtkTetGenWriter writes for NaN scalars).
 * Any problem is a vtkErrorMacro naming the file, the line number and what
 * was expected, and the output is left empty; nothing is read past the end.
 *
 * Output: points (double), VTK_TETRA cells (the 4 corners of a 10-node tet,
 * with a warning), point attributes as point data "attribute_0", ... and
 * boundary markers as "boundary_marker"; region attributes as cell data
 * "region" (one) or "region_0", ... (several). Files written by
 * vtkTetGenWriter carry the original array names in a comment line
 * (`# point_arrays: name/components ...`, `# cell_arrays: ...`) and are read
 * back under those names. Faces of the .face file are stored as field data
 * ("face_points", 3 ids per face, 0-based, and "face_marker") so that the
 * output stays a pure tetrahedral volume.
 */
#ifndef vtkTetGenReader_h
#define vtkTetGenReader_h

#include "vtkTetraVolumeIOModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <string> // for std::string

class VTKTETRAVOLUMEIO_EXPORT vtkTetGenReader : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetGenReader* New();
  vtkTypeMacro(vtkTetGenReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The base name ("mesh" for mesh.node/mesh.ele) or the path of the .node, .ele or .face file.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// Read the .face file when there is one (default on).
  vtkSetMacro(ReadFaces, bool);
  vtkGetMacro(ReadFaces, bool);
  vtkBooleanMacro(ReadFaces, bool);

  /// The base name that FileName resolves to (without .node/.ele/.face).
  std::string GetBaseName() const;

protected:
  vtkTetGenReader();
  ~vtkTetGenReader() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  bool ReadFaces = true;

private:
  vtkTetGenReader(const vtkTetGenReader&) = delete;
  void operator=(const vtkTetGenReader&) = delete;
};

#endif
