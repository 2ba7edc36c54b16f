// SPDX-License-Identifier: BSD-3-Clause
// vtkStructuredToTetrahedra: 6 tets per hex, conforming (every face seen once is on the block's
// boundary), the seed's tet counts, every grid kind, multiblock merging, data kept.
#include "tvErrorCapture.h"
#include "tvMeshTestUtils.h"
#include "tvScenes.h"
#include "vtkStructuredToTetrahedra.h"
#include "vtkTetraMesh.h"

#include "vtkAbstractMapper.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace
{
/// A model of the tets with the first point (or cell) array as scalars.
vtkSmartPointer<vtkTetraMesh> Model(vtkUnstructuredGrid* g)
{
  auto mesh = vtkSmartPointer<vtkTetraMesh>::New();
  if (g->GetPointData()->GetNumberOfArrays() == 0 && g->GetCellData()->GetNumberOfArrays() == 0)
  {
    vtkNew<vtkDoubleArray> s;
    s->SetName("zero");
    s->SetNumberOfTuples(g->GetNumberOfPoints());
    s->FillValue(0.0);
    g->GetPointData()->AddArray(s);
  }
  const bool point = g->GetPointData()->GetNumberOfArrays() > 0;
  mesh->SetScalarMode(
    point ? VTK_SCALAR_MODE_USE_POINT_FIELD_DATA : VTK_SCALAR_MODE_USE_CELL_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName(
    point ? g->GetPointData()->GetArrayName(0) : g->GetCellData()->GetArrayName(0));
  EXPECT_TRUE(mesh->Build(g));
  return mesh;
}

/// Checks a single block's split against its dimensions: 6 tets per hex, all positive, no
/// non-manifold face, and every face seen once lies on the block's boundary in index space.
void CheckConformingBlock(
  vtkUnstructuredGrid* g, const int dims[3], double volume = -1.0, bool collapsedCells = false)
{
  const vtkIdType cx = dims[0] - 1, cy = dims[1] - 1, cz = dims[2] - 1;
  ASSERT_EQ(g->GetNumberOfCells(), 6 * cx * cy * cz);
  ASSERT_EQ(g->GetNumberOfPoints(), static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  vtkSmartPointer<vtkTetraMesh> mesh = Model(g);
  const auto& rep = mesh->GetReport();
  EXPECT_EQ(rep.InvertedTets, 0);
  EXPECT_EQ(rep.NonManifoldFaces, 0);
  EXPECT_EQ(rep.NonTetraCells, 0);
  EXPECT_EQ(rep.BoundaryFaces, 4 * (cx * cy + cy * cz + cz * cx)); // 2 triangles per quad
  const int32_t* tets = mesh->GetTets();
  vtkIdType offBoundary = 0;
  for (int64_t bf : mesh->GetBoundaryFaces())
  {
    int lo[3] = { 1, 1, 1 }, hi[3] = { 1, 1, 1 }; // all three vertices at index 0 / at the end
    for (int v = 0; v < 3; ++v)
    {
      const vtkIdType p = tets[4 * (bf / 4) + vtkTetraMesh::FaceVertex[bf % 4][v]];
      const vtkIdType ijk[3] = { p % dims[0], (p / dims[0]) % dims[1],
        p / (static_cast<vtkIdType>(dims[0]) * dims[1]) };
      for (int a = 0; a < 3; ++a)
      {
        lo[a] &= ijk[a] == 0 ? 1 : 0;
        hi[a] &= ijk[a] == dims[a] - 1 ? 1 : 0;
      }
    }
    if (!(lo[0] | lo[1] | lo[2] | hi[0] | hi[1] | hi[2]))
    {
      if (offBoundary++ == 0)
      {
        ADD_FAILURE() << "face " << bf % 4 << " of tet " << bf / 4
                      << " is seen once but is not on the block's boundary";
      }
    }
  }
  EXPECT_EQ(offBoundary, 0);
  vtkIdType nonPositive = 0;
  const double total = tvtest::SignedVolume(mesh, nonPositive);
  if (collapsedCells)
  {
    // The grid itself has coincident points (collapsed hexes): their tets have no volume and
    // are reported as degenerate; every other tet is positive.
    EXPECT_LE(nonPositive, rep.DegenerateTets);
  }
  else
  {
    EXPECT_EQ(rep.DegenerateTets, 0);
    EXPECT_EQ(nonPositive, 0);
  }
  if (volume > 0.0)
  {
    EXPECT_NEAR(total, volume, 1e-12 * volume);
  }
}

vtkSmartPointer<vtkUnstructuredGrid> Split(vtkDataObject* input, bool merge = true)
{
  vtkNew<vtkStructuredToTetrahedra> split;
  split->SetInputData(input);
  split->SetMergePoints(merge);
  split->Update();
  vtkSmartPointer<vtkUnstructuredGrid> out = split->GetOutput();
  return out;
}

/// Point data p = i + 10 j + 100 k and cell data c = hex id on a dataset.
void AddIndexArrays(vtkDataSet* ds, const int dims[3])
{
  vtkNew<vtkDoubleArray> p;
  p->SetName("p");
  p->SetNumberOfTuples(ds->GetNumberOfPoints());
  for (vtkIdType i = 0; i < ds->GetNumberOfPoints(); ++i)
  {
    p->SetValue(i,
      static_cast<double>(
        i % dims[0] + 10 * ((i / dims[0]) % dims[1]) + 100 * (i / (dims[0] * dims[1]))));
  }
  ds->GetPointData()->AddArray(p);
  vtkNew<vtkIntArray> c;
  c->SetName("c");
  c->SetNumberOfTuples(ds->GetNumberOfCells());
  for (vtkIdType i = 0; i < ds->GetNumberOfCells(); ++i)
  {
    c->SetValue(i, static_cast<int>(i));
  }
  ds->GetCellData()->AddArray(c);
}

/// Each tet's cell value is the id of the hex (in index space) that contains it.
void CheckDataKept(vtkDataSet* in, vtkUnstructuredGrid* out, const int dims[3])
{
  vtkDataArray* pin = in->GetPointData()->GetArray("p");
  vtkDataArray* pout = out->GetPointData()->GetArray("p");
  ASSERT_NE(pout, nullptr);
  ASSERT_EQ(pout->GetNumberOfTuples(), pin->GetNumberOfTuples());
  for (vtkIdType i = 0; i < pin->GetNumberOfTuples(); ++i)
  {
    ASSERT_EQ(pout->GetComponent(i, 0), pin->GetComponent(i, 0));
  }
  vtkDataArray* cout = out->GetCellData()->GetArray("c");
  ASSERT_NE(cout, nullptr);
  ASSERT_EQ(cout->GetNumberOfTuples(), out->GetNumberOfCells());
  for (vtkIdType t = 0; t < out->GetNumberOfCells(); ++t)
  {
    const vtkIdType* ids;
    vtkIdType n;
    out->GetCellPoints(t, n, ids);
    vtkIdType lo[3] = { dims[0], dims[1], dims[2] };
    for (vtkIdType k = 0; k < n; ++k)
    {
      const vtkIdType ijk[3] = { ids[k] % dims[0], (ids[k] / dims[0]) % dims[1],
        ids[k] / (static_cast<vtkIdType>(dims[0]) * dims[1]) };
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], ijk[a]);
      }
    }
    const vtkIdType hex =
      lo[0] + (dims[0] - 1) * (lo[1] + static_cast<vtkIdType>(dims[1] - 1) * lo[2]);
    ASSERT_EQ(cout->GetComponent(t, 0), static_cast<double>(hex)) << "tet " << t;
  }
}
} // namespace

namespace
{
vtkSmartPointer<vtkDataSet> CartesianImage(const int dims[3])
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims[0], dims[1], dims[2]);
  img->SetSpacing(0.5, 0.5, 0.5);
  img->SetOrigin(-1, 2, 0.25);
  return img;
}

/// Unequal spacings, one negative: the split must still give positively oriented tets.
vtkSmartPointer<vtkDataSet> FlippedImage(const int dims[3])
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims[0], dims[1], dims[2]);
  img->SetSpacing(0.3, -0.1, 2.0);
  return img;
}

vtkSmartPointer<vtkDataSet> Rectilinear(const int dims[3])
{
  auto rg = vtkSmartPointer<vtkRectilinearGrid>::New();
  rg->SetDimensions(dims[0], dims[1], dims[2]);
  const std::vector<double> xyz[3] = { { 0, 0.1, 0.5, 2.0 }, { -1, 0, 3 }, { 0, 1, 1.5, 1.75, 4 } };
  vtkNew<vtkDoubleArray> axis[3];
  for (int a = 0; a < 3; ++a)
  {
    for (double v : xyz[a])
    {
      axis[a]->InsertNextValue(v);
    }
  }
  rg->SetXCoordinates(axis[0]);
  rg->SetYCoordinates(axis[1]);
  rg->SetZCoordinates(axis[2]);
  return rg;
}

/// A sheared, bent block (a piece of an annulus).
vtkSmartPointer<vtkDataSet> Curvilinear(const int dims[3])
{
  auto sg = vtkSmartPointer<vtkStructuredGrid>::New();
  sg->SetDimensions(dims[0], dims[1], dims[2]);
  vtkNew<vtkPoints> pts;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
      {
        const double r = 1.0 + 0.2 * i + 0.02 * j * j, a = 0.25 * j + 0.05 * k;
        pts->InsertNextPoint(r * std::cos(a), r * std::sin(a), 0.3 * k + 0.05 * i);
      }
  sg->SetPoints(pts);
  return sg;
}

/// One structured block: how it is made, its dimensions and its volume (-1: not checked).
struct BlockCase
{
  const char* Name;
  vtkSmartPointer<vtkDataSet> (*Make)(const int dims[3]);
  int Dims[3];
  double Volume;
};

class StructuredBlock : public ::testing::TestWithParam<BlockCase>
{
};
}

TEST_P(StructuredBlock, IsConformingAndKeepsItsData)
{
  const BlockCase& c = GetParam();
  vtkSmartPointer<vtkDataSet> block = c.Make(c.Dims);
  AddIndexArrays(block, c.Dims);
  vtkSmartPointer<vtkUnstructuredGrid> g = Split(block);
  CheckConformingBlock(g, c.Dims, c.Volume);
  CheckDataKept(block, g, c.Dims);
}

INSTANTIATE_TEST_SUITE_P(Kinds, StructuredBlock,
  ::testing::Values(BlockCase{ "CartesianImageData", CartesianImage, { 5, 4, 3 }, 2.0 * 1.5 * 1.0 },
    BlockCase{ "RegularImageDataWithAFlippedAxis", FlippedImage, { 3, 6, 4 }, 0.6 * 0.5 * 6.0 },
    BlockCase{ "RectilinearGrid", Rectilinear, { 4, 3, 5 }, 2.0 * 4.0 * 4.0 },
    // Volumes are not checked, topology is.
    BlockCase{ "CurvilinearStructuredGrid", Curvilinear, { 6, 5, 4 }, -1.0 }),
  [](const ::testing::TestParamInfo<BlockCase>& i) { return std::string(i.param.Name); });

// A blanked cell is skipped: 6 tets fewer, the other tets keep their hex's data.
TEST(StructuredToTetrahedra, CurvilinearStructuredGridWithBlanking)
{
  const int dims[3] = { 6, 5, 4 };
  vtkSmartPointer<vtkDataSet> block = Curvilinear(dims);
  auto* sg = vtkStructuredGrid::SafeDownCast(block);
  AddIndexArrays(sg, dims);
  sg->BlankCell(7);
  vtkSmartPointer<vtkUnstructuredGrid> g = Split(sg);
  EXPECT_EQ(g->GetNumberOfCells(), 6 * (5 * 4 * 3 - 1));
  vtkDataArray* c = g->GetCellData()->GetArray("c");
  ASSERT_NE(c, nullptr);
  for (vtkIdType t = 0; t < c->GetNumberOfTuples(); ++t)
  {
    ASSERT_NE(c->GetComponent(t, 0), 7.0);
  }
}

TEST(StructuredToTetrahedra, FlatGridGivesNoTetsAndNoCrash)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(4, 4, 1);
  vtkSmartPointer<vtkUnstructuredGrid> g = Split(img);
  EXPECT_EQ(g->GetNumberOfCells(), 0);
}

TEST(StructuredToTetrahedra, UnstructuredInputIsAnError)
{
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkStructuredToTetrahedra> split;
  vtkNew<tv::ErrorCapture> m;
  split->AddObserver(vtkCommand::ErrorEvent, m);
  split->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, m);
  split->SetInputData(pd);
  split->Update();
  EXPECT_FALSE(m->Errors.empty());
  EXPECT_EQ(split->GetOutput()->GetNumberOfCells(), 0);
}

TEST(StructuredToTetrahedra, MultiBlockOfTwoAdjacentBlocksIsMerged)
{
  // Two 2x2x2-hex blocks side by side along x ([0,2] and [2,4]), one image, one curvilinear:
  // merged, their shared side is interior; the union is a 4x2x2-hex box.
  vtkNew<vtkImageData> a;
  a->SetDimensions(3, 3, 3);
  vtkNew<vtkStructuredGrid> b;
  b->SetDimensions(3, 3, 3);
  vtkNew<vtkPoints> pts;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        pts->InsertNextPoint(2 + i, j, k);
  b->SetPoints(pts);
  const int dims[3] = { 3, 3, 3 };
  AddIndexArrays(a, dims);
  AddIndexArrays(b, dims);
  vtkNew<vtkMultiBlockDataSet> mb;
  mb->SetBlock(0, a);
  mb->SetBlock(1, b);

  vtkSmartPointer<vtkUnstructuredGrid> g = Split(mb);
  EXPECT_EQ(g->GetNumberOfCells(), 2 * 6 * 8);
  EXPECT_EQ(g->GetNumberOfPoints(), 5 * 3 * 3); // the 9 shared points once
  ASSERT_NE(g->GetPointData()->GetArray("p"), nullptr);
  ASSERT_NE(g->GetCellData()->GetArray("c"), nullptr);
  vtkSmartPointer<vtkTetraMesh> mesh = Model(g);
  EXPECT_EQ(mesh->GetReport().NonManifoldFaces, 0);
  EXPECT_EQ(mesh->GetReport().InvertedTets, 0);
  EXPECT_EQ(mesh->GetReport().BoundaryFaces, 4 * (4 * 2 + 2 * 2 + 2 * 4));
  // Every face seen once is on the union box's sides; none on the shared side x = 2.
  double volume = 0.0;
  for (vtkIdType t = 0; t < mesh->GetNumberOfTets(); ++t)
  {
    volume += mesh->GetTetSignedVolume(t);
  }
  EXPECT_NEAR(volume, 16.0, 1e-12);
  for (int64_t bf : mesh->GetBoundaryFaces())
  {
    double n[3], d;
    mesh->GetFacePlane(bf / 4, static_cast<int>(bf % 4), n, d);
    const bool side =
      (std::abs(std::abs(n[0]) - 1) < 1e-12 && (std::abs(d) < 1e-12 || std::abs(d - 4) < 1e-12)) ||
      (std::abs(std::abs(n[1]) - 1) < 1e-12 && (std::abs(d) < 1e-12 || std::abs(d - 2) < 1e-12)) ||
      (std::abs(std::abs(n[2]) - 1) < 1e-12 && (std::abs(d) < 1e-12 || std::abs(d - 2) < 1e-12));
    EXPECT_TRUE(side) << "boundary face with normal (" << n[0] << ", " << n[1] << ", " << n[2]
                      << ") offset " << d;
  }
  // Point and cell data of both blocks are kept (cell ids 0..7 from each block).
  vtkDataArray* c = g->GetCellData()->GetArray("c");
  EXPECT_EQ(c->GetRange()[0], 0.0);
  EXPECT_EQ(c->GetRange()[1], 7.0);

  // Without merging the shared side stays a (double) boundary.
  vtkSmartPointer<vtkUnstructuredGrid> apart = Split(mb, false);
  EXPECT_EQ(apart->GetNumberOfPoints(), 2 * 27);
  EXPECT_EQ(Model(apart)->GetReport().BoundaryFaces, 2 * 4 * (3 * 4));
}

struct SceneCount
{
  const char* Name;
  vtkIdType Tets;
  int Dims[3];    // of the single structured block the scene is split from
  bool Collapsed; // the grid has coincident points (Blunt Fin: j = 0 and 1 meet at k = 0)
};

class SceneTetCount : public ::testing::TestWithParam<SceneCount>
{
};

TEST_P(SceneTetCount, MatchesTheSeedTableAndIsConforming)
{
  const SceneCount& c = GetParam();
  const auto t0 = std::chrono::steady_clock::now();
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene(c.Name, s, error)) << error;
  EXPECT_EQ(s.Grid->GetNumberOfCells(), c.Tets);
  CheckConformingBlock(s.Grid, c.Dims, -1.0, c.Collapsed);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Said, not asserted: speed is the benchmark's to measure, and a loaded machine is slow.
  std::cout << c.Name << ": scene built and checked in " << seconds << " s\n";
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneTetCount,
  ::testing::Values(SceneCount{ "grid16", 24576, { 17, 17, 17 }, false },
    SceneCount{ "grid32", 196608, { 33, 33, 33 }, false },
    SceneCount{ "bluntfin", 224874, { 40, 32, 32 }, true },
    SceneCount{ "loxpost", 616050, { 38, 76, 38 }, false },
    SceneCount{ "combustion", 258048, { 57, 33, 25 }, false }),
  [](const ::testing::TestParamInfo<SceneCount>& i) { return std::string(i.param.Name); });
