// SPDX-License-Identifier: BSD-3-Clause
// Volume shading (vtkVolumeProperty::ShadeOn, tvShading.h) in vtkTetraCPURayCastMapper through
// a real render window (Xvfb), against the shaded reference given the renderer's lights: the
// shaded scene variants (flat torus, smooth loxpost) with the renderer's headlight, coloured
// scene and camera lights, and a rotated volume; vtkTetraVolumeMapper takes the CPU caster for
// ShadeOn; the GPU mappers, which do not shade the volume, warn once; a positional light is
// an error.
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

TEST(ShadingCPU, VolumeMapperTakesTheCPUCasterForShading)
{
  tv::Scene s;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("torus-shade", s, error)) << error;
  vtkNew<vtkTetraVolumeMapper> m;
  m->SetInputData(s.Grid);
  tv::SelectSceneArray(s, m);
  m->SetTreatGLAsHardwareForTesting(true); // not the software-GL rule: the shading one
  tvtest::Viewer v(m, s.Property);
  v.Render(s.Pose(0));
  EXPECT_EQ(m->GetLastMethod(), vtkTetraVolumeMapper::CPURayCast);
  EXPECT_EQ(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::Shading);
  EXPECT_NE(m->GetLastFallbackReason().find("ShadeOn"), std::string::npos);
  // Shading off: the rules without it (here the first-frame timing on the GPU method).
  s.Property->ShadeOff();
  v.Render(s.Pose(0));
  EXPECT_NE(m->GetLastFallbackReasonCode(), vtkTetraVolumeMapper::Shading);
}

TEST(ShadingCPU, CellProjectionWarnsOnceThatItDoesNotShade)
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
  int count = 0;
  for (const std::string& w : errors->Warnings)
  {
    count +=
      w.find("Shading the volume (vtkVolumeProperty::ShadeOn) is unsupported") != std::string::npos;
  }
  EXPECT_EQ(count, 1) << tv::Text(errors->Warnings);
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
