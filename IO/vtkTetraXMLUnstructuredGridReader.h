// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraXMLUnstructuredGridReader
 * @brief   vtkXMLUnstructuredGridReader that reads raw appended data with every expat
 *
 * VTK's XML readers stop the XML parser where a file's raw (unencoded) binary
 * <AppendedData> begins. Expat 2.6 added "reparse deferral" (it holds back an
 * incomplete token until more input arrives), and Debian 12 backports it in
 * libexpat1 2.5.0-1+deb12u2. With it, VTK 9.2's parser has not yet seen the
 * AppendedData element when it checks, feeds the raw bytes to expat and fails
 * with "not well-formed (invalid token)" (VTK issue 19258). This happens to
 * every .vtu that vtkXMLUnstructuredGridWriter writes with its defaults
 * (appended, not encoded), ParaView's own files included.
 *
 * This reader is vtkXMLUnstructuredGridReader with one change: its parser
 * turns reparse deferral off (XML_SetReparseDeferralEnabled, looked up at run
 * time in the expat that VTK loaded; an expat without it needs nothing). Use it
 * where a .vtu may hold raw appended data; vtkTetraXMLPUnstructuredGridReader
 * does the same for .pvtu pieces.
 */
#ifndef vtkTetraXMLUnstructuredGridReader_h
#define vtkTetraXMLUnstructuredGridReader_h

#include "vtkTetraVolumeIOModule.h" // export macro
#include "vtkXMLUnstructuredGridReader.h"

class VTKTETRAVOLUMEIO_EXPORT vtkTetraXMLUnstructuredGridReader
  : public vtkXMLUnstructuredGridReader
{
public:
  static vtkTetraXMLUnstructuredGridReader* New();
  vtkTypeMacro(vtkTetraXMLUnstructuredGridReader, vtkXMLUnstructuredGridReader);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Whether the expat in this process has reparse deferral (and so whether
   * VTK's own XML readers fail on raw appended data here).
   */
  static bool ExpatHasReparseDeferral();

protected:
  vtkTetraXMLUnstructuredGridReader() = default;
  ~vtkTetraXMLUnstructuredGridReader() override = default;

  void CreateXMLParser() override;

private:
  vtkTetraXMLUnstructuredGridReader(const vtkTetraXMLUnstructuredGridReader&) = delete;
  void operator=(const vtkTetraXMLUnstructuredGridReader&) = delete;
};

#endif
