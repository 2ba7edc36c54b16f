// SPDX-License-Identifier: BSD-3-Clause
#include "tvCellSurvey.h"

#include "vtkCell.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <sstream>

namespace tv
{
namespace
{
// The points of a grid with room for `added` more (the polyhedra's apex points).
void CopyPointsWithRoom(vtkUnstructuredGrid* ug, vtkIdType added, vtkUnstructuredGrid* solid)
{
  const vtkIdType np = ug->GetNumberOfPoints();
  vtkPointData* inPD = ug->GetPointData();
  if (added == 0)
  {
    solid->SetPoints(ug->GetPoints());
    solid->GetPointData()->ShallowCopy(inPD);
    return;
  }
  vtkNew<vtkPoints> pts;
  pts->SetDataType(VTK_DOUBLE);
  pts->SetNumberOfPoints(np + added);
  for (vtkIdType p = 0; p < np; ++p)
  {
    pts->SetPoint(p, ug->GetPoint(p));
  }
  solid->SetPoints(pts);
  solid->GetPointData()->InterpolateAllocate(inPD, np + added);
  for (vtkIdType p = 0; p < np; ++p)
  {
    solid->GetPointData()->CopyData(inPD, p, p);
  }
}
} // namespace

/// "2 vtkPolyhedron, 1 vtkQuadraticWedge": how many cells of each type.
std::string CellKinds(const std::map<int, vtkIdType>& kinds)
{
  std::ostringstream s;
  for (const auto& k : kinds)
  {
    s << (s.tellp() > 0 ? ", " : "") << k.second << " "
      << vtkCellTypes::GetClassNameFromTypeId(k.first);
  }
  return s.str();
}

// Survey the cells of `ug` into `s` and the report; false with `error` for a cell that
// refers to a point out of range.
bool SurveyCells(
  vtkUnstructuredGrid* ug, CellSurvey& s, vtkTetraMesh::Report& info, std::string& error)
{
  const vtkIdType np = ug->GetNumberOfPoints(), nc = ug->GetNumberOfCells();
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const int type = ug->GetCellType(c);
    ug->GetCellPoints(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      const vtkIdType id = ids->GetId(k);
      if (id < 0 || id >= np)
      {
        std::ostringstream msg;
        msg << "Cell " << c << " refers to point " << id << ", outside [0, " << np << ").";
        error = msg.str();
        return false;
      }
    }
    if (type == VTK_TETRA)
    {
      continue;
    }
    if (vtkCellTypes::GetDimension(static_cast<unsigned char>(type)) != 3)
    {
      if (s.Lower++ == 0)
      {
        info.FirstDroppedCell = c;
      }
      ++s.Dropped[type];
      continue;
    }
    if (type == VTK_POLYHEDRON)
    {
      // Checked and split here, from the face stream (see tvPolyhedronSplit.h): VTK's own
      // split is the convex hull of the points.
      vtkIdType nfaces = 0;
      const vtkIdType* faces = nullptr;
      ug->GetFaceStream(c, nfaces, faces);
      tv::PolyhedronSplit split;
      std::string why;
      if (!ug->GetFaces() || !tv::SplitPolyhedron(nfaces, faces, ug->GetPoints(), split, why))
      {
        if (info.BadPolyhedra++ == 0)
        {
          info.FirstBadPolyhedron = c;
          info.BadPolyhedronReason = ug->GetFaces() ? why : "the grid has no face streams";
        }
        continue;
      }
      s.PolyPoints += split.AddedPoint ? 1 : 0;
      s.Splits.push_back(std::move(split));
      s.SplitCells.push_back(c);
    }
    if (s.NonTet++ == 0)
    {
      info.FirstNonTetraCell = c;
    }
    ++s.Converted[type];
  }
  info.NonTetraCells = s.NonTet;
  info.DroppedLowerDimCells = s.Lower;
  info.ConvertedCellKinds = CellKinds(s.Converted);
  info.DroppedCellKinds = CellKinds(s.Dropped);
  return true;
}

// VTK's own conforming split of a data set into tetrahedra.
vtkSmartPointer<vtkUnstructuredGrid> TriangulateCells(vtkDataSet* input)
{
  vtkNew<vtkDataSetTriangleFilter> split;
  split->TetrahedraOnlyOn();
  split->SetInputData(input);
  split->Update();
  return split->GetOutput();
}

// Keep the 3D cells of `ug` (the polyhedra as their tets, with their apex points added), then
// split the other non-tetrahedral ones.
vtkSmartPointer<vtkUnstructuredGrid> TetrahedralCells(
  vtkUnstructuredGrid* ug, const CellSurvey& s, vtkIdType badPolyhedra)
{
  const vtkIdType np = ug->GetNumberOfPoints(), nc = ug->GetNumberOfCells();
  vtkNew<vtkUnstructuredGrid> solid;
  vtkPointData* inPD = ug->GetPointData();
  CopyPointsWithRoom(ug, s.PolyPoints, solid);
  const vtkIdType kept = nc - s.Lower - badPolyhedra;
  solid->GetCellData()->CopyAllocate(ug->GetCellData(), kept);
  solid->Allocate(kept);
  vtkIdType nextPoint = np;
  size_t nextSplit = 0;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkIdList> vertices;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const int type = ug->GetCellType(c);
    if (vtkCellTypes::GetDimension(static_cast<unsigned char>(type)) != 3)
    {
      continue;
    }
    if (type != VTK_POLYHEDRON)
    {
      ug->GetCellPoints(c, ids);
      const vtkIdType nid = solid->InsertNextCell(type, ids);
      solid->GetCellData()->CopyData(ug->GetCellData(), c, nid);
      continue;
    }
    if (nextSplit == s.Splits.size() || s.SplitCells[nextSplit] != c)
    {
      continue; // a bad one, dropped
    }
    const tv::PolyhedronSplit& split = s.Splits[nextSplit++];
    vtkIdType apex = -1;
    if (split.AddedPoint)
    {
      apex = nextPoint++;
      solid->GetPoints()->SetPoint(apex, split.Apex);
      vertices->SetNumberOfIds(static_cast<vtkIdType>(split.Vertices.size()));
      std::copy(split.Vertices.begin(), split.Vertices.end(), vertices->GetPointer(0));
      std::vector<double> weights(split.Weights);
      solid->GetPointData()->InterpolatePoint(inPD, apex, vertices, weights.data());
    }
    for (size_t t = 0; t < split.Tets.size(); t += 4)
    {
      vtkIdType tet[4];
      for (int k = 0; k < 4; ++k)
      {
        tet[k] = split.Tets[t + k] == tv::PolyhedronSplit::NewPoint ? apex : split.Tets[t + k];
      }
      const vtkIdType nid = solid->InsertNextCell(VTK_TETRA, 4, tet);
      solid->GetCellData()->CopyData(ug->GetCellData(), c, nid);
    }
  }
  const bool others = std::any_of(s.Converted.begin(), s.Converted.end(),
    [](const std::pair<const int, vtkIdType>& k) { return k.first != VTK_POLYHEDRON; });
  if (!others)
  {
    return vtkSmartPointer<vtkUnstructuredGrid>(solid.GetPointer());
  }
  return TriangulateCells(solid);
}
} // namespace tv
