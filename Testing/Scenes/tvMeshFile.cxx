// SPDX-License-Identifier: BSD-3-Clause
#include "tvMeshFile.h"

#include "vtkAppendFilter.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkDataSetReader.h"
#include "vtkNew.h"
#include "vtkTetGenReader.h"
#include "vtkTetraXMLPUnstructuredGridReader.h"
#include "vtkTetraXMLUnstructuredGridReader.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLGenericDataObjectReader.h"

#include <algorithm>
#include <cctype>
#include <fstream>

namespace tv
{
const char* const MeshFileTypes = ".vtu, .pvtu, .vtk, .vts, .vtr, .vti, .vtm, .node";

namespace
{
/// Any data object as one unstructured grid (composite data: its leaves appended).
vtkSmartPointer<vtkUnstructuredGrid> AsGrid(vtkDataObject* d)
{
  if (auto* ug = vtkUnstructuredGrid::SafeDownCast(d))
  {
    return ug;
  }
  vtkNew<vtkAppendFilter> append;
  if (auto* cd = vtkCompositeDataSet::SafeDownCast(d))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(cd->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (auto* ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject()))
      {
        append->AddInputData(ds);
      }
    }
  }
  else if (auto* ds = vtkDataSet::SafeDownCast(d))
  {
    append->AddInputData(ds);
  }
  if (append->GetNumberOfInputConnections(0) == 0)
  {
    return nullptr;
  }
  append->Update();
  vtkSmartPointer<vtkUnstructuredGrid> g = append->GetOutput();
  return g;
}
}

vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& file, std::string& error)
{
  if (!std::ifstream(file).good())
  {
    error = "cannot open mesh file " + file;
    return nullptr;
  }
  const size_t dot = file.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : file.substr(dot);
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (ext == ".vtk")
  {
    vtkNew<vtkDataSetReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    grid = AsGrid(r->GetOutput());
  }
  else if (ext == ".vtu")
  {
    // Raw appended data too, whatever the expat (vtkTetraXMLUnstructuredGridReader.h).
    vtkNew<vtkTetraXMLUnstructuredGridReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    grid = r->GetOutput();
  }
  else if (ext == ".pvtu")
  {
    vtkNew<vtkTetraXMLPUnstructuredGridReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    grid = r->GetOutput();
  }
  else if (ext == ".vts" || ext == ".vtr" || ext == ".vti" || ext == ".vtm" || ext == ".pvts" ||
    ext == ".pvtr" || ext == ".pvti")
  {
    vtkNew<vtkXMLGenericDataObjectReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    grid = AsGrid(r->GetOutput());
  }
  else if (ext == ".ex2" || ext == ".exo" || ext == ".e" || ext == ".g")
  {
    // Debian's VTK::IOExodus cannot be linked without the NetCDF and HDF5 development packages
    // (its imported targets name theirs); Python's vtkmodules.vtkIOExodus reads these files.
    error = "tetra-bench does not read Exodus II files (" + file +
      "): this build has no VTK::IOExodus; the Python example (tetravolume_example.py) reads them, "
      "or save the mesh as .vtu";
    return nullptr;
  }
  else if (ext == ".node" || ext == ".ele")
  {
    vtkNew<vtkTetGenReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    grid = r->GetOutput();
  }
  else
  {
    error = "unsupported mesh file type: " + file + " (use " + MeshFileTypes + ")";
    return nullptr;
  }
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    error = "no cells in " + file;
    return nullptr;
  }
  return grid;
}
}
