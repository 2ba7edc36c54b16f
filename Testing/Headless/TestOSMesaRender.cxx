// SPDX-License-Identifier: BSD-3-Clause
/**
 * Renders scene grid16 (tv::MakeScene) with VTK's vtkProjectedTetrahedraMapper at pose 0 and
 * reads the image back as float RGBA.
 *
 * Built twice from this file:
 *  - tvRenderXReference (TV_OSMESA undefined): a normal GLX render window (Xvfb), writes the
 *    image to --out (raw: int32 width, int32 height, then width*height*4 float32, row 0 at
 *    the bottom) and a PNG beside it;
 *  - TestOSMesaRender (TV_OSMESA defined, linked with TetraVolumeOSMesa): refuses to run
 *    when DISPLAY is set (so it cannot fall back on X), renders with tvMakeOSMesaWindow,
 *    checks that GL really resolves through OSMesa (the process's glXGetProcAddressARB is
 *    the shim, glGetString is libOSMesa's), that the image is not empty, and compares it
 *    with --reference (the Xvfb image of the same run) by vtkTetraImageMetrics:
 *    max_abs <= --max-abs, rmse <= --rmse.
 * Exit status: 0 pass, 1 fail, 2 usage.
 */
#include "tvHeadlessTest.h"
#include "tvScenes.h"
#include "tvWritePNG.h"
#ifdef TV_OSMESA
#include "tvOSMesaWindow.h"

#include <dlfcn.h>

extern "C" void (*glXGetProcAddressARB(const unsigned char* name))();
#endif

#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTetraImageMetrics.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
struct Options
{
  std::string Scene = "grid16";
  int Size = 256;
  std::string Out, Reference, Png;
  double MaxAbs = 2.0 / 255.0, Rmse = 0.25 / 255.0;
};

bool Parse(int argc, char* argv[], Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (i + 1 >= argc)
    {
      return false;
    }
    const std::string v = argv[++i];
    if (a == "--scene")
      o.Scene = v;
    else if (a == "--size")
      o.Size = std::atoi(v.c_str());
    else if (a == "--out")
      o.Out = v;
    else if (a == "--reference")
      o.Reference = v;
    else if (a == "--png")
      o.Png = v;
    else if (a == "--max-abs")
      o.MaxAbs = std::atof(v.c_str());
    else if (a == "--rmse")
      o.Rmse = std::atof(v.c_str());
    else
      return false;
  }
  return o.Size > 0;
}

bool WriteRaw(const std::string& file, int w, int h, const std::vector<float>& rgba)
{
  std::ofstream f(file, std::ios::binary);
  const int32_t dims[2] = { w, h };
  f.write(reinterpret_cast<const char*>(dims), sizeof(dims));
  f.write(reinterpret_cast<const char*>(rgba.data()), rgba.size() * sizeof(float));
  return static_cast<bool>(f);
}

bool ReadRaw(const std::string& file, int& w, int& h, std::vector<float>& rgba)
{
  std::ifstream f(file, std::ios::binary);
  int32_t dims[2] = { 0, 0 };
  if (!f.read(reinterpret_cast<char*>(dims), sizeof(dims)) || dims[0] <= 0 || dims[1] <= 0)
  {
    return false;
  }
  w = dims[0];
  h = dims[1];
  rgba.resize(static_cast<size_t>(w) * h * 4);
  return static_cast<bool>(
    f.read(reinterpret_cast<char*>(rgba.data()), rgba.size() * sizeof(float)));
}

} // namespace

int main(int argc, char* argv[])
{
  Options opt;
  if (!Parse(argc, argv, opt))
  {
    std::cerr << "usage: " << argv[0]
              << " [--scene grid16] [--size 256] [--out ref.raw] [--reference ref.raw]"
                 " [--png image.png] [--max-abs A] [--rmse R]\n";
    return 2;
  }

  tv::Scene scene;
  if (!tvMakeTestScene(opt.Scene, scene))
  {
    return 1;
  }

#ifdef TV_OSMESA
  if (!tvNoDisplay())
  {
    return 1;
  }
  vtkSmartPointer<vtkRenderWindow> win = tvMakeOSMesaWindow(opt.Size, opt.Size);
  if (!win)
  {
    std::cerr << "tvMakeOSMesaWindow: " << tvOSMesaLastError() << "\n";
    return 1;
  }
  // How GL resolves in this process (what every other library sees).
  void* gpa = dlsym(RTLD_DEFAULT, "glXGetProcAddressARB");
  Dl_info where{};
  const bool glFromOSMesa = dladdr(dlsym(RTLD_DEFAULT, "glGetString"), &where) != 0 &&
    where.dli_fname && std::string(where.dli_fname).find("OSMesa") != std::string::npos;
  const bool shim = gpa == reinterpret_cast<void*>(&glXGetProcAddressARB);
  std::cout << "glXGetProcAddressARB: " << (shim ? "the shim" : "not the shim")
            << ", glGetString from " << (where.dli_fname ? where.dli_fname : "?") << "\n";
  if (!shim || !glFromOSMesa)
  {
    std::cerr << "GL does not resolve through OSMesa in this process\n";
    return 1;
  }
#else
  vtkSmartPointer<vtkRenderWindow> win = vtkSmartPointer<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetSize(opt.Size, opt.Size);
#endif
  win->SetMultiSamples(0);

  vtkNew<vtkProjectedTetrahedraMapper> mapper;
  mapper->SetInputData(scene.Grid);
  tv::SelectSceneArray(scene, mapper);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(scene.Property);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0.0, 0.0, 0.0);
  ren->SetBackgroundAlpha(0.0);
  ren->AddVolume(volume);
  win->AddRenderer(ren);
  tv::ApplyPose(scene.Pose(0), ren->GetActiveCamera());
  win->Render();

  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(win);
  std::cout << "window " << win->GetClassName() << ", GL " << (gl ? gl->ReportCapabilities() : "?")
            << "\n";

  vtkNew<vtkFloatArray> pixels;
  win->GetRGBAPixelData(0, 0, opt.Size - 1, opt.Size - 1, 0, pixels);
  const long long n = static_cast<long long>(opt.Size) * opt.Size;
  if (pixels->GetNumberOfValues() != 4 * n)
  {
    std::cerr << "read back " << pixels->GetNumberOfValues() << " values, expected " << 4 * n
              << "\n";
    return 1;
  }
  std::vector<float> rgba(pixels->GetPointer(0), pixels->GetPointer(0) + 4 * n);
  long long lit = 0;
  for (long long i = 0; i < n; ++i)
  {
    const float m = std::max({ rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2] });
    lit += m > 4.0f / 255.0f ? 1 : 0;
  }
  const double covered = static_cast<double>(lit) / n;
  std::cout << "covered " << covered << " of " << opt.Size << "x" << opt.Size << "\n";
  if (!opt.Png.empty())
  {
    tv::WritePNG(opt.Png, opt.Size, opt.Size, rgba);
  }
  if (covered < 0.05)
  {
    std::cerr << "image is (nearly) empty: " << covered << " of the pixels lit\n";
    return 1;
  }
  if (!opt.Out.empty() && !WriteRaw(opt.Out, opt.Size, opt.Size, rgba))
  {
    std::cerr << "cannot write " << opt.Out << "\n";
    return 1;
  }
  if (!opt.Reference.empty())
  {
    int rw = 0, rh = 0;
    std::vector<float> ref;
    if (!ReadRaw(opt.Reference, rw, rh, ref) || rw != opt.Size || rh != opt.Size)
    {
      std::cerr << "cannot read a " << opt.Size << "x" << opt.Size << " reference from "
                << opt.Reference << "\n";
      return 1;
    }
    const auto r = vtkTetraImageMetrics::Compare(rgba.data(), ref.data(), n);
    std::cout << "against " << opt.Reference << ": rmse " << r.RMSE << " max_abs " << r.MaxAbs
              << " bad_pixels " << r.BadPixels << " nan_pixels " << r.NaNPixels << "\n";
    if (!r.Valid || r.NaNPixels != 0 || r.MaxAbs > opt.MaxAbs || r.RMSE > opt.Rmse)
    {
      std::cerr << "differs from the reference beyond max_abs " << opt.MaxAbs << " / rmse "
                << opt.Rmse << "\n";
      return 1;
    }
  }
  return 0;
}
