// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraXMLPUnstructuredGridReader
 * @brief   vtkXMLPUnstructuredGridReader whose pieces read raw appended data with every expat
 *
 * A .pvtu's pieces are .vtu files, read by vtkTetraXMLUnstructuredGridReader
 * (see there why VTK 9.2's own reader fails on raw appended data with a
 * current expat).
 */
#ifndef vtkTetraXMLPUnstructuredGridReader_h
#define vtkTetraXMLPUnstructuredGridReader_h

#include "vtkTetraVolumeIOModule.h" // export macro
#include "vtkXMLPUnstructuredGridReader.h"

class VTKTETRAVOLUMEIO_EXPORT vtkTetraXMLPUnstructuredGridReader
  : public vtkXMLPUnstructuredGridReader
{
public:
  static vtkTetraXMLPUnstructuredGridReader* New();
  vtkTypeMacro(vtkTetraXMLPUnstructuredGridReader, vtkXMLPUnstructuredGridReader);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkTetraXMLPUnstructuredGridReader() = default;
  ~vtkTetraXMLPUnstructuredGridReader() override = default;

  vtkXMLDataReader* CreatePieceReader() override;
  void CreateXMLParser() override;

private:
  vtkTetraXMLPUnstructuredGridReader(const vtkTetraXMLPUnstructuredGridReader&) = delete;
  void operator=(const vtkTetraXMLPUnstructuredGridReader&) = delete;
};

#endif
