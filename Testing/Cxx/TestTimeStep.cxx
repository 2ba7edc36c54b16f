// SPDX-License-Identifier: BSD-3-Clause
// A new scalar field on the same cells (a time step): vtkTetraMesh keeps its topology, the
// sorts keep their per-mesh data, and the GPU mappers render the new values exactly.
#include "tvGPUTestUtils.h"
#include "tvScenes.h"
#include "vtkMPVOVisibilitySort.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraMesh.h"
#include "vtkXMPVOVisibilitySort.h"

#include "vtkAbstractMapper.h"
#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
vtkDataArray* Scalars(vtkUnstructuredGrid* g)
{
  return g->GetPointData()->GetScalars();
}

/// s -> lo + hi - s: the same range, other values.
void MirrorScalars(vtkUnstructuredGrid* g)
{
  vtkDataArray* a = Scalars(g);
  double r[2];
  a->GetRange(r);
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    a->SetComponent(i, 0, r[0] + r[1] - a->GetComponent(i, 0));
  }
  a->Modified();
}

std::vector<int32_t> Copy(const int32_t* p, vtkIdType n)
{
  return std::vector<int32_t>(p, p + n);
}

std::vector<vtkIdType> Order(vtkMPVOVisibilitySort* sort)
{
  std::vector<vtkIdType> order;
  while (vtkIdTypeArray* cells = sort->GetNextCells())
  {
    if (cells->GetNumberOfTuples() == 0)
    {
      break;
    }
    for (vtkIdType i = 0; i < cells->GetNumberOfTuples(); ++i)
    {
      order.push_back(cells->GetValue(i));
    }
  }
  return order;
}
// Point `id` of `g` moved by `by` along `axis`.
void MovePoint(vtkUnstructuredGrid* g, vtkIdType id, int axis, double by)
{
  double x[3];
  g->GetPoints()->GetPoint(id, x);
  x[axis] += by;
  g->GetPoints()->SetPoint(id, x);
  g->GetPoints()->Modified();
}
} // namespace

TEST(TimeStep, NewScalarsKeepTheTopology)
{
  auto grid = tv::MakeGridMesh(4);
  ASSERT_NE(Scalars(grid), nullptr);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(grid));
  const vtkMTimeType topology = mesh->GetTopologyTime();
  const vtkMTimeType build = mesh->GetBuildTime();
  EXPECT_FALSE(mesh->GetLastBuildKeptTopology());

  MirrorScalars(grid);
  EXPECT_TRUE(mesh->NeedsRebuild(grid));
  ASSERT_TRUE(mesh->Build(grid));
  EXPECT_TRUE(mesh->GetLastBuildKeptTopology());
  EXPECT_EQ(mesh->GetTopologyTime(), topology);
  EXPECT_GT(mesh->GetBuildTime(), build);

  // Everything equals a model built from scratch on the new values.
  vtkNew<vtkTetraMesh> fresh;
  ASSERT_TRUE(fresh->Build(grid));
  const vtkIdType nt = fresh->GetNumberOfTets();
  ASSERT_EQ(mesh->GetNumberOfTets(), nt);
  EXPECT_EQ(Copy(mesh->GetTets(), 4 * nt), Copy(fresh->GetTets(), 4 * nt));
  EXPECT_EQ(Copy(mesh->GetNeighbors(), 4 * nt), Copy(fresh->GetNeighbors(), 4 * nt));
  EXPECT_EQ(mesh->GetBoundaryFaces(), fresh->GetBoundaryFaces());
  EXPECT_EQ(mesh->GetReport().Summary(), fresh->GetReport().Summary());
  for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); ++p)
  {
    ASSERT_EQ(mesh->GetScalars()[p], Scalars(grid)->GetComponent(p, 0)) << "point " << p;
  }
  for (vtkIdType i = 0; i < 4 * nt; ++i)
  {
    ASSERT_EQ(mesh->GetGradients()[i], fresh->GetGradients()[i]) << "gradient entry " << i;
  }
}

TEST(TimeStep, ANewGridWithTheSameCellsKeepsTheTopology)
{
  auto grid = tv::MakeGridMesh(3);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(grid));
  const vtkMTimeType topology = mesh->GetTopologyTime();
  // What a reader gives for the next time step: new objects, the same content.
  vtkNew<vtkUnstructuredGrid> next;
  next->DeepCopy(grid);
  MirrorScalars(next);
  ASSERT_TRUE(mesh->Build(next));
  EXPECT_TRUE(mesh->GetLastBuildKeptTopology());
  EXPECT_EQ(mesh->GetTopologyTime(), topology);
  EXPECT_EQ(mesh->GetScalars()[0], Scalars(next)->GetComponent(0, 0));
}

TEST(TimeStep, AMovedPointRebuildsTheTopology)
{
  auto grid = tv::MakeGridMesh(3);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(grid));
  const vtkMTimeType topology = mesh->GetTopologyTime();
  MovePoint(grid, 5, 0, 1e-3);
  ASSERT_TRUE(mesh->Build(grid));
  EXPECT_FALSE(mesh->GetLastBuildKeptTopology());
  EXPECT_GT(mesh->GetTopologyTime(), topology);
  // And a tolerance that shapes the model counts as topology too.
  const vtkMTimeType moved = mesh->GetTopologyTime();
  mesh->SetFlatTolerance(0.5 * mesh->GetFlatTolerance());
  ASSERT_TRUE(mesh->Build(grid));
  EXPECT_FALSE(mesh->GetLastBuildKeptTopology());
  EXPECT_GT(mesh->GetTopologyTime(), moved);
}

// The sorts given the built model (SetMesh) order the same tets as from the input, and a
// new scalar field costs them no new per-mesh data and no new sort for the same view.
TEST(TimeStep, SortsOnTheModelSkipScalarChanges)
{
  for (bool xmpvo : { false, true })
  {
    SCOPED_TRACE(xmpvo ? "XMPVO" : "MPVO");
    auto grid = tv::MakeGridMesh(4);
    vtkNew<vtkTetraMesh> mesh;
    ASSERT_TRUE(mesh->Build(grid));
    vtkSmartPointer<vtkMPVOVisibilitySort> own, given;
    if (xmpvo)
    {
      own = vtkSmartPointer<vtkXMPVOVisibilitySort>::New();
      given = vtkSmartPointer<vtkXMPVOVisibilitySort>::New();
    }
    else
    {
      own = vtkSmartPointer<vtkMPVOVisibilitySort>::New();
      given = vtkSmartPointer<vtkMPVOVisibilitySort>::New();
    }
    vtkNew<vtkCamera> camera;
    camera->SetPosition(2.5, 1.7, 3.1);
    camera->SetFocalPoint(0.5, 0.5, 0.5);
    given->SetMesh(mesh);
    for (vtkMPVOVisibilitySort* s : { own.Get(), given.Get() })
    {
      s->SetInput(grid);
      s->SetCamera(camera);
      s->SetDirectionToBackToFront();
      s->SetMaxCellsReturned(1 << 20);
      s->InitTraversal();
    }
    EXPECT_EQ(Order(given), Order(own));
    EXPECT_EQ(given->GetMesh(), mesh.Get());
    const vtkIdType ownSorts = own->GetNumberOfSorts();
    const vtkIdType givenSorts = given->GetNumberOfSorts();

    MirrorScalars(grid);
    ASSERT_TRUE(mesh->Build(grid));
    ASSERT_TRUE(mesh->GetLastBuildKeptTopology());
    own->InitTraversal();
    given->InitTraversal();
    EXPECT_EQ(Order(given), Order(own));
    EXPECT_GT(own->GetNumberOfSorts(), ownSorts) << "the input changed: its own model is rebuilt";
    EXPECT_EQ(given->GetNumberOfSorts(), givenSorts) << "same cells, same view: no new sort";

    // A moved point is a new topology: the given-model sort sorts again.
    MovePoint(grid, 7, 1, 1e-3);
    ASSERT_TRUE(mesh->Build(grid));
    given->InitTraversal();
    EXPECT_GT(given->GetNumberOfSorts(), givenSorts);
  }
}

// Both GPU mappers, after a time step, against the reference of the new values (the same
// bounds as their first frame: a stale buffer would be far off).
TEST(TimeStep, GPUMappersRenderTheNewScalars)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  vtkNew<vtkUnstructuredGrid> grid;
  grid->DeepCopy(scene.Grid);
  grid->GetPointData()->SetActiveScalars(scene.Array.c_str());
  vtkNew<vtkOpenGLCellProjectionMapper> cp;
  vtkNew<vtkOpenGLTetraRayCastMapper> rc;
  for (vtkTetraGPUVolumeMapper* m : { static_cast<vtkTetraGPUVolumeMapper*>(cp.Get()),
         static_cast<vtkTetraGPUVolumeMapper*>(rc.Get()) })
  {
    SCOPED_TRACE(m->GetClassName());
    m->SetInputData(grid);
    m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    m->SelectScalarArray(scene.Array.c_str());
    m->SetIntegrationMode(vtkTetraGPUVolumeMapper::Exact);
    m->CaptureFloatImageOn();
    tvtest::Viewer view(m, scene.Property);
    std::vector<double> rmse;
    for (int step = 0; step < 2; ++step)
    {
      view.Render(scene.Pose(0));
      const std::vector<float> img = tvtest::Capture(m);
      const std::vector<float> ref = tvtest::Reference(
        grid, scene.Array, false, scene.Property, view.Renderer->GetActiveCamera());
      ASSERT_EQ(img.size(), ref.size());
      const auto r = vtkTetraImageMetrics::Compare(
        img.data(), ref.data(), static_cast<long long>(tvtest::Size) * tvtest::Size);
      tvtest::Print(step == 0 ? "first field" : "after the time step", r);
      rmse.push_back(r.RMSE);
      if (step == 0)
      {
        MirrorScalars(grid);
      }
    }
    EXPECT_TRUE(m->GetMesh()->GetLastBuildKeptTopology());
    // Bound: twice the first frame's error plus float noise.
    EXPECT_LE(rmse[1], 2.0 * rmse[0] + 1e-4);
    EXPECT_LE(rmse[1], 1.0 / 255.0);
    MirrorScalars(grid); // back to the scene's field for the next mapper
  }
}
