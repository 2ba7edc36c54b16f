// SPDX-License-Identifier: BSD-3-Clause
// Helpers of the mesh tests: the smallest tet grids and a built mesh's volume.
#ifndef tvMeshTestUtils_h
#define tvMeshTestUtils_h

#include "vtkTetraMesh.h"

#include "vtkCellType.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <utility>

namespace tvtest
{
/// The corner tet (0,0,0), (1,0,0), (0,1,0), (0,0,1), wound inside out with `inverted`; with
/// `second`, also the point (1,1,1) and the tet (1,2,3,4) across the slanted face. No arrays.
inline vtkSmartPointer<vtkUnstructuredGrid> CornerTets(bool second = false, bool inverted = false)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> p;
  p->InsertNextPoint(0, 0, 0);
  p->InsertNextPoint(1, 0, 0);
  p->InsertNextPoint(0, 1, 0);
  p->InsertNextPoint(0, 0, 1);
  if (second)
  {
    p->InsertNextPoint(1, 1, 1);
  }
  g->SetPoints(p);
  vtkIdType a[4] = { 0, 1, 2, 3 };
  if (inverted)
  {
    std::swap(a[1], a[2]);
  }
  g->InsertNextCell(VTK_TETRA, 4, a);
  if (second)
  {
    vtkIdType b[4] = { 1, 2, 3, 4 };
    g->InsertNextCell(VTK_TETRA, 4, b);
  }
  return g;
}

/// The summed signed volume of a built mesh's tets; `nonPositive`: how many are <= 0.
inline double SignedVolume(vtkTetraMesh* mesh, vtkIdType& nonPositive)
{
  double total = 0.0;
  nonPositive = 0;
  for (vtkIdType t = 0; t < mesh->GetNumberOfTets(); ++t)
  {
    const double v = mesh->GetTetSignedVolume(t);
    nonPositive += v > 0.0 ? 0 : 1;
    total += v;
  }
  return total;
}

/// The summed volume of a built mesh's tets, each expected positive.
inline double MeshVolume(vtkTetraMesh* mesh)
{
  vtkIdType nonPositive = 0;
  const double v = SignedVolume(mesh, nonPositive);
  EXPECT_EQ(nonPositive, 0) << "tets with a volume <= 0";
  return v;
}
} // namespace tvtest

#endif
