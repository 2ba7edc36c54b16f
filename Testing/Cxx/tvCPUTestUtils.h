// SPDX-License-Identifier: BSD-3-Clause
// Helpers of the CPU ray caster's tests: render with the kernel (tvCPURayCaster.h) and with
// the reference, and compare.
#ifndef tvCPUTestUtils_h
#define tvCPUTestUtils_h

#include "tvCPURayCaster.h"
#include "tvIsoSurface.h"
#include "tvScenes.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"
#include "vtkTetraTransferFunction.h"

#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace tvtest
{
struct KernelOptions
{
  int Mode = tv::CPURayCaster::Exact;
  double Termination = 0.998;
  int Threads = 0;
  const float* Depth = nullptr;
  int BlendMode = 0; // tv::blend::Mode
  bool EmptySpaceSkipping = true;
  bool ScreenEntries = true;  // Frame::ScreenEntries
  bool RayPairs = true;       // Frame::RayPairs
  int IsoMode = tv::iso::Off; // the property's isovalues (tv::iso::Modes)
  float* SurfaceT = nullptr;  // out: the first opaque isosurface per pixel (Frame::SurfaceT)
};

// A scene of tvScenes.h, its mesh built, and a camera to pose (size: the scene's image).
struct SceneSetup
{
  tv::Scene Scene;
  vtkNew<vtkTetraMesh> Mesh;
  vtkNew<vtkCamera> Camera;
  explicit SceneSetup(const std::string& name, int size = 96)
  {
    std::string err;
    EXPECT_TRUE(tv::MakeScene(name, this->Scene, err)) << err;
    EXPECT_TRUE(tv::BuildSceneMesh(this->Scene, this->Mesh));
    this->Scene.Width = this->Scene.Height = size;
  }
  void Pose(int k) { tv::ApplyPose(this->Scene.Pose(k), this->Camera); }
};

// The inverse of cam's composite projection for a w x h image, row-major (Frame's
// InverseComposite).
inline void InverseComposite(vtkCamera* cam, int w, int h, double m[16])
{
  vtkNew<vtkMatrix4x4> fwd, inv;
  fwd->DeepCopy(cam->GetCompositeProjectionTransformMatrix(static_cast<double>(w) / h, -1.0, 1.0));
  vtkMatrix4x4::Invert(fwd, inv);
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      m[4 * r + c] = inv->GetElement(r, c);
    }
  }
}

// Render with the kernel; false on a setup failure.
inline bool RenderKernel(tv::CPURayCaster& rc, vtkTetraMesh* mesh, vtkVolumeProperty* prop,
  vtkCamera* cam, int w, int h, std::vector<float>& out, const KernelOptions& opt = {})
{
  vtkNew<vtkTetraTransferFunction> tf;
  if (!tf->Build(prop, mesh->GetScalarRange()))
  {
    return false;
  }
  std::string err;
  if (!rc.SetMesh(mesh, err))
  {
    ADD_FAILURE() << err;
    return false;
  }
  rc.SetTransferFunction(*tf);
  tv::blend::Params blend;
  blend.Mode = opt.BlendMode;
  blend.UnitDistance = prop->GetScalarOpacityUnitDistance(0);
  blend.ScalarRange[0] = mesh->GetScalarRange()[0];
  blend.ScalarRange[1] = mesh->GetScalarRange()[1];
  rc.SetBlend(blend);
  tv::iso::Model iso;
  if (!tv::iso::FromProperty(prop, opt.IsoMode, iso, err))
  {
    ADD_FAILURE() << err;
    return false;
  }
  rc.SetIsoSurfaces(iso);
  double m[16];
  InverseComposite(cam, w, h, m);
  out.assign(static_cast<size_t>(w) * h * 4, -1.0f);
  tv::CPURayCaster::Frame f;
  f.InverseComposite = m;
  f.Width = w;
  f.Height = h;
  f.RGBA = out.data();
  f.Mode = opt.Mode;
  f.Termination = opt.Termination;
  f.Threads = opt.Threads;
  f.WindowDepth = opt.Depth;
  f.EmptySpaceSkipping = opt.EmptySpaceSkipping;
  f.RayPairs = opt.RayPairs;
  f.ScreenEntries = opt.ScreenEntries;
  f.SurfaceT = opt.SurfaceT;
  EXPECT_EQ(rc.Render(f), 0) << "broken walks";
  return true;
}

inline bool RenderReference(vtkTetraMesh* mesh, vtkVolumeProperty* prop, vtkCamera* cam, int w,
  int h, std::vector<float>& out, int blendMode = 0, int isoMode = tv::iso::Off,
  bool shadeVolume = true)
{
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetBlendMode(blendMode);
  ref->SetShadeVolume(shadeVolume);
  ref->SetIsoSurfaceMode(isoMode);
  ref->SetMesh(mesh);
  ref->SetProperty(prop);
  ref->SetCamera(cam);
  ref->SetSize(w, h);
  if (!ref->Render())
  {
    return false;
  }
  auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
  out.assign(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
  return true;
}

inline int CountNaN(const std::vector<float>& img)
{
  int n = 0;
  for (size_t p = 0; p < img.size() / 4; ++p)
  {
    bool bad = false;
    for (int k = 0; k < 4; ++k)
    {
      bad = bad || !std::isfinite(img[4 * p + k]);
    }
    n += bad ? 1 : 0;
  }
  return n;
}

inline double MaxAbs(const std::vector<float>& a, const std::vector<float>& b)
{
  double m = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    m = std::max(m, static_cast<double>(std::fabs(a[i] - b[i])));
  }
  return m;
}

inline double Coverage(const std::vector<float>& img)
{
  size_t lit = 0;
  for (size_t p = 0; p < img.size() / 4; ++p)
  {
    lit += img[4 * p + 3] > 1e-3f ? 1 : 0;
  }
  return img.empty() ? 0.0 : static_cast<double>(lit) / (img.size() / 4);
}
} // namespace tvtest

#endif
