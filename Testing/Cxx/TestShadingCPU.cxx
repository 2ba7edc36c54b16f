// SPDX-License-Identifier: BSD-3-Clause
// Volume shading (vtkVolumeProperty::ShadeOn, tvShading.h) in vtkTetraCPURayCastMapper through
// a real render window (Xvfb), against the shaded reference given the renderer's lights: the
// shaded scene variants (flat torus, smooth loxpost) with the renderer's headlight, coloured
// scene and camera lights, and a rotated volume; vtkTetraVolumeMapper chooses its method with
// ShadeOn as without it (every method shades; the GPU mappers' shading is TestShadingGPU's),
// and cell projection shades without a warning; a positional light is an error.
#include "tvErrorCapture.h"
#include "tvGPUTestUtils.h"
#include "tvScenes.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkTetraCPURayCastMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"
#include "vtkTetraVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTransform.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace
{
vtkSmartPointer<vtkTetraCPURayCastMapper> MakeMapper(const tv::Scene& s)
{
  auto m = vtkSmartPointer<vtkTetraCPURayCastMapper>::New();
  m->SetInputData(s.Grid);
  tv::SelectSceneArray(s, m);
  m->CaptureFloatImageOn();
  return m;
}

// The shaded reference of the scene seen by `camera` (in the mesh's frame) with `lights`.
std::vector<float> ShadedReference(
  const tv::Scene& s, vtkCamera* camera, vtkLightCollection* lights, bool shade = true)
{
  vtkNew<vtkTetraMesh> mesh;
  EXPECT_TRUE(tv::BuildSceneMesh(s, mesh));
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(s.Property);
  ref->SetCamera(camera);
  ref->SetLights(lights);
  ref->SetShadeVolume(shade);
  ref->SetSize(tvtest::Size, tvtest::Size);
  EXPECT_TRUE(ref->Render());
  auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
  return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
}

// The mapper's float image against the shaded reference (rmse <= 1/255) and against the
// unshaded one (shading must change the image by far more).
void CheckShaded(const tv::Scene& s, vtkTetraCPURayCastMapper* m, tvtest::Viewer& v,
  vtkCamera* refCamera, const std::string& what)
{
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  EXPECT_EQ(m->GetBrokenWalks(), 0);
  const std::vector<float> img = tvtest::Capture(m);
  const std::vector<float> ref = ShadedReference(s, refCamera, v.Renderer->GetLights());
  ASSERT_EQ(img.size(), ref.size());
  const int n = tvtest::Size * tvtest::Size;
  const auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), n);
  tvtest::Print((what + " shaded").c_str(), r);
  EXPECT_LE(r.RMSE, 1.0 / 255.0) << what;
  EXPECT_EQ(r.NaNPixels, 0);
  const std::vector<float> plain = ShadedReference(s, refCamera, nullptr, false);
  const auto d = vtkTetraImageMetrics::Compare(img.data(), plain.data(), n);
  EXPECT_GT(d.RMSE, 5.0 * r.RMSE) << what << ": shading changes the image";
}
}

TEST(ShadingCPU, ShadedScenesMatchTheReference)
{
  for (const char* name : { "torus-shade", "loxpost-shade" })
  {
    tv::Scene s;
    std::string error;
    ASSERT_TRUE(tv::MakeScene(name, s, error)) << error;
    ASSERT_TRUE(s.Property->GetShade());
    auto m = MakeMapper(s);
    tvtest::Viewer v(m, s.Property);
    v.Render(s.Pose(0)); // the renderer's automatic headlight
    CheckShaded(s, m, v, v.Renderer->GetActiveCamera(), name);
  }
}

TEST(ShadingCPU, ColouredDirectionalLightsAndARotatedVolume)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("torus-shade", s, error)) << error;
  s.Property->SetInterpolationTypeToLinear(); // smooth normals here
  auto m = MakeMapper(s);
  tvtest::Viewer v(m, s.Property);
  vtkNew<vtkLight> scene, camera;
  scene->SetLightTypeToSceneLight();
  scene->PositionalOff();
  scene->SetPosition(2.0, 3.0, 1.0);
  scene->SetFocalPoint(0.0, 0.0, 0.0);
  scene->SetDiffuseColor(1.0, 0.7, 0.4);
  scene->SetSpecularColor(0.6, 0.8, 1.0);
  scene->SetIntensity(0.7);
  camera->SetLightTypeToCameraLight();
  camera->PositionalOff();
  camera->SetPosition(-1.0, 0.5, 1.0); // in the camera's frame
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetIntensity(0.5);
  v.Renderer->AddLight(scene);
  v.Renderer->AddLight(camera);
  v.Render(s.Pose(1));
  CheckShaded(s, m, v, v.Renderer->GetActiveCamera(), "torus, two lights");
  // The volume rotated: the reference sees the mesh from the camera moved into its frame.
  vtkNew<vtkTransform> rot;
  rot->RotateWXYZ(35.0, 0.3, 1.0, 0.2);
  v.Volume->SetUserTransform(rot);
  v.Window->Render();
  vtkNew<vtkCamera> meshCamera;
  meshCamera->DeepCopy(v.Renderer->GetActiveCamera());
  vtkNew<vtkTransform> inverse;
  inverse->SetMatrix(rot->GetMatrix());
  inverse->Inverse();
  meshCamera->ApplyTransform(inverse);
  // The scene light's direction moves with the camera into the mesh's frame too.
  vtkNew<vtkLight> sceneInMesh;
  sceneInMesh->DeepCopy(scene);
  double p[3], f[3];
  inverse->TransformPoint(scene->GetPosition(), p);
  inverse->TransformPoint(scene->GetFocalPoint(), f);
  sceneInMesh->SetPosition(p);
  sceneInMesh->SetFocalPoint(f);
  vtkNew<vtkLightCollection> meshLights;
  meshLights->AddItem(sceneInMesh);
  meshLights->AddItem(camera);
  ASSERT_TRUE(m->GetLastError().empty()) << m->GetLastError();
  const std::vector<float> img = tvtest::Capture(m);
  const std::vector<float> ref = ShadedReference(s, meshCamera, meshLights);
  const auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), tvtest::Size * tvtest::Size);
  tvtest::Print("torus, rotated volume", r);
  EXPECT_LE(r.RMSE, 1.0 / 255.0);
}

TEST(ShadingCPU, VolumeMapperChoosesAsWithoutShading)
{
  int method[2], code[2];
  for (int shade = 0; shade < 2; ++shade)
  {
    tv::Scene s;
    std::string error;
    ASSERT_TRUE(tv::MakeScene("torus-shade", s, error)) << error;
    s.Property->SetShade(shade);
    vtkNew<vtkTetraVolumeMapper> m;
    m->SetInputData(s.Grid);
    tv::SelectSceneArray(s, m);
    m->SetTreatGLAsHardwareForTesting(true); // not the software-GL rule: the rules of a GPU
    tvtest::Viewer v(m, s.Property);
    v.Render(s.Pose(0));
    method[shade] = m->GetLastMethod();
    code[shade] = m->GetLastFallbackReasonCode();
    EXPECT_NE(code[shade], vtkTetraVolumeMapper::Shading);
  }
  // Here the first frame of the mesh times the GPU method, shaded or not.
  EXPECT_EQ(method[1], method[0]);
  EXPECT_EQ(code[1], code[0]);
}

TEST(ShadingCPU, CellProjectionShadesWithoutAWarning)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("torus-shade", s, error)) << error;
  vtkNew<vtkOpenGLCellProjectionMapper> m;
  m->SetInputData(s.Grid);
  tv::SelectSceneArray(s, m);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(m);
  tvtest::Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  v.Render(s.Pose(1));
  EXPECT_TRUE(m->SupportsShading());
  EXPECT_TRUE(errors->Warnings.empty()) << tv::Text(errors->Warnings);
  EXPECT_TRUE(m->GetLastError().empty()) << m->GetLastError();
}

TEST(ShadingCPU, PositionalLightIsAnError)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("torus-shade", s, error)) << error;
  auto m = MakeMapper(s);
  vtkNew<tv::ErrorCapture> errors;
  errors->Watch(m);
  tvtest::Viewer v(m, s.Property);
  vtkNew<vtkLight> light;
  light->PositionalOn();
  v.Renderer->AddLight(light);
  v.Render(s.Pose(0));
  EXPECT_NE(m->GetLastError().find("positional lights are unsupported"), std::string::npos)
    << m->GetLastError();
}
