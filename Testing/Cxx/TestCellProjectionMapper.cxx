// SPDX-License-Identifier: BSD-3-Clause
// vtkOpenGLCellProjectionMapper against the exact reference (vtkTetraReferenceRenderer) and
// VTK's vtkProjectedTetrahedraMapper, on grid16, bluntfin, torus and a camera inside the mesh.
#include "tvScenes.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVariant.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <vector>

namespace
{
constexpr int W = 128;
constexpr int H = 128;

using Image = std::vector<float>;

/// The named scene, built once per process (test speed); nullptr with `error` when it cannot be.
const tv::Scene* FindScene(const std::string& name, std::string& error)
{
  static std::map<std::string, tv::Scene> scenes;
  static std::map<std::string, std::string> errors;
  auto it = scenes.find(name);
  if (it == scenes.end())
  {
    if (errors.count(name))
    {
      error = errors[name];
      return nullptr;
    }
    tv::Scene s;
    if (!tv::MakeScene(name, s, error))
    {
      errors[name] = error;
      return nullptr;
    }
    it = scenes.emplace(name, s).first;
  }
  return &it->second;
}

const tv::Scene& GetScene(const std::string& name)
{
  std::string error;
  const tv::Scene* s = FindScene(name, error);
  if (!s)
  {
    ADD_FAILURE() << error;
    static tv::Scene empty;
    return empty;
  }
  return *s;
}

/// grid16 with a slot cut out of it (x in [0.3, 0.7], y > 0.35): rays leave and re-enter.
tv::Scene NotchedGrid()
{
  tv::Scene s = GetScene("grid16");
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(s.Grid->GetPoints());
  g->GetPointData()->ShallowCopy(s.Grid->GetPointData());
  g->Allocate(s.Grid->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < s.Grid->GetNumberOfCells(); ++c)
  {
    s.Grid->GetCellPoints(c, ids);
    double centre[3] = { 0, 0, 0 };
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double x[3];
      s.Grid->GetPoint(ids->GetId(k), x);
      for (int a = 0; a < 3; ++a)
      {
        centre[a] += x[a] / ids->GetNumberOfIds();
      }
    }
    if (centre[0] > 0.3 && centre[0] < 0.7 && centre[1] > 0.35)
    {
      continue;
    }
    g->InsertNextCell(s.Grid->GetCellType(c), ids);
  }
  s.Grid = g;
  s.Name = "notched";
  return s;
}

void SelectArray(vtkUnstructuredGridVolumeMapper* m, const tv::Scene& s)
{
  tv::SelectSceneArray(s, m);
}

/// A window with one renderer and the scene's volume under mapper `m`.
struct Viewer
{
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;

  Viewer(const tv::Scene& s, vtkAbstractVolumeMapper* m, int w = W, int h = H, int samples = 0)
  {
    this->Window->SetSize(w, h);
    this->Window->SetOffScreenRendering(1);
    this->Window->SetMultiSamples(samples);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(0, 0, 0);
    this->Volume->SetMapper(m);
    this->Volume->SetProperty(s.Property);
    this->Renderer->AddVolume(this->Volume);
  }
  void Pose(const tv::Scene& s, int k)
  {
    tv::ApplyPose(s.Pose(k), this->Renderer->GetActiveCamera());
  }
};

Image Capture(vtkOpenGLCellProjectionMapper* m)
{
  vtkNew<vtkFloatArray> a;
  int size[2] = { 0, 0 };
  Image img;
  if (m->GetLastFloatImage(a, size))
  {
    img.assign(a->GetPointer(0), a->GetPointer(0) + 4 * size[0] * size[1]);
  }
  return img;
}

Image Reference(const tv::Scene& s, int pose, int w = W, int h = H)
{
  vtkNew<vtkTetraMesh> mesh;
  EXPECT_TRUE(tv::BuildSceneMesh(s, mesh));
  vtkNew<vtkCamera> cam;
  tv::ApplyPose(s.Pose(pose), cam);
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(s.Property);
  ref->SetCamera(cam);
  ref->SetSize(w, h);
  ref->SetBlendMode(s.BlendMode);
  ref->SetClippingPlanes(tv::MakeClipPlanes(s));
  EXPECT_TRUE(ref->Render());
  auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
  return Image(a->GetPointer(0), a->GetPointer(0) + 4 * w * h);
}

vtkTetraImageMetrics::Result Compare(const Image& test, const Image& ref)
{
  EXPECT_EQ(test.size(), ref.size());
  if (test.size() != ref.size() || test.empty())
  {
    return {};
  }
  return vtkTetraImageMetrics::Compare(
    test.data(), ref.data(), static_cast<long long>(test.size() / 4));
}

double Coverage(const Image& img)
{
  size_t n = 0;
  for (size_t i = 3; i < img.size(); i += 4)
  {
    n += img[i] > 1e-3f;
  }
  return img.empty() ? 0.0 : static_cast<double>(n) / (img.size() / 4);
}

void Print(const std::string& what, const vtkTetraImageMetrics::Result& r)
{
  std::cout << what << ": rmse " << r.RMSE << " max_abs " << r.MaxAbs << " bad_pixels "
            << r.BadPixels << " nan_pixels " << r.NaNPixels << "\n";
}

/// A cell projection mapper on the scene's array in its own window, capturing its float image.
struct CellProjectionView
{
  vtkNew<vtkOpenGLCellProjectionMapper> Mapper;
  Viewer View;

  explicit CellProjectionView(const tv::Scene& s, int samples = 0)
    : View(s, Mapper, W, H, samples)
  {
    this->Mapper->SetInputData(s.Grid);
    SelectArray(this->Mapper, s);
    this->Mapper->SetBlendMode(s.BlendMode);
    this->Mapper->SetClippingPlanes(tv::MakeClipPlanes(s));
    this->Mapper->CaptureFloatImageOn();
  }
  /// Renders pose `k` of the scene and returns the mapper's float image.
  Image Render(const tv::Scene& s, int k)
  {
    this->View.Pose(s, k);
    this->View.Window->Render();
    return Capture(this->Mapper);
  }
};

/// VTK's vtkProjectedTetrahedraMapper on pose `k` of the scene: the window's RGBA readback.
Image RenderProjectedTetra(const tv::Scene& s, int k)
{
  vtkNew<vtkProjectedTetrahedraMapper> pt;
  pt->SetInputData(s.Grid);
  SelectArray(pt, s);
  Viewer vp(s, pt);
  vp.Pose(s, k);
  vp.Window->Render();
  vtkNew<vtkFloatArray> rgba;
  vp.Window->GetRGBAPixelData(0, 0, W - 1, H - 1, 0, rgba);
  return Image(rgba->GetPointer(0), rgba->GetPointer(0) + 4 * W * H);
}

/// One scene of the per-mode comparison and its rmse bounds (Constant, PreIntegrated,
/// PartialPreIntegrated, Exact).
struct ModeCase
{
  const char* Name;
  double Bounds[4];
};

/// The scene of a case: the registry's, or the notched grid built here.
const tv::Scene* CaseScene(const ModeCase& c, std::string& error)
{
  if (std::string(c.Name) == "notched")
  {
    static const tv::Scene notched = NotchedGrid();
    return &notched;
  }
  return FindScene(c.Name, error);
}

class CellProjectionModes : public ::testing::TestWithParam<ModeCase>
{
};
}

// rmse of each mode against the reference on pose 0 of a scene.
TEST_P(CellProjectionModes, AgainstReference)
{
  const ModeCase& c = GetParam();
  std::string error;
  const tv::Scene* scene = CaseScene(c, error);
  if (!scene && std::string(c.Name).compare(0, 5, "torus") == 0)
  {
    GTEST_SKIP() << "no torus scene in this build: " << error;
  }
  ASSERT_NE(scene, nullptr) << error;
  const tv::Scene& s = *scene;
  const Image ref = Reference(s, 0);
  ASSERT_GT(Coverage(ref), 0.05) << "the reference sees the volume";
  CellProjectionView v(s);
  vtkOpenGLCellProjectionMapper* m = v.Mapper;
  v.View.Pose(s, 0);
  const int modes[4] = { vtkTetraGPUVolumeMapper::Constant, vtkTetraGPUVolumeMapper::PreIntegrated,
    vtkTetraGPUVolumeMapper::PartialPreIntegrated, vtkTetraGPUVolumeMapper::Exact };
  for (int k = 0; k < 4; ++k)
  {
    m->SetIntegrationMode(modes[k]);
    const auto t0 = std::chrono::steady_clock::now();
    v.View.Window->Render();
    const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const Image img = Capture(m);
    ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
    const auto r = Compare(img, ref);
    Print(s.Name + " " + vtkTetraGPUVolumeMapper::GetIntegrationModeAsString(modes[k]) + " (" +
        std::to_string(ms) + " ms, sort " + m->GetLastSortName() + ")",
      r);
    EXPECT_TRUE(r.Valid);
    EXPECT_EQ(r.NaNPixels, 0);
    EXPECT_LT(r.RMSE, c.Bounds[k]) << s.Name << " mode " << modes[k];
  }
}

// Bounds: twice the rmse measured on llvmpipe at 128x128 (Constant, PreIntegrated,
// PartialPreIntegrated, Exact), floor 1e-5 for the modes that are exact up to float. The
// scenes' TF spans the 5th to 95th percentile at a tenth of the radius (tvScenes.cxx), so
// the approximate modes show their error.
INSTANTIATE_TEST_SUITE_P(Scenes, CellProjectionModes,
  ::testing::Values(
    // measured 1.47e-2, 1.18e-3, 7.7e-6, 7.7e-6 (MPVO order)
    ModeCase{ "grid16", { 3e-2, 2.4e-3, 1.6e-5, 1.6e-5 } },
    // measured 1.35e-3, 6.0e-4, 8.0e-6, 8.0e-6 (XMPVO order: the fin makes it non-convex)
    ModeCase{ "bluntfin", { 2.7e-3, 1.2e-3, 1.6e-5, 1.6e-5 } },
    // measured 6.2e-3, 2.3e-4, 1.7e-5, 1.7e-5 (XMPVO order: the torus is not convex)
    ModeCase{ "torus", { 1.24e-2, 4.6e-4, 3.4e-5, 3.4e-5 } },
    // Zero-volume tets and tets thinner than float resolves (vtkTetraMesh::GetFlatTets) among
    // normal ones: skipped, their float planes are noise (before, every mode was at rmse 0.1).
    // measured 9.6e-3, 4.7e-4, 3.5e-5, 3.5e-5 (tetra-bench, 128x128, view 0)
    ModeCase{ "slivers", { 2e-2, 1e-3, 7e-5, 7e-5 } },
    // A view along the faces of a regular grid: pixel rays lie in tet faces and edges, where a
    // face's plane bounds nothing (its root is noise) and the rasterizer gives the pixel to one
    // of the tets sharing the face (before, such pixels lost or doubled their segment: Exact at
    // rmse 2.8e-3). measured 6.2e-3, 1.15e-3, 1.5e-5, 1.5e-5 (MPVO order)
    ModeCase{ "grazing", { 1.25e-2, 2.3e-3, 3e-5, 3e-5 } },
    // The scene variants in another blend mode or with clipping planes (the scene's own):
    // maximum intensity draws unsorted with the exact extremes whatever the integration mode
    // (all four alike); torus-clip is composite with two planes.
    // measured 2.24e-6 in every mode (no sort)
    ModeCase{ "bluntfin-mip", { 1e-5, 1e-5, 1e-5, 1e-5 } },
    // measured 2.32e-4 in every mode (no sort; max_abs 1.1e-2 on 0.09% of the pixels)
    ModeCase{ "loxpost-mip", { 4.6e-4, 4.6e-4, 4.6e-4, 4.6e-4 } },
    // measured 3.87e-3, 1.65e-4, 1.05e-5, 1.05e-5 (XMPVO order)
    ModeCase{ "torus-clip", { 7.8e-3, 3.3e-4, 2.1e-5, 2.1e-5 } },
    // A non-convex mesh (rays leave and re-enter) in the meantime.
    // measured 1.69e-2, 1.31e-3, 7.7e-6, 7.7e-6
    ModeCase{ "notched", { 3.4e-2, 2.6e-3, 1.6e-5, 1.6e-5 } }),
  [](const ::testing::TestParamInfo<ModeCase>& i)
  {
    std::string name = i.param.Name; // gtest names: letters, digits and '_'
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
  });

// The camera inside the mesh: tets cut by the near plane are clipped, not dropped.
TEST(CellProjection, CameraInsideLosesNoCells)
{
  const tv::Scene& s = GetScene("inside");
  const Image ref = Reference(s, 0);
  ASSERT_GT(Coverage(ref), 0.5);
  CellProjectionView v(s);
  const auto r = Compare(v.Render(s, 0), ref);
  Print("inside, cp-exact", r);
  EXPECT_EQ(r.NaNPixels, 0);
  EXPECT_LT(r.RMSE, 1e-5); // measured 3.4e-6
  // VTK's projected tetrahedra drop the tets cut by the near plane.
  Print("inside, vtk-projected-tetra (window readback)", Compare(RenderProjectedTetra(s, 0), ref));
}

// Perspective and parallel projection agree with the reference.
TEST(CellProjection, ParallelProjection)
{
  tv::Scene s = GetScene("grid16");
  s.Parallel = true;
  const Image ref = Reference(s, 1);
  CellProjectionView v(s);
  const auto r = Compare(v.Render(s, 1), ref);
  Print("grid16 parallel, cp-exact", r);
  EXPECT_LT(r.RMSE, 1e-5); // measured 7.7e-7
}

namespace
{
/// The colour of an image, alpha set to 0 (a window's alpha is not the volume's).
Image DropAlpha(Image img)
{
  for (size_t i = 3; i < img.size(); i += 4)
  {
    img[i] = 0.0f;
  }
  return img;
}

/// The window's RGB readback as an image with alpha 0.
Image WindowRGB(vtkRenderWindow* w)
{
  vtkNew<vtkFloatArray> rgba;
  w->GetRGBAPixelData(0, 0, W - 1, H - 1, 0, rgba);
  return DropAlpha(Image(rgba->GetPointer(0), rgba->GetPointer(0) + 4 * W * H));
}
}

// Where VTK's projected tetrahedra are accurate (a fine grid, a smooth TF), both agree
// within PT's own error, and ours is closer to the reference.
TEST(CellProjection, AgreesWithProjectedTetraOnASmoothScene)
{
  tv::Scene s = GetScene("grid32");
  double r[2];
  s.Grid->GetPointData()->GetArray(s.Array.c_str())->GetRange(r);
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(r[0], 0.2, 0.3, 0.8);
  ctf->AddRGBPoint(r[1], 0.9, 0.6, 0.2);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(r[0], 0.0);
  pwf->AddPoint(r[1], 0.5);
  vtkNew<vtkVolumeProperty> p;
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(s.Radius);
  s.Property = p;
  const Image refRGBA = Reference(s, 0);
  ASSERT_GT(Coverage(refRGBA), 0.2);
  const Image ref = DropAlpha(refRGBA);

  CellProjectionView v(s);
  const Image ours = DropAlpha(v.Render(s, 0));
  const Image oursWindow = WindowRGB(v.View.Window);
  const Image ptImg = DropAlpha(RenderProjectedTetra(s, 0));

  const auto ptErr = Compare(ptImg, ref);
  const auto ourErr = Compare(ours, ref);
  const auto ourWinErr = Compare(oursWindow, ref);
  const auto between = Compare(oursWindow, ptImg);
  Print("smooth grid32 (RGB), vtk-projected-tetra vs reference", ptErr);
  Print("smooth grid32 (RGB), cp-exact float vs reference", ourErr);
  Print("smooth grid32 (RGB), cp-exact window (8-bit) vs reference", ourWinErr);
  Print("smooth grid32 (RGB), cp-exact window vs vtk-projected-tetra", between);
  // Measured (128x128): PT 1.07e-3, ours (float) 5.0e-5, ours (8-bit window) 7.4e-4,
  // ours vs PT 1.16e-3 (PT's error plus the 8-bit readback's 1/510 rounding).
  EXPECT_LT(between.RMSE, 1.5 * ptErr.RMSE + 1.0 / 255.0);
  EXPECT_LT(ourErr.RMSE, ptErr.RMSE);
}

// A TF edit re-renders correctly; Exact needs no table.
TEST(CellProjection, TransferFunctionEdit)
{
  tv::Scene s = GetScene("grid16");
  vtkNew<vtkVolumeProperty> p;
  p->DeepCopy(s.Property);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->DeepCopy(s.Property->GetScalarOpacity());
  p->SetScalarOpacity(pwf);
  s.Property = p;
  CellProjectionView cp(s);
  vtkOpenGLCellProjectionMapper* m = cp.Mapper;
  Viewer& v = cp.View;
  m->SetIntegrationMode(vtkTetraGPUVolumeMapper::Exact);
  const Image before = cp.Render(s, 0);
  double range[2];
  pwf->GetRange(range);
  pwf->AddPoint(range[0] + 0.25 * (range[1] - range[0]), 0.8);
  v.Window->Render();
  EXPECT_FALSE(m->GetLastTableRebuilt());
  const Image after = Capture(m);
  const auto r = Compare(after, Reference(s, 0));
  Print("after a TF edit, cp-exact", r);
  EXPECT_LT(r.RMSE, 5e-5);
  EXPECT_GT(Compare(after, before).RMSE, 1e-3); // the edit shows
  // PreIntegrated rebuilds its table once per TF, not per frame.
  m->SetIntegrationMode(vtkTetraGPUVolumeMapper::PreIntegrated);
  v.Window->Render();
  EXPECT_TRUE(m->GetLastTableRebuilt());
  v.Window->Render();
  EXPECT_FALSE(m->GetLastTableRebuilt());
  pwf->AddPoint(range[0] + 0.3 * (range[1] - range[0]), 0.1);
  v.Window->Render();
  EXPECT_TRUE(m->GetLastTableRebuilt());
  std::cout << "pre-integration table rebuild: " << m->GetLastTableBuildSeconds() << " s\n";
}

namespace
{
void CheckOpaqueClipping(int samples)
{
  const tv::Scene& s = GetScene("grid16");
  CellProjectionView cp(s, samples);
  vtkOpenGLCellProjectionMapper* m = cp.Mapper;
  Viewer& v = cp.View;
  const Image without = cp.Render(s, 0);
  const double radius = 0.15;
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(s.Center);
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(64);
  vtkNew<vtkPolyDataMapper> pm;
  pm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(pm);
  v.Renderer->AddActor(actor);
  v.Window->Render();
  const Image with = Capture(m);
  ASSERT_EQ(with.size(), without.size());
  // The centre pixel's ray ends on the sphere: the reference with the far plane there.
  // (W and H are even: the view axis passes between pixels; take the 2x2 average.)
  tv::Scene clipped = s;
  tv::CameraPose pose = s.Pose(0);
  const double dist = std::sqrt(std::pow(pose.Position[0] - s.Center[0], 2) +
    std::pow(pose.Position[1] - s.Center[1], 2) + std::pow(pose.Position[2] - s.Center[2], 2));
  pose.Far = dist - radius;
  clipped.Poses = { pose };
  const Image ref = Reference(clipped, 0);
  double a = 0, aref = 0, afull = 0;
  for (int j = H / 2 - 1; j <= H / 2; ++j)
  {
    for (int i = W / 2 - 1; i <= W / 2; ++i)
    {
      const size_t k = 4 * (static_cast<size_t>(j) * W + i) + 3;
      a += with[k] / 4;
      aref += ref[k] / 4;
      afull += without[k] / 4;
    }
  }
  std::cout << samples << " samples, centre alpha: with sphere " << a << ", reference clipped "
            << aref << ", without sphere " << afull << "\n";
  EXPECT_NEAR(a, aref, 2e-3);
  EXPECT_LT(a, afull - 0.01);
  // Away from the sphere nothing changes.
  for (int k = 0; k < 4; ++k)
  {
    const size_t idx = 4 * (static_cast<size_t>(H / 8) * W + W / 8) + k;
    EXPECT_FLOAT_EQ(with[idx], without[idx]);
  }
}
}

// Opaque geometry inside the volume clips the segments behind it (a single-sample window:
// the depth is copied; a multisampled one: resolved by a depth blit).
TEST(CellProjection, OpaqueGeometryClipsTheVolume)
{
  CheckOpaqueClipping(0);
}

TEST(CellProjection, OpaqueGeometryClipsTheVolumeMultisampled)
{
  CheckOpaqueClipping(4);
}

// Tets the TF makes transparent are not drawn; all transparent draws nothing.
TEST(CellProjection, CulledTetsAreNotDrawn)
{
  tv::Scene s = GetScene("bluntfin");
  CellProjectionView cp(s);
  vtkOpenGLCellProjectionMapper* m = cp.Mapper;
  Viewer& v = cp.View;
  cp.Render(s, 0);
  const vtkIdType nt = m->GetMesh()->GetNumberOfTets();
  std::cout << "bluntfin: " << m->GetCulledTets() << " of " << nt << " tets culled; drawn "
            << m->GetLastDrawnTets() << "; GPU bytes per tet " << m->GetGPUBytesPerTet() << "\n";
  EXPECT_EQ(m->GetLastDrawnTets(), nt - m->GetCulledTets());
  EXPECT_GT(m->GetCulledTets(), 0);
  EXPECT_LE(m->GetGPUBytesPerTet(), 64.0);
  vtkNew<vtkVolumeProperty> p;
  p->DeepCopy(s.Property);
  vtkNew<vtkPiecewiseFunction> zero;
  zero->AddPoint(0.0, 0.0);
  zero->AddPoint(1.0, 0.0);
  p->SetScalarOpacity(zero);
  v.Volume->SetProperty(p);
  v.Window->Render();
  EXPECT_EQ(m->GetLastDrawnTets(), 0);
  const Image img = Capture(m);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(*std::max_element(img.begin(), img.end()), 0.0f);
}

// Categorical cell data (material ids through an indexed colour function): each cell in its
// own colour, integrated exactly as a constant.
TEST(CellProjection, CategoricalCellData)
{
  tv::Scene s = GetScene("grid16");
  vtkNew<vtkUnstructuredGrid> g;
  g->ShallowCopy(s.Grid);
  vtkNew<vtkIntArray> material;
  material->SetName("material");
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    g->GetCellPoints(c, ids);
    double xc = 0.0;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      xc += g->GetPoint(ids->GetId(k))[0] / ids->GetNumberOfIds();
    }
    material->InsertNextValue(std::min(3, static_cast<int>(4.0 * xc))); // slabs along x
  }
  g->GetCellData()->AddArray(material);
  const double colors[4][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 } };
  const double opacity[4] = { 0.2, 0.5, 0.0, 0.9 };
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->IndexedLookupOn();
  vtkNew<vtkPiecewiseFunction> pwf;
  for (int m = 0; m < 4; ++m)
  {
    ctf->AddRGBPoint(m, colors[m][0], colors[m][1], colors[m][2]);
    ctf->SetAnnotation(vtkVariant(m), "material " + std::to_string(m));
    pwf->AddPoint(m, opacity[m]);
  }
  vtkNew<vtkVolumeProperty> p;
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(1.0);
  s.Property = p;
  s.CellScalars = true;
  s.Array = "material";
  s.Grid = g;
  tv::CameraPose pose = tv::LookAt({ 0.5, 0.5, 3.0 }, { 0.5, 0.5, 0.5 }, 1.0, 5.0);
  pose.Parallel = true;
  pose.ParallelScale = 0.6;
  s.Poses = { pose };

  CellProjectionView cp(s);
  vtkOpenGLCellProjectionMapper* m = cp.Mapper;
  const Image img = cp.Render(s, 0);
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  EXPECT_TRUE(m->GetLastCategorical());
  EXPECT_EQ(m->GetLastIntegrationMode(), vtkTetraGPUVolumeMapper::Constant);
  ASSERT_EQ(img.size(), 4u * W * H);
  // A ray at x in slab k crosses the unit cube along z: length 1 in material k.
  double worst = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    const double x = (k + 0.5) / 4.0;
    const int i = static_cast<int>((x - 0.5) / 0.6 * (H / 2.0) + W / 2.0);
    const int j = H / 2 + 5;
    const double alpha = 1.0 - std::exp(-opacity[k]);
    const float* px = &img[4 * (static_cast<size_t>(j) * W + i)];
    for (int c = 0; c < 3; ++c)
    {
      worst = std::max(worst, std::fabs(px[c] - colors[k][c] * alpha));
    }
    worst = std::max(worst, std::fabs(px[3] - alpha));
  }
  std::cout << "categorical: max abs error against the closed form " << worst << "\n";
  EXPECT_LT(worst, 1e-5);
}
