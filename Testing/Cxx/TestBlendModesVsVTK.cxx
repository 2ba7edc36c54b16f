// SPDX-License-Identifier: BSD-3-Clause
// Blend modes against VTK itself: a regular grid rendered as vtkImageData by
// vtkGPUVolumeRayCastMapper (linear interpolation, a fine fixed sample distance) and as its
// tets (vtkStructuredToTetrahedra) by our methods (the CPU and GPU ray casters and cell
// projection, their float images in 8 bits), with the same
// transfer functions and camera,
// for a field linear in x, y and z (so linear in every tet and VTK's trilinear interpolation is
// the same field). The windows' 8-bit colours agree within 2/255 per channel, except on pixels
// next to the silhouette (a 3 x 3 neighbourhood that straddles it), where a ray's chord is
// shorter than VTK's sample distance. Composite is not compared: its model differs from VTK's by
// design (attenuation opacity / unit distance, where VTK's opacity correction amounts to
// -ln(1 - opacity) / unit distance; docs/design.md, "Blend modes").
#include "tvBlendModes.h"
#include "tvScenes.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkOpenGLTetraRayCastMapper.h"
#include "vtkTetraCPURayCastMapper.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLGPUVolumeRayCastMapper.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace
{
constexpr int W = 96, H = 80;

vtkSmartPointer<vtkImageData> LinearGrid()
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(9, 9, 9);
  img->SetSpacing(0.125, 0.125, 0.125);
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  for (vtkIdType p = 0; p < img->GetNumberOfPoints(); ++p)
  {
    double x[3];
    img->GetPoint(p, x);
    s->InsertNextValue(static_cast<float>(0.1 + 0.3 * x[0] + 0.5 * x[1] + 0.9 * x[2]));
  }
  img->GetPointData()->SetScalars(s);
  return img;
}

vtkSmartPointer<vtkVolumeProperty> Property()
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.1, 0.1, 0.3, 1.0);
  ctf->AddRGBPoint(0.9, 0.9, 0.9, 0.2);
  ctf->AddRGBPoint(1.8, 1.0, 0.2, 0.1);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(0.1, 0.05);
  pwf->AddPoint(0.8, 0.5);
  pwf->AddPoint(1.8, 0.2);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(1.0);
  p->SetInterpolationTypeToLinear();
  return p;
}

void SetCamera(vtkCamera* cam)
{
  cam->SetPosition(2.3, 1.4, 2.7);
  cam->SetFocalPoint(0.5, 0.5, 0.5);
  cam->SetViewUp(0, 1, 0);
  cam->SetViewAngle(30.0);
  cam->SetClippingRange(0.5, 10.0);
}

// Render one mapper in its own window; the window's RGB (0..1).
std::vector<float> RenderWindowRGB(vtkAbstractVolumeMapper* mapper, vtkVolumeProperty* prop)
{
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(W, H);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0, 0, 0);
  win->AddRenderer(ren);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  ren->AddVolume(vol);
  SetCamera(ren->GetActiveCamera());
  win->Render();
  vtkNew<vtkFloatArray> px;
  win->GetRGBAPixelData(0, 0, W - 1, H - 1, 0, px);
  std::vector<float> rgb(3 * W * H);
  for (int i = 0; i < W * H; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      rgb[3 * i + c] = px->GetValue(4 * i + c);
    }
  }
  return rgb;
}

// 1 where the ray of the pixel meets the mesh (the reference's average mode: alpha 1 there).
std::vector<int> Footprint(vtkTetraMesh* mesh, vtkVolumeProperty* prop)
{
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(prop);
  vtkNew<vtkCamera> cam;
  SetCamera(cam);
  ref->SetCamera(cam);
  ref->SetSize(W, H);
  ref->SetBlendMode(tv::blend::Average);
  EXPECT_TRUE(ref->Render());
  auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
  std::vector<int> in(W * H);
  for (int i = 0; i < W * H; ++i)
  {
    in[i] = a->GetValue(4 * i + 3) > 0.5f ? 1 : 0;
  }
  return in;
}

// Pixels whose 3 x 3 neighbourhood lies wholly inside or wholly outside the footprint.
std::vector<int> AwayFromSilhouette(const std::vector<int>& in)
{
  std::vector<int> keep(W * H, 0);
  for (int j = 1; j + 1 < H; ++j)
  {
    for (int i = 1; i + 1 < W; ++i)
    {
      int sum = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          sum += in[(j + dj) * W + i + di];
      keep[j * W + i] = (sum == 0 || sum == 9) ? 1 : 0;
    }
  }
  return keep;
}

// Our mapper's float image of the grid's tets against VTK's window, per mode.
void CompareWithVTK(vtkTetraGPUVolumeMapper* ours, int mode)
{
  auto img = LinearGrid();
  auto prop = Property();
  vtkSmartPointer<vtkUnstructuredGrid> tets = tv::SplitToTetrahedra(img);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(tets));
  ASSERT_DOUBLE_EQ(mesh->GetScalarRange()[0], img->GetScalarRange()[0]);
  ASSERT_DOUBLE_EQ(mesh->GetScalarRange()[1], img->GetScalarRange()[1]);

  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> vtkMapper;
  vtkMapper->SetInputData(img);
  vtkMapper->SetBlendMode(mode);
  vtkMapper->AutoAdjustSampleDistancesOff();
  vtkMapper->SetSampleDistance(0.002f);
  const std::vector<float> theirs = RenderWindowRGB(vtkMapper, prop);

  ours->SetInputData(tets);
  ours->SetBlendMode(mode);
  ours->CaptureFloatImageOn();
  RenderWindowRGB(ours, prop);
  ASSERT_TRUE(ours->GetLastError().empty()) << ours->GetLastError();
  // The mapper's own image, in 8 bits as a window holds it. (The CPU ray caster's display
  // through VTK's vtkRayCastImageDisplayHelper resamples the texture; that step is not the
  // blend's.)
  vtkNew<vtkFloatArray> cap;
  int size[2];
  ASSERT_TRUE(ours->GetLastFloatImage(cap, size));
  ASSERT_EQ(size[0], W);
  ASSERT_EQ(size[1], H);
  std::vector<float> mine(3 * W * H);
  for (int p = 0; p < W * H; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      const float v = std::min(std::max(cap->GetValue(4 * p + c), 0.0f), 1.0f);
      mine[3 * p + c] = std::floor(v * 255.0f + 0.5f) / 255.0f;
    }
  }

  const std::vector<int> in = Footprint(mesh, prop);
  const std::vector<int> keep = AwayFromSilhouette(in);
  double maxAbs = 0.0, lit = 0.0;
  int compared = 0, inside = 0;
  for (int p = 0; p < W * H; ++p)
  {
    if (!keep[p])
      continue;
    ++compared;
    inside += in[p];
    for (int c = 0; c < 3; ++c)
    {
      maxAbs =
        std::max(maxAbs, static_cast<double>(std::fabs(mine[3 * p + c] - theirs[3 * p + c])));
      lit = std::max(lit, static_cast<double>(theirs[3 * p + c]));
    }
  }
  std::cout << ours->GetClassName() << " " << tv::blend::ModeName(mode) << ": " << compared
            << " pixels compared (" << inside << " inside), max_abs " << maxAbs * 255.0
            << "/255, brightest " << lit * 255.0 << "/255" << std::endl;
  EXPECT_GT(inside, W * H / 5);
  EXPECT_GT(lit, 20.0 / 255.0) << "the image must show something";
  EXPECT_LE(maxAbs, 2.0 / 255.0 + 1e-6);
}

class BlendVsVTK : public ::testing::TestWithParam<int>
{
};
} // namespace

TEST_P(BlendVsVTK, CPURayCasterMatchesVTKOnImageData)
{
  vtkNew<vtkTetraCPURayCastMapper> m;
  CompareWithVTK(m, GetParam());
}

TEST_P(BlendVsVTK, GPURayCasterMatchesVTKOnImageData)
{
  vtkNew<vtkOpenGLTetraRayCastMapper> m;
  CompareWithVTK(m, GetParam());
}

TEST_P(BlendVsVTK, CellProjectionMatchesVTKOnImageData)
{
  vtkNew<vtkOpenGLCellProjectionMapper> m;
  CompareWithVTK(m, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Modes, BlendVsVTK,
  ::testing::Values(
    tv::blend::Maximum, tv::blend::Minimum, tv::blend::Average, tv::blend::Additive),
  [](const ::testing::TestParamInfo<int>& info)
  { return std::string(tv::blend::ModeName(info.param)); });
