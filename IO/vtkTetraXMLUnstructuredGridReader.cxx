// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraXMLUnstructuredGridReader.h"

#include "tvXMLDataParser.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkTetraXMLUnstructuredGridReader);

bool vtkTetraXMLUnstructuredGridReader::ExpatHasReparseDeferral()
{
  return tv::XMLDataParser::FindSetReparseDeferral() != nullptr;
}

void vtkTetraXMLUnstructuredGridReader::CreateXMLParser()
{
  if (this->XMLParser)
  {
    this->DestroyXMLParser();
  }
  this->XMLParser = tv::XMLDataParser::New();
}

void vtkTetraXMLUnstructuredGridReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ExpatHasReparseDeferral: " << ExpatHasReparseDeferral() << "\n";
}
