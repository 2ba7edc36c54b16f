// SPDX-License-Identifier: BSD-3-Clause
// Our visibility sorts inside VTK's own vtkProjectedTetrahedraMapper: what the mapper does
// with the batches of GetNextCells (VTK 9.2 does not draw the first batch of a new mapper's
// first frame), that our sorts' one-cell lead batches keep that to one tet, and tetra-bench's
// first image of VTK's mapper with our sort against the reference.
#include "tvBenchRun.h"
#include "tvScenes.h"
#include "vtkMPVOVisibilitySort.h"
#include "vtkXMPVOVisibilitySort.h"

#include "vtkCamera.h"
#include "vtkCellCenterDepthSort.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTetraMesh.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

namespace
{
// The order a vtkVisibilitySort hands out, through its batches.
std::vector<vtkIdType> Drain(vtkVisibilitySort* sort)
{
  std::vector<vtkIdType> order;
  sort->InitTraversal();
  while (vtkIdTypeArray* a = sort->GetNextCells())
  {
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      order.push_back(a->GetValue(i));
    }
  }
  return order;
}
} // namespace

namespace
{
// A sort that hands out a given order, the first batch of FirstBatch cells, then batches of
// MaxCellsReturned: to see what VTK's mapper does with each batch.
class FixedOrderSort : public vtkVisibilitySort
{
public:
  static FixedOrderSort* New();
  vtkTypeMacro(FixedOrderSort, vtkVisibilitySort);
  std::vector<vtkIdType> Order;
  vtkIdType FirstBatch = 1000;
  void InitTraversal() override { this->Cursor = 0; }
  vtkIdTypeArray* GetNextCells() override
  {
    const vtkIdType n = static_cast<vtkIdType>(this->Order.size());
    if (this->Cursor >= n)
    {
      return nullptr;
    }
    const vtkIdType k = std::min<vtkIdType>(
      this->Cursor == 0 ? this->FirstBatch : this->MaxCellsReturned, n - this->Cursor);
    this->Cells->SetNumberOfTuples(k);
    for (vtkIdType i = 0; i < k; ++i)
    {
      this->Cells->SetValue(i, this->Order[this->Cursor + i]);
    }
    this->Cursor += k;
    return this->Cells;
  }

private:
  vtkIdType Cursor = 0;
  vtkNew<vtkIdTypeArray> Cells;
};
vtkStandardNewMacro(FixedOrderSort);

// VTK's projected tetrahedra mapper with `sort` on grid16 at pose 0 in a new window set up as
// tetra-bench sets its own (alpha planes, no multisampling, transparent black): the RGBA
// (8-bit, row 0 at the bottom) of frame 1 and of frame 2, read without re-rendering.
struct MapperFrames
{
  std::vector<unsigned char> First, Second;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> Window; // kept for the renderer's world to display conversion
};
void RenderTwoFrames(tv::Scene& scene, vtkVisibilitySort* sort, int size, MapperFrames& out)
{
  vtkSmartPointer<vtkProjectedTetrahedraMapper> mapper =
    vtkSmartPointer<vtkProjectedTetrahedraMapper>::Take(vtkProjectedTetrahedraMapper::New());
  ASSERT_NE(mapper, nullptr) << "no OpenGL override of vtkProjectedTetrahedraMapper";
  mapper->SetInputData(scene.Grid);
  mapper->SelectScalarArray(scene.Array.c_str());
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SetVisibilitySort(sort);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(scene.Property);
  vtkRenderer* ren = out.Renderer;
  ren->AddVolume(volume);
  ren->SetBackground(0, 0, 0);
  ren->SetBackgroundAlpha(0.0);
  vtkRenderWindow* win = out.Window;
  win->SetOffScreenRendering(1);
  win->SetAlphaBitPlanes(1);
  win->SetMultiSamples(0);
  win->SetSize(size, size);
  win->AddRenderer(ren);
  tv::ApplyPose(scene.Pose(0), ren->GetActiveCamera());
  auto read = [&](std::vector<unsigned char>& px)
  {
    vtkNew<vtkFloatArray> data;
    win->GetRGBAPixelData(0, 0, size - 1, size - 1, 0, data);
    px.resize(data->GetNumberOfValues());
    for (vtkIdType i = 0; i < data->GetNumberOfValues(); ++i)
    {
      px[i] = static_cast<unsigned char>(std::lround(255.0 * data->GetValue(i)));
    }
  };
  win->Render();
  read(out.First);
  win->Render();
  read(out.Second);
  ren->RemoveVolume(volume);
}

// Pixels where two RGBA images differ by more than 2/255 in some channel.
std::vector<int> DifferingPixels(
  const std::vector<unsigned char>& a, const std::vector<unsigned char>& b)
{
  std::vector<int> px;
  for (size_t i = 0; i + 3 < a.size() && i + 3 < b.size(); i += 4)
  {
    for (int c = 0; c < 4; ++c)
    {
      if (std::abs(int(a[i + c]) - int(b[i + c])) > 2)
      {
        px.push_back(static_cast<int>(i / 4));
        break;
      }
    }
  }
  return px;
}
} // namespace

// The root cause of the dark column and streak that VTK's mapper showed with our sort (a VTK
// 9.2 bug, kept here as the minimal case): vtkOpenGLProjectedTetrahedraMapper sets up its
// vertex attributes only once a batch has been uploaded, so the first batch of a new mapper's
// first frame is not drawn. Frame 1 with batches of 1000 is exactly frame 2 without the first
// 1000 cells; VTK's own vtkCellCenterDepthSort loses its 1000 farthest cells the same way.
TEST(VisibilitySort, VTKMapperDropsItsFirstBatchOnce)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(scene.Pose(0), cam);
  vtkNew<vtkXMPVOVisibilitySort> exact;
  exact->SetInput(scene.Grid);
  exact->SetCamera(cam);
  const std::vector<vtkIdType> order = Drain(exact);
  ASSERT_EQ(order.size(), static_cast<size_t>(scene.Grid->GetNumberOfCells()));

  vtkNew<FixedOrderSort> all;
  all->Order = order;
  MapperFrames full;
  RenderTwoFrames(scene, all, 128, full);
  vtkNew<FixedOrderSort> rest;
  rest->Order.assign(order.begin() + 1000, order.end());
  MapperFrames without;
  RenderTwoFrames(scene, rest, 128, without);
  const size_t lost = DifferingPixels(full.First, full.Second).size();
  const size_t unlike = DifferingPixels(full.First, without.Second).size();
  std::cout << "frame 1 vs frame 2: " << lost << " pixels differ; frame 1 vs frame 2 without "
            << "the first 1000 cells: " << unlike << "\n";
  EXPECT_GT(lost, 200u) << "the first batch of the first frame was drawn after all";
  EXPECT_LE(unlike, 2u) << "frame 1 is not frame 2 less the first batch";

  vtkNew<vtkCellCenterDepthSort> center;
  MapperFrames vtk;
  RenderTwoFrames(scene, center, 128, vtk);
  const size_t centerLost = DifferingPixels(vtk.First, vtk.Second).size();
  std::cout << "vtkCellCenterDepthSort, frame 1 vs frame 2: " << centerLost << " pixels differ\n";
  EXPECT_GT(centerLost, 0u);
}

// Our sorts start each traversal with one-cell batches, so that a new VTK mapper's first frame
// misses at most the farthest tet: frame 1 may differ from frame 2 only where that tet is.
TEST(VisibilitySort, VTKMapperFirstFrameMissesAtMostOneTet)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  const int size = 128;
  for (int which = 0; which < 2; ++which)
  {
    vtkSmartPointer<vtkMPVOVisibilitySort> sort = which == 0
      ? vtkSmartPointer<vtkMPVOVisibilitySort>::New()
      : vtkSmartPointer<vtkMPVOVisibilitySort>(vtkSmartPointer<vtkXMPVOVisibilitySort>::New());
    MapperFrames f;
    RenderTwoFrames(scene, sort, size, f);
    // The first batch, as the mapper got it (the order does not change between the frames).
    sort->SetDirectionToBackToFront();
    sort->InitTraversal();
    vtkIdTypeArray* first = sort->GetNextCells();
    ASSERT_NE(first, nullptr);
    EXPECT_EQ(first->GetNumberOfTuples(), 1);
    const vtkIdType cell = first->GetValue(0);
    vtkIdTypeArray* second = sort->GetNextCells();
    ASSERT_NE(second, nullptr);
    EXPECT_EQ(second->GetNumberOfTuples(), 1000) << "the first tet is in the view";
    // Its screen box, one pixel wider.
    double lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
    vtkNew<vtkIdList> ids;
    scene.Grid->GetCellPoints(cell, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double x[3];
      scene.Grid->GetPoint(ids->GetId(k), x);
      f.Renderer->SetWorldPoint(x[0], x[1], x[2], 1.0);
      f.Renderer->WorldToDisplay();
      double d[3];
      f.Renderer->GetDisplayPoint(d);
      for (int i = 0; i < 2; ++i)
      {
        lo[i] = std::min(lo[i], d[i] - 1.0);
        hi[i] = std::max(hi[i], d[i] + 1.0);
      }
    }
    const std::vector<int> diff = DifferingPixels(f.First, f.Second);
    int outside = 0;
    for (int p : diff)
    {
      const double x = p % size + 0.5, y = p / size + 0.5;
      outside += (x < lo[0] || x > hi[0] || y < lo[1] || y > hi[1]) ? 1 : 0;
    }
    std::cout << sort->GetClassName() << ": frame 1 vs frame 2: " << diff.size()
              << " pixels differ, " << outside << " outside the first tet's box\n";
    EXPECT_EQ(outside, 0) << sort->GetClassName() << ": the first frame misses more than one tet";
  }
}

// The figure the artifact showed in: tetra-bench's first image (view 0 is the first frame of
// a new mapper) of VTK's mapper with our sort against the exact reference. With the first
// 1000 tets missing its rmse was above that of VTK's own sort (0.0164 against 0.0132 at
// 256x256); now at most equal (VTK's sort misses its farthest 1000 tets in that image).
TEST(VisibilitySort, VTKMapperWithOurSortIsNoWorseThanWithVTKSort)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(tv::BuildSceneMesh(scene, mesh, error)) << error;
  tv::BenchOptions o;
  o.Width = o.Height = 128;
  o.Frames = 1;
  o.Progress = false;
  o.AccuracyOnly = true;
  double rmse[2][2];
  const char* methods[2] = { "vtk-projected-tetra", "vtk-projected-tetra-mpvo" };
  for (int m = 0; m < 2; ++m)
  {
    const nlohmann::json r = tv::RunMethodOnScene(scene, mesh, methods[m], o);
    ASSERT_EQ(r.value("status", ""), "ok") << methods[m] << ": " << r.dump();
    for (int v = 0; v < 2; ++v)
    {
      rmse[m][v] = r["views"][v]["rmse"].get<double>();
    }
    std::printf("grid16 128x128 %s: rmse view 0 (first frame) %.5f, view 1 %.5f\n", methods[m],
      rmse[m][0], rmse[m][1]);
  }
  EXPECT_LE(rmse[1][0], rmse[0][0]) << "first frame: our sort worse than vtkCellCenterDepthSort";
  EXPECT_LE(rmse[1][1], rmse[0][1] + 1e-4) << "view 1: our sort worse than vtkCellCenterDepthSort";
}
