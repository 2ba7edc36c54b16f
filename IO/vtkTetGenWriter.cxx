// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetGenWriter.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDemandDrivenPipeline.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkTetGenWriter);

vtkTetGenWriter::vtkTetGenWriter()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(0);
}

vtkTetGenWriter::~vtkTetGenWriter()
{
  this->SetFileName(nullptr);
}

int vtkTetGenWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

vtkUnstructuredGrid* vtkTetGenWriter::GetInput()
{
  return vtkUnstructuredGrid::SafeDownCast(this->GetInputDataObject(0, 0));
}

int vtkTetGenWriter::Write()
{
  if (this->GetNumberOfInputConnections(0) < 1)
  {
    vtkErrorMacro("No input to write.");
    return 0;
  }
  this->Success = false;
  this->Modified();
  this->Update();
  return this->Success ? 1 : 0;
}

vtkTypeBool vtkTetGenWriter::ProcessRequest(
  vtkInformation* request, vtkInformationVector** inInfo, vtkInformationVector* outInfo)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA()))
  {
    // The result is in Success; a failure is already reported, so the pipeline is told 1
    // (as vtkWriter does) to avoid a second, vaguer error from the executive.
    this->Success = this->WriteData(vtkUnstructuredGrid::GetData(inInfo[0], 0));
    return 1;
  }
  return this->Superclass::ProcessRequest(request, inInfo, outInfo);
}

namespace
{
struct FileCloser
{
  void operator()(FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<FILE, FileCloser>;

/// `path` opened for writing, with the writer's comment line, when the file carries
/// attributes the comment that names them, then the TetGen `header` line; null when it cannot
/// be opened.
File OpenForWriting(
  const std::string& path, const std::string& comment, int attributes, const std::string& header)
{
  File f(std::fopen(path.c_str(), "w"));
  if (f)
  {
    std::fprintf(f.get(), "# Written by vtkTetGenWriter\n");
    if (attributes > 0)
    {
      std::fprintf(f.get(), "%s\n", comment.c_str());
    }
    std::fprintf(f.get(), "%s\n", header.c_str());
  }
  return f;
}

/// The numeric arrays of a point or cell data, and the comment that names them.
std::vector<vtkDataArray*> Attributes(
  vtkFieldData* fd, const char* key, std::string& comment, int& count)
{
  std::vector<vtkDataArray*> arrays;
  comment = std::string("# ") + key;
  count = 0;
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* a = fd->GetArray(i);
    if (!a || a->GetNumberOfComponents() < 1)
    {
      continue;
    }
    std::string name = a->GetName() ? a->GetName() : "";
    for (char& c : name)
    {
      if (c == ' ' || c == '\t' || c == '#' || c == '\r' || c == '\n')
      {
        c = '_';
      }
    }
    if (name.empty())
    {
      name = "array_" + std::to_string(i);
    }
    comment += " " + name + "/" + std::to_string(a->GetNumberOfComponents());
    count += a->GetNumberOfComponents();
    arrays.push_back(a);
  }
  return arrays;
}

void WriteValues(FILE* f, const std::vector<vtkDataArray*>& arrays, vtkIdType i)
{
  for (vtkDataArray* a : arrays)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      std::fprintf(f, " %.17g", a->GetComponent(i, c));
    }
  }
}

std::string BaseName(const char* fileName)
{
  std::string name = fileName;
  for (const std::string ext : { ".node", ".ele" })
  {
    if (name.size() >= ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
    {
      name.resize(name.size() - ext.size());
      break;
    }
  }
  return name;
}
} // namespace

bool vtkTetGenWriter::WriteData(vtkUnstructuredGrid* input)
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return false;
  }
  if (!input || !input->GetPoints())
  {
    vtkErrorMacro("The input has no points.");
    return false;
  }
  const vtkIdType np = input->GetNumberOfPoints();
  const vtkIdType nt = input->GetNumberOfCells();
  for (vtkIdType c = 0; c < nt; ++c)
  {
    if (input->GetCellType(c) != VTK_TETRA)
    {
      vtkErrorMacro("Cell " << c << " is of VTK type " << input->GetCellType(c)
                            << ", not a tetrahedron (" << VTK_TETRA
                            << "): TetGen's .ele holds only tetrahedra. Tetrahedralize first "
                               "(vtkDataSetTriangleFilter).");
      return false;
    }
  }
  vtkPoints* pts = input->GetPoints();
  for (vtkIdType p = 0; p < np; ++p)
  {
    double x[3];
    pts->GetPoint(p, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      vtkErrorMacro("Point " << p << " has a non-finite coordinate.");
      return false;
    }
  }
  const std::string base = BaseName(this->FileName);
  const long long b = this->IndexBase;

  std::string pcomment, ccomment;
  int npa = 0, nca = 0;
  const auto parrays = Attributes(input->GetPointData(), "point_arrays:", pcomment, npa);
  const auto carrays = Attributes(input->GetCellData(), "cell_arrays:", ccomment, nca);

  // The file base + ext with its comments and header, or nullptr with the error reported.
  auto open =
    [&](const char* ext, const std::string& comment, int attributes, const std::string& header)
  {
    File f = OpenForWriting(base + ext, comment, attributes, header);
    if (!f)
    {
      vtkErrorMacro("Cannot open " << base << ext << " for writing.");
    }
    return f;
  };
  // Whether all of base + ext was written; the error reported when not.
  auto written = [&](const File& f, const char* ext)
  {
    if (std::ferror(f.get()))
    {
      vtkErrorMacro("Error writing " << base << ext << ".");
      return false;
    }
    return true;
  };

  // <#points> 3 <#attributes> 0 (no boundary markers)
  File node = open(".node", pcomment, npa,
    std::to_string(static_cast<long long>(np)) + " 3 " + std::to_string(npa) + " 0");
  if (!node)
  {
    return false;
  }
  for (vtkIdType p = 0; p < np; ++p)
  {
    double x[3];
    pts->GetPoint(p, x);
    std::fprintf(
      node.get(), "%lld %.17g %.17g %.17g", static_cast<long long>(p) + b, x[0], x[1], x[2]);
    WriteValues(node.get(), parrays, p);
    std::fputc('\n', node.get());
  }
  if (!written(node, ".node"))
  {
    return false;
  }

  // <#tetrahedra> 4 <#attributes>
  File ele = open(".ele", ccomment, nca,
    std::to_string(static_cast<long long>(nt)) + " 4 " + std::to_string(nca));
  if (!ele)
  {
    return false;
  }
  for (vtkIdType c = 0; c < nt; ++c)
  {
    const vtkIdType* ids = nullptr;
    vtkIdType n = 0;
    input->GetCellPoints(c, n, ids);
    std::fprintf(ele.get(), "%lld", static_cast<long long>(c) + b);
    for (vtkIdType k = 0; k < n; ++k)
    {
      std::fprintf(ele.get(), " %lld", static_cast<long long>(ids[k]) + b);
    }
    WriteValues(ele.get(), carrays, c);
    std::fputc('\n', ele.get());
  }
  return written(ele, ".ele");
}

void vtkTetGenWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "IndexBase: " << this->IndexBase << "\n";
}
