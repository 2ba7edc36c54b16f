// SPDX-License-Identifier: BSD-3-Clause
// vtkXMLDataParser with expat's reparse deferral off (see vtkTetraXMLUnstructuredGridReader.h):
// the parser of TetraVolume's XML readers.
#ifndef tvXMLDataParser_h
#define tvXMLDataParser_h

#include "vtkXMLDataParser.h"

namespace tv
{
class XMLDataParser : public vtkXMLDataParser
{
public:
  static XMLDataParser* New();
  vtkTypeMacro(XMLDataParser, vtkXMLDataParser);

  /// XML_SetReparseDeferralEnabled of the expat VTK loaded, or null where it has none.
  using SetReparseDeferral = unsigned char (*)(void*, unsigned char);
  static SetReparseDeferral FindSetReparseDeferral();

protected:
  XMLDataParser() = default;
  ~XMLDataParser() override = default;
  int CreateParser() override;
};
} // namespace tv

#endif
