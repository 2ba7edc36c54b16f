// SPDX-License-Identifier: BSD-3-Clause
// Seeded random connectivity through vtkTetraMesh's validation: it must never crash or hang,
// and whenever it accepts a grid the model's invariants hold. TV_FUZZ_ITERATIONS sets the
// count (./run fuzz runs many more than ctest does).
#include "vtkTetraMesh.h"

#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

namespace
{
int Iterations()
{
  const char* env = std::getenv("TV_FUZZ_ITERATIONS");
  return env ? std::max(1, std::atoi(env)) : 300;
}

vtkSmartPointer<vtkUnstructuredGrid> RandomGrid(std::mt19937& rng)
{
  std::uniform_int_distribution<int> npts(1, 40);
  const int np = npts(rng);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 99);
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  for (int i = 0; i < np; ++i)
  {
    if (i > 0 && pick(rng) < 10)
    {
      double x[3];
      pts->GetPoint(i - 1, x); // a duplicate point
      pts->InsertNextPoint(x);
    }
    else if (pick(rng) < 10)
    {
      pts->InsertNextPoint(coord(rng), coord(rng), 0.0); // many coplanar points
    }
    else
    {
      pts->InsertNextPoint(coord(rng), coord(rng), coord(rng));
    }
  }
  g->SetPoints(pts);
  std::uniform_int_distribution<int> ncells(0, 30);
  std::uniform_int_distribution<int> id(-2, np + 2); // sometimes out of range
  const int types[] = { VTK_TETRA, VTK_TETRA, VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID,
    VTK_TRIANGLE, VTK_QUAD, VTK_LINE, VTK_VERTEX };
  const int sizes[] = { 4, 4, 4, 8, 6, 5, 3, 4, 2, 1 };
  const int nc = ncells(rng);
  const bool outOfRange = pick(rng) < 20;
  std::uniform_int_distribution<int> inRange(0, np - 1);
  for (int c = 0; c < nc; ++c)
  {
    const int k = pick(rng) % 10;
    vtkIdType ids[8];
    for (int v = 0; v < sizes[k]; ++v)
    {
      ids[v] = outOfRange ? id(rng) : inRange(rng);
    }
    g->InsertNextCell(types[k], sizes[k], ids);
  }
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (int i = 0; i < np; ++i)
  {
    s->InsertNextValue(pick(rng) < 5 ? std::nan("") : coord(rng));
  }
  g->GetPointData()->SetScalars(s);
  return g;
}
}

TEST(FuzzMesh, RandomConnectivityNeverBreaksTheModel)
{
  vtkObject::GlobalWarningDisplayOff(); // thousands of expected errors and warnings
  std::mt19937 rng(20261212);
  const int n = Iterations();
  int accepted = 0;
  for (int it = 0; it < n; ++it)
  {
    auto g = RandomGrid(rng);
    vtkNew<vtkTetraMesh> mesh;
    if (!mesh->Build(g))
    {
      continue;
    }
    ++accepted;
    const vtkIdType nt = mesh->GetNumberOfTets();
    const vtkIdType np = mesh->GetNumberOfPoints();
    ASSERT_GT(nt, 0);
    const int32_t* T = mesh->GetTets();
    const int32_t* N = mesh->GetNeighbors();
    vtkIdType boundary = 0;
    for (vtkIdType t = 0; t < nt; ++t)
    {
      for (int f = 0; f < 4; ++f)
      {
        ASSERT_GE(T[4 * t + f], 0);
        ASSERT_LT(T[4 * t + f], np);
        const int32_t nb = N[4 * t + f];
        if (nb < 0)
        {
          ++boundary;
          continue;
        }
        ASSERT_LT(nb, nt);
        int back = 0;
        for (int h = 0; h < 4; ++h)
          back += N[4 * nb + h] == t ? 1 : 0;
        // Symmetric unless this tet pairs with a neighbour twice (duplicate tets).
        ASSERT_GE(back, 1) << "iteration " << it << " tet " << t << " face " << f;
      }
      // After Build every tet is positively oriented, up to the degenerate ones (|6V| tiny).
      ASSERT_GT(mesh->GetTetSignedVolume(t), -1e-9) << "iteration " << it << " tet " << t;
    }
    EXPECT_EQ(boundary, mesh->GetReport().BoundaryFaces);
    EXPECT_EQ(static_cast<vtkIdType>(mesh->GetBoundaryFaces().size()), boundary);
  }
  vtkObject::GlobalWarningDisplayOn();
  // The generator must exercise both paths.
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, n);
}
