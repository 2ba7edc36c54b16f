// SPDX-License-Identifier: BSD-3-Clause
// Helpers of the GPU mappers' image tests: a window around a mapper, the mapper's float
// capture, the reference image of the same camera, and a one-line report.
#ifndef tvGPUTestUtils_h
#define tvGPUTestUtils_h

#include "tvScenes.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraGPUVolumeMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkAbstractMapper.h"
#include "vtkCamera.h"
#include "vtkExtractCells.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkLightCollection.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

namespace tvtest
{
/// Image size of the GPU image tests.
constexpr int Size = 128;

/// The GPU methods of the TEST_P suites that run each case for all of them.
namespace gpu
{
enum Method
{
  CellProjection = 0,
  RayCastBVH = 1, // re-entry in the walk, from the boundary faces' BVH
  RayCastPeel = 2 // the entry pass and one peel pass per layer
};

inline const char* MethodName(int m)
{
  return m == CellProjection ? "CellProjection" : (m == RayCastBVH ? "RayCastBVH" : "RayCastPeel");
}

/// A new mapper of `method` (defaults otherwise).
inline vtkSmartPointer<vtkTetraGPUVolumeMapper> MakeMapper(int method)
{
  if (method == CellProjection)
  {
    return vtkSmartPointer<vtkOpenGLCellProjectionMapper>::New();
  }
  auto rc = vtkSmartPointer<vtkOpenGLTetraRayCastMapper>::New();
  rc->SetBVHReentry(method == RayCastBVH);
  return rc;
}
} // namespace gpu

// One window, renderer and volume around a mapper; renders a pose and returns the float image.
struct Viewer
{
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  Viewer(vtkAbstractVolumeMapper* mapper, vtkVolumeProperty* property, int w = Size, int h = Size)
  {
    this->Window->SetOffScreenRendering(1);
    this->Window->SetSize(w, h);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(0, 0, 0);
    this->Volume->SetMapper(mapper);
    this->Volume->SetProperty(property);
    this->Renderer->AddVolume(this->Volume);
  }
  void Render(const tv::CameraPose& pose)
  {
    tv::ApplyPose(pose, this->Renderer->GetActiveCamera());
    this->Window->Render();
  }
  /// The window's 8-bit RGB (the volume over black: its premultiplied colour), as RGBA floats
  /// with alpha copied from the reference so that only colour is compared.
  std::vector<float> WindowImage(const std::vector<float>& ref)
  {
    vtkNew<vtkFloatArray> px;
    this->Window->GetRGBAPixelData(
      0, 0, this->Window->GetSize()[0] - 1, this->Window->GetSize()[1] - 1, 0, px);
    const int n = this->Window->GetSize()[0] * this->Window->GetSize()[1];
    std::vector<float> out(4 * n);
    for (int i = 0; i < n; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        out[4 * i + c] = px->GetValue(4 * i + c);
      }
      out[4 * i + 3] = ref[4 * i + 3];
    }
    return out;
  }
};

/// The mapper's last float capture (any mapper with GetLastFloatImage: the GPU mappers and
/// vtkTetraVolumeMapper; a pointer, vtkNew or vtkSmartPointer).
template <class MapperPointer>
std::vector<float> Capture(const MapperPointer& m)
{
  vtkNew<vtkFloatArray> a;
  int size[2];
  if (!m->GetLastFloatImage(a, size))
  {
    return {};
  }
  return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
}

/// The exact image (premultiplied RGBA float); with `isoSurfaceMode` (vtkTetraReferenceRenderer::
/// IsoSurfaceModes) the property's isosurfaces, and with `depth` the window depth of the first
/// opaque surface per pixel (1 where none); with the property's Shade the volume is lit with
/// `lights` (null: the default headlight) unless `shadeVolume` is false.
inline std::vector<float> Reference(vtkUnstructuredGrid* grid, const std::string& array, bool cells,
  vtkVolumeProperty* property, vtkCamera* camera, int w = Size, int h = Size,
  int isoSurfaceMode = 0, std::vector<float>* depth = nullptr, bool shadeVolume = true,
  vtkLightCollection* lights = nullptr)
{
  vtkNew<vtkTetraMesh> mesh;
  mesh->SetScalarMode(
    cells ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName(array.c_str());
  EXPECT_TRUE(mesh->Build(grid));
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(property);
  ref->SetCamera(camera);
  ref->SetSize(w, h);
  ref->SetIsoSurfaceMode(isoSurfaceMode);
  ref->SetShadeVolume(shadeVolume);
  ref->SetLights(lights);
  EXPECT_TRUE(ref->Render());
  EXPECT_EQ(ref->GetBrokenWalks(), 0);
  auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
  if (depth)
  {
    auto* z = vtkFloatArray::SafeDownCast(ref->GetDepthOutput()->GetPointData()->GetScalars());
    depth->assign(z->GetPointer(0), z->GetPointer(0) + z->GetNumberOfTuples());
  }
  return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
}

/// The grid's cells in two blocks, x < 0.5 and x >= 0.5 by cell centre, each with its own
/// copy of the points (so that their interface is a crack of coincident boundary faces).
inline std::vector<vtkSmartPointer<vtkUnstructuredGrid>> SplitAtHalfX(vtkUnstructuredGrid* grid)
{
  vtkNew<vtkIdList> left, right, pts;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCellPoints(c, pts);
    double x = 0.0;
    for (vtkIdType k = 0; k < pts->GetNumberOfIds(); ++k)
    {
      x += grid->GetPoint(pts->GetId(k))[0] / pts->GetNumberOfIds();
    }
    (x < 0.5 ? left : right)->InsertNextId(c);
  }
  std::vector<vtkSmartPointer<vtkUnstructuredGrid>> blocks;
  for (vtkIdList* ids : { left.Get(), right.Get() })
  {
    vtkNew<vtkExtractCells> ex;
    ex->SetInputData(grid);
    ex->SetCellList(ids);
    ex->Update();
    auto block = vtkSmartPointer<vtkUnstructuredGrid>::New();
    block->ShallowCopy(ex->GetOutput());
    blocks.push_back(block);
  }
  return blocks;
}

inline void Print(const char* what, const vtkTetraImageMetrics::Result& r)
{
  std::cout << what << ": rmse " << r.RMSE << " max_abs " << r.MaxAbs << " bad_pixels "
            << r.BadPixels << " nan_pixels " << r.NaNPixels << std::endl;
}

} // namespace tvtest

#endif
