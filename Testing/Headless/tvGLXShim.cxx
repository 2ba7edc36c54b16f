// SPDX-License-Identifier: BSD-3-Clause
// The GLX shim of the headless windows; see tvGLXShim.h.
//
// GLEW (linked by VTK) looks every GL function up through glXGetProcAddressARB; these
// definitions, exported from the executable, take precedence over libGLX's in the global
// symbol scope. No GLX function is called. glewInit then checks the GLX side
// (glXGetCurrentDisplay, looked up the same way, then glXQueryVersion and glXGetClientString
// called directly): they report a GLX 1.4 with no extensions, which GLEW only records, so
// glewInit succeeds and VTK initialises its GL state on the headless context.
#include "tvGLXShim.h"

#include <dlfcn.h>

#include <cstring>

namespace
{
struct tvNoDisplay
{
  int Unused = 0;
} NoDisplay;

void* tvGetCurrentDisplay()
{
  return tvHeadlessContextIsCurrent() ? &NoDisplay : nullptr;
}
} // namespace

extern "C"
{
  using tvGLXProc = void (*)();

  __attribute__((visibility("default"))) tvGLXProc glXGetProcAddressARB(const unsigned char* name)
  {
    const char* n = reinterpret_cast<const char*>(name);
    if (std::strcmp(n, "glXGetCurrentDisplay") == 0)
    {
      return reinterpret_cast<tvGLXProc>(&tvGetCurrentDisplay);
    }
    return reinterpret_cast<tvGLXProc>(tvHeadlessGetProcAddress(n));
  }

  __attribute__((visibility("default"))) tvGLXProc glXGetProcAddress(const unsigned char* name)
  {
    return glXGetProcAddressARB(name);
  }

  __attribute__((visibility("default"))) void* glXGetCurrentDisplay()
  {
    return tvGetCurrentDisplay();
  }

  __attribute__((visibility("default"))) int glXQueryVersion(void* display, int* major, int* minor)
  {
    if (display != &NoDisplay)
    {
      return 0;
    }
    *major = 1;
    *minor = 4;
    return 1;
  }

  __attribute__((visibility("default"))) const char* glXGetClientString(void* display, int)
  {
    return display == &NoDisplay ? "" : nullptr;
  }
}

bool tvGLXShimIsExported()
{
  return dlsym(RTLD_DEFAULT, "glXGetProcAddressARB") ==
    reinterpret_cast<void*>(&glXGetProcAddressARB);
}
