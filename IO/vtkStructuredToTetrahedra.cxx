// SPDX-License-Identifier: BSD-3-Clause
#include "vtkStructuredToTetrahedra.h"

#include "tvTetVolume.h"

#include "vtkAppendFilter.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <vector>

vtkStandardNewMacro(vtkStructuredToTetrahedra);

vtkStructuredToTetrahedra::vtkStructuredToTetrahedra() = default;
vtkStructuredToTetrahedra::~vtkStructuredToTetrahedra() = default;

int vtkStructuredToTetrahedra::FillInputPortInformation(int, vtkInformation* info)
{
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkRectilinearGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkMultiBlockDataSet");
  return 1;
}

namespace
{
// One structured block (dims from the dataset) to tets; returns false when it is not structured.
bool SplitBlock(vtkDataSet* in, vtkUnstructuredGrid* out)
{
  int dims[3];
  vtkSmartPointer<vtkPoints> pts;
  vtkStructuredGrid* sg = vtkStructuredGrid::SafeDownCast(in);
  if (auto* img = vtkImageData::SafeDownCast(in))
  {
    img->GetDimensions(dims);
  }
  else if (auto* rg = vtkRectilinearGrid::SafeDownCast(in))
  {
    rg->GetDimensions(dims);
  }
  else if (sg)
  {
    sg->GetDimensions(dims);
    pts = sg->GetPoints();
  }
  else
  {
    return false;
  }
  if (!pts)
  {
    pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetDataTypeToDouble();
    pts->SetNumberOfPoints(in->GetNumberOfPoints());
    for (vtkIdType p = 0; p < in->GetNumberOfPoints(); ++p)
    {
      pts->SetPoint(p, in->GetPoint(p));
    }
  }
  out->SetPoints(pts);
  out->GetPointData()->PassData(in->GetPointData());
  const int cx = dims[0] - 1, cy = dims[1] - 1, cz = dims[2] - 1;
  if (cx < 1 || cy < 1 || cz < 1)
  {
    return true; // no hexahedra: an empty volume
  }
  const vtkIdType hexes = static_cast<vtkIdType>(cx) * cy * cz;
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(6 * hexes, 24 * hexes);
  vtkCellData* icd = in->GetCellData();
  vtkCellData* ocd = out->GetCellData();
  ocd->CopyAllocate(icd, 6 * hexes);
  // Kuhn's 6 tets: corner 0 = (0,0,0), corner 7 = (1,1,1), paths along axis orders.
  static const int order[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  auto pid = [&](int i, int j, int k)
  {
    return static_cast<vtkIdType>(i) +
      dims[0] * (static_cast<vtkIdType>(j) + static_cast<vtkIdType>(dims[1]) * k);
  };
  vtkIdType outCell = 0;
  for (int k = 0; k < cz; ++k)
  {
    for (int j = 0; j < cy; ++j)
    {
      for (int i = 0; i < cx; ++i)
      {
        const vtkIdType hex = i + static_cast<vtkIdType>(cx) * (j + static_cast<vtkIdType>(cy) * k);
        if (sg && !sg->IsCellVisible(hex))
        {
          continue;
        }
        for (const auto& o : order)
        {
          int c[3] = { i, j, k };
          vtkIdType v[4];
          v[0] = pid(c[0], c[1], c[2]);
          for (int s = 0; s < 2; ++s)
          {
            ++c[o[s]];
            v[s + 1] = pid(c[0], c[1], c[2]);
          }
          v[3] = pid(i + 1, j + 1, k + 1);
          if (tv::TetVolume6(pts, v) < 0.0)
          {
            std::swap(v[2], v[3]);
          }
          cells->InsertNextCell(4, v);
          ocd->CopyData(icd, hex, outCell++);
        }
      }
    }
  }
  out->SetCells(VTK_TETRA, cells);
  return true;
}
}

int vtkStructuredToTetrahedra::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (auto* ds = vtkDataSet::SafeDownCast(input))
  {
    if (!SplitBlock(ds, output))
    {
      vtkErrorMacro("Input " << ds->GetClassName() << " is not a structured grid.");
      return 0;
    }
    return 1;
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(input);
  if (!composite)
  {
    vtkErrorMacro("Input is " << (input ? input->GetClassName() : "null")
                              << "; expected a structured grid or a multiblock of them.");
    return 0;
  }
  vtkNew<vtkAppendFilter> append;
  append->SetMergePoints(this->MergePoints);
  vtkSmartPointer<vtkDataObjectTreeIterator> it;
  it.TakeReference(vtkDataObjectTree::SafeDownCast(composite)->NewTreeIterator());
  int blocks = 0;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    auto* ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    if (!ds)
    {
      continue;
    }
    vtkNew<vtkUnstructuredGrid> piece;
    if (!SplitBlock(ds, piece))
    {
      vtkErrorMacro(
        "Block " << blocks << " is a " << ds->GetClassName() << ", not a structured grid.");
      return 0;
    }
    append->AddInputData(piece);
    ++blocks;
  }
  if (blocks == 0)
  {
    vtkErrorMacro("The multiblock input has no structured blocks.");
    return 0;
  }
  append->Update();
  output->ShallowCopy(append->GetOutput());
  return 1;
}

void vtkStructuredToTetrahedra::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MergePoints: " << this->MergePoints << "\n";
}
