// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraMesh: adjacency, boundary, gradients, validation report.
#include "tvMeshTestUtils.h"
#include "tvScenes.h"
#include "vtkTetraMesh.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace
{
vtkSmartPointer<vtkUnstructuredGrid> SingleTet(bool inverted)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = tvtest::CornerTets(false, inverted);
  tv::SetPointField(
    g, "s", [](const double* x) { return 1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[2]; });
  return g;
}
}

TEST(TetraMesh, GridAdjacencyIsSymmetric)
{
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(tv::MakeGridMesh(4)));
  const vtkIdType nt = mesh->GetNumberOfTets();
  ASSERT_EQ(nt, 6 * 64);
  const int32_t* nb = mesh->GetNeighbors();
  for (vtkIdType t = 0; t < nt; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      const int32_t n = nb[4 * t + f];
      if (n < 0)
        continue;
      int back = 0;
      for (int g = 0; g < 4; ++g)
        back += nb[4 * n + g] == t ? 1 : 0;
      EXPECT_EQ(back, 1) << "tet " << t << " face " << f;
    }
  }
}

TEST(TetraMesh, BoundaryFacesAreTheCubeFaces)
{
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(tv::MakeGridMesh(4)));
  // 6 cube sides x 16 quads x 2 triangles.
  EXPECT_EQ(mesh->GetReport().BoundaryFaces, 6 * 16 * 2);
  for (int64_t bf : mesh->GetBoundaryFaces())
  {
    double n[3], d;
    mesh->GetFacePlane(bf >> 2, static_cast<int>(bf & 3), n, d);
    // Outward unit normal of a cube side: one axis, +-1, and the plane at 0 or 1.
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (std::fabs(std::fabs(n[k]) - 1.0) < 1e-12)
        axis = k;
    ASSERT_GE(axis, 0);
    EXPECT_NEAR(d, n[axis] > 0 ? 1.0 : 0.0, 1e-12);
  }
}

TEST(TetraMesh, InteriorFacesHaveExactlyTwoTets)
{
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(tv::MakeGridMesh(3)));
  std::map<std::set<int32_t>, int> count;
  const int32_t* T = mesh->GetTets();
  for (vtkIdType t = 0; t < mesh->GetNumberOfTets(); ++t)
    for (int f = 0; f < 4; ++f)
    {
      std::set<int32_t> k;
      for (int v = 0; v < 3; ++v)
        k.insert(T[4 * t + vtkTetraMesh::FaceVertex[f][v]]);
      ++count[k];
    }
  vtkIdType once = 0;
  for (auto& kv : count)
  {
    EXPECT_LE(kv.second, 2);
    once += kv.second == 1 ? 1 : 0;
  }
  EXPECT_EQ(once, mesh->GetReport().BoundaryFaces);
  EXPECT_EQ(mesh->GetReport().NonManifoldFaces, 0);
}

TEST(TetraMesh, GradientReproducesLinearField)
{
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(SingleTet(false)));
  double g[3], g0;
  mesh->GetTetGradient(0, g, g0);
  EXPECT_NEAR(g[0], 2.0, 1e-12);
  EXPECT_NEAR(g[1], -3.0, 1e-12);
  EXPECT_NEAR(g[2], 0.5, 1e-12);
  EXPECT_NEAR(g0, 1.0, 1e-12);
  const float* gf = mesh->GetGradients();
  EXPECT_FLOAT_EQ(gf[0], 2.0f);
  EXPECT_FLOAT_EQ(gf[3], 1.0f);
}

TEST(TetraMesh, InvertedTetIsReorientedAndReported)
{
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(SingleTet(true)));
  EXPECT_EQ(mesh->GetReport().InvertedTets, 1);
  EXPECT_EQ(mesh->GetReport().FirstInvertedTet, 0);
  EXPECT_GT(mesh->GetTetSignedVolume(0), 0.0);
  // Outward planes: the opposite vertex is behind each face.
  for (int f = 0; f < 4; ++f)
  {
    double n[3], d, x[3];
    mesh->GetFacePlane(0, f, n, d);
    mesh->GetTetPoint(0, f, x);
    EXPECT_LT(n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - d, 0.0);
  }
}

TEST(TetraMesh, HostBytesPerTetWithinBudget)
{
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(tv::MakeGridMesh(16)));
  EXPECT_EQ(mesh->GetNumberOfTets(), 24576);
  EXPECT_LE(mesh->GetHostBytesPerTet(), 64.0);
}

// The slivers scene (Testing/Scenes/tvSceneStability.cxx): a 10^3 grid whose layer z3 is
// moved onto z4 (zero volume) and layer z6 to 1e-8 below z7 (thinner than float resolves at
// z ~ 0.7), with a column of 1e-5-wide needles. Flat tets are exactly those of the two thin
// layers; the needles, which float still resolves, are not flat.
TEST(TetraMesh, FlatTetsAreTheLayersFloatCannotResolve)
{
  tv::Scene s;
  std::string e;
  ASSERT_TRUE(tv::MakeScene("slivers", s, e)) << e;
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(s.Grid));
  const auto& flat = mesh->GetFlatTets();
  const std::set<vtkIdType> flatSet(flat.begin(), flat.end());
  EXPECT_EQ(flatSet.size(), flat.size()) << "no tet listed twice";
  EXPECT_TRUE(std::is_sorted(flat.begin(), flat.end()));
  EXPECT_GE(static_cast<vtkIdType>(flat.size()), mesh->GetReport().DegenerateTets);
  const double z4 = 0.4, z7 = 0.7;
  vtkIdType thinLayer = 0;
  for (vtkIdType t = 0; t < mesh->GetNumberOfTets(); ++t)
  {
    double zmin = 1e300, zmax = -1e300;
    for (int k = 0; k < 4; ++k)
    {
      double p[3];
      mesh->GetTetPoint(t, k, p);
      zmin = std::min(zmin, p[2]);
      zmax = std::max(zmax, p[2]);
    }
    const bool thin = (std::fabs(zmin - z4) < 1e-12 && std::fabs(zmax - z4) < 1e-12) ||
      (zmax - zmin < 1e-7 && std::fabs(zmax - z7) < 1e-7);
    thinLayer += thin;
    EXPECT_EQ(thin, flatSet.count(t) == 1) << "tet " << t << " z " << zmin << " .. " << zmax;
  }
  EXPECT_EQ(thinLayer, 1200) << "two layers of 10 x 10 hexes, 6 tets each";
}
