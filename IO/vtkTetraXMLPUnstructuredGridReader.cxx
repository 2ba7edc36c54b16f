// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraXMLPUnstructuredGridReader.h"

#include "tvXMLDataParser.h"
#include "vtkTetraXMLUnstructuredGridReader.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkTetraXMLPUnstructuredGridReader);

vtkXMLDataReader* vtkTetraXMLPUnstructuredGridReader::CreatePieceReader()
{
  return vtkTetraXMLUnstructuredGridReader::New();
}

void vtkTetraXMLPUnstructuredGridReader::CreateXMLParser()
{
  if (this->XMLParser)
  {
    this->DestroyXMLParser();
  }
  this->XMLParser = tv::XMLDataParser::New();
}

void vtkTetraXMLPUnstructuredGridReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
