// SPDX-License-Identifier: BSD-3-Clause
// OSMesa render window and its side of the GLX shim; see tvOSMesaWindow.h.
#include "tvOSMesaWindow.h"
#include "tvGLXShim.h"
#include "tvHeadlessWindow.h"

#include "vtkObjectFactory.h"

#include <GL/osmesa.h>

#include <vector>

namespace
{
std::string LastError;

/**
 * vtkGenericOpenGLRenderWindow on an OSMesa context that draws into Buffer (RGBA8, row 0 at
 * the bottom). VTK renders into its own framebuffer objects and blits into the default
 * framebuffer (the buffer) in Frame, as with any generic window.
 */
class tvOSMesaRenderWindow : public tvHeadlessRenderWindow
{
public:
  static tvOSMesaRenderWindow* New();
  vtkTypeMacro(tvOSMesaRenderWindow, tvHeadlessRenderWindow);

  bool CreateContext(int w, int h)
  {
    const int attribs[] = { OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS,
      8, OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
      OSMESA_CONTEXT_MINOR_VERSION, 2, 0 };
    if (!tvGLXShimIsExported())
    {
      LastError = "glXGetProcAddressARB is not the GLX shim in this process: link "
                  "TetraVolumeOSMesa first, with its link options (--export-dynamic-symbol)";
      return false;
    }
    this->Context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!this->Context)
    {
      LastError = "OSMesaCreateContextAttribs failed (no OSMesa core profile >= 3.2)";
      return false;
    }
    this->Superclass::SetSize(w, h);
    this->Allocate(w, h);
    if (!this->Bind())
    {
      LastError = "OSMesaMakeCurrent failed";
      return false;
    }
    this->SetScreenSize(w, h);
    this->OpenGLInit();
    if (!this->Initialized)
    {
      LastError = "VTK could not initialise OpenGL on the OSMesa context";
      return false;
    }
    return true;
  }

  OSMesaContext GetOSMesaContext() const { return this->Context; }

  bool IsCurrent() override { return this->Context && OSMesaGetCurrentContext() == this->Context; }
  int SupportsOpenGL() override { return this->Context ? 1 : 0; }
  void* GetGenericContext() override { return this->Context; }

  void SetSize(int w, int h) override
  {
    this->Superclass::SetSize(w, h);
    if (this->Context && (w != this->BufferSize[0] || h != this->BufferSize[1]))
    {
      this->Allocate(w, h);
      this->Bind();
    }
  }
  using vtkGenericOpenGLRenderWindow::SetSize;

  void Frame() override
  {
    this->Superclass::Frame();
    if (this->IsCurrent())
    {
      glFinish();
    }
  }

protected:
  tvOSMesaRenderWindow()
    : tvHeadlessRenderWindow("TetraVolume OSMesa")
  {
  }
  ~tvOSMesaRenderWindow() override
  {
    if (this->Context)
    {
      this->Bind();
      this->ReleaseGraphicsResources(this);
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
      OSMesaDestroyContext(this->Context);
      this->Context = nullptr;
    }
  }

  void Allocate(int w, int h)
  {
    this->BufferSize[0] = w > 0 ? w : 1;
    this->BufferSize[1] = h > 0 ? h : 1;
    this->Buffer.assign(static_cast<size_t>(this->BufferSize[0]) * this->BufferSize[1] * 4, 0);
  }

  bool Bind() override
  {
    return this->Context &&
      OSMesaMakeCurrent(this->Context, this->Buffer.data(), GL_UNSIGNED_BYTE, this->BufferSize[0],
        this->BufferSize[1]) == GL_TRUE;
  }

  OSMesaContext Context = nullptr;
  std::vector<unsigned char> Buffer;
  int BufferSize[2] = { 0, 0 };
};
vtkStandardNewMacro(tvOSMesaRenderWindow);
} // namespace

vtkSmartPointer<vtkRenderWindow> tvMakeOSMesaWindow(int w, int h)
{
  return tvMakeHeadlessWindow<tvOSMesaRenderWindow>(w, h, LastError);
}

std::string tvOSMesaLastError()
{
  return LastError;
}

// ---- GLX shim (tvGLXShim.cxx) --------------------------------------------------------------
void* tvHeadlessGetProcAddress(const char* name)
{
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

bool tvHeadlessContextIsCurrent()
{
  return OSMesaGetCurrentContext() != nullptr;
}
