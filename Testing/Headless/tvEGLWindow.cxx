// SPDX-License-Identifier: BSD-3-Clause
// EGL render window and its side of the GLX shim; see tvEGLWindow.h.
#include "tvEGLWindow.h"
#include "tvGLXShim.h"
#include "tvHeadlessWindow.h"

#include "vtkObjectFactory.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace
{
std::string LastError;

bool HasExtension(const char* list, const char* name)
{
  if (!list)
  {
    return false;
  }
  const size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + n, name))
  {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
    {
      return true;
    }
  }
  return false;
}

std::string Hex(EGLint e)
{
  char b[16];
  std::snprintf(b, sizeof(b), "0x%04x", static_cast<unsigned>(e));
  return b;
}

/// The display every window of the process uses, chosen (and initialised) once.
struct tvEGLDisplay
{
  EGLDisplay Display = EGL_NO_DISPLAY;
  std::string Description; // "device 0 (...)", "surfaceless", "default display"
  std::string Error;       // why there is none
  EGLint Major = 0, Minor = 0;
};

bool Initialize(EGLDisplay d, tvEGLDisplay& out, const std::string& what)
{
  if (d == EGL_NO_DISPLAY)
  {
    out.Error += what + ": no display; ";
    return false;
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(d, &major, &minor))
  {
    out.Error += what + ": eglInitialize failed (" + Hex(eglGetError()) + "); ";
    return false;
  }
  out.Display = d;
  out.Major = major;
  out.Minor = minor;
  out.Description = what;
  return true;
}

/// The first GPU among EGL's devices (TV_EGL_DEVICE=N: device N), then Mesa's surfaceless
/// platform, then the default display.
tvEGLDisplay ChooseDisplay()
{
  tvEGLDisplay out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
    eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto queryDevices =
    reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto queryDeviceString =
    reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));

  if (getPlatformDisplay && queryDevices && HasExtension(client, "EGL_EXT_platform_device"))
  {
    EGLint count = 0;
    std::vector<EGLDeviceEXT> devices(32);
    if (queryDevices(static_cast<EGLint>(devices.size()), devices.data(), &count) && count > 0)
    {
      devices.resize(count);
      int wanted = -1;
      if (const char* env = std::getenv("TV_EGL_DEVICE"); env && *env)
      {
        wanted = std::atoi(env);
        if (wanted < 0 || wanted >= count)
        {
          out.Error = "TV_EGL_DEVICE=" + std::string(env) + " but EGL has " +
            std::to_string(count) + " device(s)";
          return out;
        }
      }
      for (int i = 0; i < count; ++i)
      {
        if (wanted >= 0 && i != wanted)
        {
          continue;
        }
        const char* ext = queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : "";
        // Mesa lists its software rasterizer as a device too: not a GPU (unless asked for).
        if (wanted < 0 && HasExtension(ext, "EGL_MESA_device_software"))
        {
          continue;
        }
        EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (Initialize(d, out, "device " + std::to_string(i) + " (" + (ext ? ext : "") + ")"))
        {
          return out;
        }
      }
    }
  }
  if (getPlatformDisplay && HasExtension(client, "EGL_MESA_platform_surfaceless"))
  {
    if (Initialize(getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
          out, "surfaceless platform"))
    {
      return out;
    }
  }
  Initialize(eglGetDisplay(EGL_DEFAULT_DISPLAY), out, "default display");
  return out;
}

const tvEGLDisplay& SharedDisplay()
{
  static const tvEGLDisplay d = ChooseDisplay();
  return d;
}

/**
 * vtkGenericOpenGLRenderWindow on an EGL context with no window: VTK draws into its own
 * framebuffer objects, Frame blits nothing (NoBlit), pixels are read back from them.
 */
class tvEGLRenderWindow : public tvHeadlessRenderWindow
{
public:
  static tvEGLRenderWindow* New();
  vtkTypeMacro(tvEGLRenderWindow, tvHeadlessRenderWindow);

  bool CreateContext(int w, int h)
  {
    if (!tvGLXShimIsExported())
    {
      LastError = "glXGetProcAddressARB is not the GLX shim in this process: link "
                  "TetraVolumeEGL first, with its link options (--export-dynamic-symbol)";
      return false;
    }
    const tvEGLDisplay& d = SharedDisplay();
    if (d.Display == EGL_NO_DISPLAY)
    {
      LastError = "no EGL display: " + d.Error;
      return false;
    }
    this->Display = d.Display;
    if (!eglBindAPI(EGL_OPENGL_API))
    {
      LastError = "eglBindAPI(EGL_OPENGL_API) failed (" + Hex(eglGetError()) +
        "): this EGL has no desktop OpenGL";
      return false;
    }
    const char* ext = eglQueryString(this->Display, EGL_EXTENSIONS);
    const bool surfaceless = HasExtension(ext, "EGL_KHR_surfaceless_context");
    const EGLint configAttribs[] = { EGL_SURFACE_TYPE, surfaceless ? 0 : EGL_PBUFFER_BIT,
      EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE };
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(this->Display, configAttribs, &config, 1, &n) || n < 1)
    {
      LastError =
        "eglChooseConfig found no RGBA8/depth-24 desktop OpenGL config on the " + d.Description;
      return false;
    }
    const EGLint sizeNames[4] = { EGL_RED_SIZE, EGL_GREEN_SIZE, EGL_BLUE_SIZE, EGL_ALPHA_SIZE };
    for (int c = 0; c < 4; ++c)
    {
      eglGetConfigAttrib(this->Display, config, sizeNames[c], &this->ConfigBits[c]);
    }
    const int versions[][2] = { { 4, 5 }, { 4, 4 }, { 4, 3 }, { 4, 2 }, { 4, 1 }, { 4, 0 },
      { 3, 3 } };
    for (const auto& v : versions)
    {
      const EGLint contextAttribs[] = { EGL_CONTEXT_MAJOR_VERSION, v[0], EGL_CONTEXT_MINOR_VERSION,
        v[1], EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE };
      this->Context = eglCreateContext(this->Display, config, EGL_NO_CONTEXT, contextAttribs);
      if (this->Context != EGL_NO_CONTEXT)
      {
        this->Version = std::to_string(v[0]) + "." + std::to_string(v[1]);
        break;
      }
    }
    if (this->Context == EGL_NO_CONTEXT)
    {
      LastError = "eglCreateContext failed for every OpenGL core profile 4.5 ... 3.3 (" +
        Hex(eglGetError()) + ") on the " + d.Description;
      return false;
    }
    if (!surfaceless)
    {
      const EGLint pbufferAttribs[] = { EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE };
      this->Surface = eglCreatePbufferSurface(this->Display, config, pbufferAttribs);
      if (this->Surface == EGL_NO_SURFACE)
      {
        LastError = "no EGL_KHR_surfaceless_context and eglCreatePbufferSurface failed (" +
          Hex(eglGetError()) + ")";
        return false;
      }
    }
    this->Description = "EGL " + std::to_string(d.Major) + "." + std::to_string(d.Minor) + " " +
      d.Description + ", OpenGL " + this->Version + " core, " +
      (surfaceless ? "surfaceless" : "16x16 pbuffer");
    this->Superclass::SetSize(w, h);
    if (!this->Bind())
    {
      LastError = "eglMakeCurrent failed (" + Hex(eglGetError()) + ")";
      return false;
    }
    this->SetScreenSize(w, h);
    this->OpenGLInit();
    if (!this->Initialized)
    {
      LastError = "VTK could not initialise OpenGL on the EGL context (" + this->Description + ")";
      return false;
    }
    return true;
  }

  const std::string& GetDescription() const { return this->Description; }

  bool IsCurrent() override
  {
    return this->Context != EGL_NO_CONTEXT && eglGetCurrentContext() == this->Context;
  }
  int SupportsOpenGL() override { return this->Context != EGL_NO_CONTEXT ? 1 : 0; }
  void* GetGenericContext() override { return this->Context; }
  void* GetGenericDisplayId() override { return this->Display; }

  /// With no surface there is no default framebuffer to ask (VTK's query fails with
  /// GL_INVALID_OPERATION): the config's sizes, which VTK's own framebuffers have too.
  int GetColorBufferSizes(int* rgba) override
  {
    if (this->Surface != EGL_NO_SURFACE)
    {
      return this->Superclass::GetColorBufferSizes(rgba);
    }
    for (int c = 0; c < 4; ++c)
    {
      rgba[c] = this->ConfigBits[c];
    }
    return rgba[0] + rgba[1] + rgba[2] + rgba[3];
  }

protected:
  tvEGLRenderWindow()
    : tvHeadlessRenderWindow("TetraVolume EGL")
  {
    this->SetFrameBlitModeToNoBlit();
  }
  ~tvEGLRenderWindow() override
  {
    if (this->Context != EGL_NO_CONTEXT)
    {
      this->Bind();
      this->ReleaseGraphicsResources(this);
      eglMakeCurrent(this->Display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(this->Display, this->Context);
      this->Context = EGL_NO_CONTEXT;
    }
    if (this->Surface != EGL_NO_SURFACE)
    {
      eglDestroySurface(this->Display, this->Surface);
      this->Surface = EGL_NO_SURFACE;
    }
    // The display stays initialised: other windows of the process share it.
  }

  bool Bind() override
  {
    if (this->Context == EGL_NO_CONTEXT)
    {
      return false;
    }
    if (this->IsCurrent())
    {
      return true;
    }
    return eglMakeCurrent(this->Display, this->Surface, this->Surface, this->Context) == EGL_TRUE;
  }

  EGLDisplay Display = EGL_NO_DISPLAY;
  EGLContext Context = EGL_NO_CONTEXT;
  EGLSurface Surface = EGL_NO_SURFACE;
  EGLint ConfigBits[4] = { 0, 0, 0, 0 };
  std::string Version, Description;
};
vtkStandardNewMacro(tvEGLRenderWindow);
} // namespace

vtkSmartPointer<vtkRenderWindow> tvMakeEGLWindow(int w, int h)
{
  return tvMakeHeadlessWindow<tvEGLRenderWindow>(w, h, LastError);
}

std::string tvEGLLastError()
{
  return LastError;
}

std::string tvEGLDescription(vtkRenderWindow* window)
{
  auto* w = tvEGLRenderWindow::SafeDownCast(window);
  return w ? w->GetDescription() : std::string();
}

// ---- GLX shim (tvGLXShim.cxx) --------------------------------------------------------------
void* tvHeadlessGetProcAddress(const char* name)
{
  return reinterpret_cast<void*>(eglGetProcAddress(name));
}

bool tvHeadlessContextIsCurrent()
{
  return eglGetCurrentContext() != EGL_NO_CONTEXT;
}
