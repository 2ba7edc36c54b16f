// SPDX-License-Identifier: BSD-3-Clause
/**
 * Renders a scene (default grid16, pose 0) in a tvMakeEGLWindow window with no X server and
 * compares it with the exact CPU reference (vtkTetraReferenceRenderer):
 *  - refuses to run when DISPLAY is set (so it cannot fall back on X);
 *  - prints how the context was made (tvEGLDescription), GL_RENDERER and GL_VERSION, and
 *    checks that GL resolves through EGL (the process's glXGetProcAddressARB is the shim, an
 *    EGL context is current while VTK renders);
 *  - vtkTetraVolumeMapper (Auto: ray casting, Exact integration): its float image within
 *    rmse 2e-5 of the reference, as TestTetraVolumeMapper's bound under X;
 *  - vtkOpenGLCellProjectionMapper (Exact): within rmse 1.3e-5, as TestCellProjectionMapper's
 *    grid16 bound under X;
 *  - the window's own 8-bit pixels (VTK's framebuffer read back) within rmse 1/255 of the
 *    reference's colour, and not empty.
 * --png PREFIX writes PREFIX-<mapper>.png. Exit status: 0 pass, 1 fail, 2 usage.
 */
#include "tvEGLWindow.h"
#include "tvHeadlessTest.h"
#include "tvScenes.h"
#include "tvWritePNG.h"

#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLCellProjectionMapper.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTetraGPUVolumeMapper.h"
#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"
#include "vtkTetraVolumeMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <EGL/egl.h>
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

extern "C" void (*glXGetProcAddressARB(const unsigned char* name))();

namespace
{
using Image = std::vector<float>;

struct Options
{
  std::string Scene = "grid16";
  int Size = 128;
  std::string Png;
};

bool Parse(int argc, char* argv[], Options& o)
{
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--scene")
      o.Scene = v;
    else if (a == "--size")
      o.Size = std::atoi(v.c_str());
    else if (a == "--png")
      o.Png = v;
    else
      return false;
  }
  return argc % 2 == 1 && o.Size >= 8;
}

Image Reference(const tv::Scene& s, vtkCamera* camera, int size)
{
  vtkNew<vtkTetraMesh> mesh;
  if (!tv::BuildSceneMesh(s, mesh))
  {
    return {};
  }
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(mesh);
  ref->SetProperty(s.Property);
  ref->SetCamera(camera);
  ref->SetSize(size, size);
  if (!ref->Render())
  {
    return {};
  }
  auto* a = vtkFloatArray::SafeDownCast(ref->GetOutput()->GetPointData()->GetScalars());
  return Image(a->GetPointer(0), a->GetPointer(0) + 4 * size * size);
}

template <class Mapper>
Image Capture(Mapper* m)
{
  vtkNew<vtkFloatArray> a;
  int size[2] = { 0, 0 };
  if (!m->GetLastFloatImage(a, size))
  {
    return {};
  }
  return Image(a->GetPointer(0), a->GetPointer(0) + 4 * size[0] * size[1]);
}

/// The window's 8-bit colour as floats, alpha taken from `ref` so only colour is compared.
Image WindowImage(vtkRenderWindow* win, int size, const Image& ref)
{
  vtkNew<vtkFloatArray> px;
  win->GetRGBAPixelData(0, 0, size - 1, size - 1, 0, px);
  Image out(4 * static_cast<size_t>(size) * size, 0.0f);
  if (px->GetNumberOfValues() != static_cast<vtkIdType>(out.size()))
  {
    return {};
  }
  for (size_t i = 0; i < out.size(); ++i)
  {
    out[i] = (i % 4 == 3) ? ref[i] : px->GetValue(i);
  }
  return out;
}

double Coverage(const Image& img)
{
  size_t lit = 0;
  for (size_t i = 0; i + 3 < img.size(); i += 4)
  {
    lit += std::max({ img[i], img[i + 1], img[i + 2] }) > 4.0f / 255.0f;
  }
  return img.empty() ? 0.0 : static_cast<double>(lit) / (img.size() / 4);
}

/// Compares `img` with `ref` and prints the figures; false beyond `rmseBound` or on NaN.
bool Check(const std::string& what, const Image& img, const Image& ref, double rmseBound)
{
  if (img.size() != ref.size() || img.empty())
  {
    std::cerr << what << ": image of " << img.size() / 4 << " pixels, the reference has "
              << ref.size() / 4 << "\n";
    return false;
  }
  const auto r = vtkTetraImageMetrics::Compare(img.data(), ref.data(), img.size() / 4);
  std::cout << what << ": rmse " << r.RMSE << " max_abs " << r.MaxAbs << " bad_pixels "
            << r.BadPixels << " nan_pixels " << r.NaNPixels << " (bound rmse " << rmseBound
            << ")\n";
  if (!r.Valid || r.NaNPixels != 0 || !(r.RMSE <= rmseBound))
  {
    std::cerr << what << ": differs from the reference beyond rmse " << rmseBound << "\n";
    return false;
  }
  return true;
}
} // namespace

int main(int argc, char* argv[])
{
  Options opt;
  if (!Parse(argc, argv, opt))
  {
    std::cerr << "usage: " << argv[0] << " [--scene grid16] [--size 128] [--png PREFIX]\n";
    return 2;
  }
  tv::Scene scene;
  if (!tvNoDisplay() || !tvMakeTestScene(opt.Scene, scene))
  {
    return 1;
  }

  vtkSmartPointer<vtkRenderWindow> win = tvMakeEGLWindow(opt.Size, opt.Size);
  if (!win)
  {
    std::cerr << "tvMakeEGLWindow: " << tvEGLLastError() << "\n";
    return 1;
  }
  win->SetMultiSamples(0);
  win->MakeCurrent();
  std::cout << "context: " << tvEGLDescription(win) << "\n"
            << "GL_RENDERER: " << reinterpret_cast<const char*>(glGetString(GL_RENDERER)) << "\n"
            << "GL_VERSION: " << reinterpret_cast<const char*>(glGetString(GL_VERSION)) << "\n";
  const bool shim =
    dlsym(RTLD_DEFAULT, "glXGetProcAddressARB") == reinterpret_cast<void*>(&glXGetProcAddressARB);
  if (!shim || eglGetCurrentContext() == EGL_NO_CONTEXT)
  {
    std::cerr << "GL does not resolve through EGL in this process (glXGetProcAddressARB "
              << (shim ? "is" : "is not") << " the shim)\n";
    return 1;
  }

  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0.0, 0.0, 0.0);
  win->AddRenderer(ren);
  vtkNew<vtkVolume> volume;
  volume->SetProperty(scene.Property);
  ren->AddVolume(volume);
  tv::ApplyPose(scene.Pose(0), ren->GetActiveCamera());
  const Image ref = Reference(scene, ren->GetActiveCamera(), opt.Size);
  if (Coverage(ref) < 0.05)
  {
    std::cerr << "the reference image of " << opt.Scene << " is (nearly) empty\n";
    return 1;
  }
  const int scalarMode =
    scene.CellScalars ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA;
  bool ok = true;

  // vtkTetraVolumeMapper, Auto: ray casting with Exact integration on a GL that has it (the
  // GPU methods kept on a software GL: this tests the EGL context's GPU path).
  vtkNew<vtkTetraVolumeMapper> auto_;
  auto_->AllowSoftwareGLOn();
  auto_->SetInputData(scene.Grid);
  auto_->SetScalarMode(scalarMode);
  auto_->SelectScalarArray(scene.Array.c_str());
  auto_->CaptureFloatImageOn();
  volume->SetMapper(auto_);
  win->Render();
  std::cout
    << "vtkTetraVolumeMapper: "
    << (auto_->GetLastMethod() == vtkTetraVolumeMapper::RayCast ? "ray casting" : "cell projection")
    << (auto_->GetLastFallbackReason().empty() ? "" : " (" + auto_->GetLastFallbackReason() + ")")
    << "\n";
  if (auto_->GetLastMethod() != vtkTetraVolumeMapper::RayCast)
  {
    std::cerr << "vtkTetraVolumeMapper fell back to cell projection on this GL\n";
    ok = false;
  }
  const Image autoImg = Capture(auto_.GetPointer());
  ok = Check("vtkTetraVolumeMapper float image", autoImg, ref, 2e-5) && ok;
  const Image autoWin = WindowImage(win, opt.Size, ref);
  std::cout << "window covered " << Coverage(autoWin) << " of " << opt.Size << "x" << opt.Size
            << "\n";
  ok = Check("vtkTetraVolumeMapper window (8-bit)", autoWin, ref, 1.0 / 255.0) && ok;
  if (Coverage(autoWin) < 0.05)
  {
    std::cerr << "the window image is (nearly) empty\n";
    ok = false;
  }

  // vtkOpenGLCellProjectionMapper, Exact.
  vtkNew<vtkOpenGLCellProjectionMapper> cp;
  cp->SetInputData(scene.Grid);
  cp->SetScalarMode(scalarMode);
  cp->SelectScalarArray(scene.Array.c_str());
  cp->SetIntegrationMode(vtkTetraGPUVolumeMapper::Exact);
  cp->CaptureFloatImageOn();
  volume->SetMapper(cp);
  win->Render();
  if (!cp->GetLastError().empty())
  {
    std::cerr << "vtkOpenGLCellProjectionMapper: " << cp->GetLastError() << "\n";
    ok = false;
  }
  const Image cpImg = Capture(cp.GetPointer());
  ok = Check("vtkOpenGLCellProjectionMapper Exact float image", cpImg, ref, 1.3e-5) && ok;
  const Image cpWin = WindowImage(win, opt.Size, ref);
  ok = Check("vtkOpenGLCellProjectionMapper window (8-bit)", cpWin, ref, 1.0 / 255.0) && ok;

  if (!opt.Png.empty())
  {
    tv::WritePNG(opt.Png + "-vtkTetraVolumeMapper.png", opt.Size, opt.Size, autoWin);
    tv::WritePNG(opt.Png + "-vtkOpenGLCellProjectionMapper.png", opt.Size, opt.Size, cpWin);
    tv::WritePNG(opt.Png + "-reference.png", opt.Size, opt.Size, ref);
  }
  std::cout << (ok ? "passed" : "FAILED") << "\n";
  return ok ? 0 : 1;
}
