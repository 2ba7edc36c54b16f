// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvEGLWindow.h
 * @brief A VTK render window on an EGL context: rendering on a GPU with no X server
 * (docs/design.md section 7).
 *
 * Debian's VTK/ParaView are GLX builds, and GLX needs an X server, which GPU nodes in
 * clusters and clouds do not run. This library renders through EGL instead:
 *
 * 1. a display: the first GPU of EGL_EXT_platform_device (eglQueryDevicesEXT, skipping
 *    Mesa's software device; TV_EGL_DEVICE=N picks device N), else Mesa's surfaceless
 *    platform (EGL_MESA_platform_surfaceless), else the default display;
 * 2. eglBindAPI(EGL_OPENGL_API) and a desktop OpenGL core-profile context, 4.5 if the driver
 *    has it, else the newest of 4.4 ... 3.3, made current with no surface
 *    (EGL_KHR_surfaceless_context) or on a 16x16 pbuffer;
 * 3. wrapped in a vtkGenericOpenGLRenderWindow subclass whose MakeCurrent / IsCurrent /
 *    SupportsOpenGL act on that context. VTK renders into its own framebuffer objects; the
 *    frame is not blitted anywhere (SetFrameBlitModeToNoBlit: there is no window), and
 *    pixels are read back from VTK's framebuffers (GetRGBAPixelData, ...);
 * 4. the GLX shim (tvGLXShim.h) answering through eglGetProcAddress, so the GLEW that VTK
 *    uses resolves every GL entry point through libEGL. Direct GL calls go through GLVND's
 *    dispatch (libGL/libOpenGL), which follows the current EGL context.
 *
 * Nothing here calls GLX. Because (4) changes how GL resolves for the whole process, link
 * this library only into executables that render with EGL exclusively (a
 * vtkXOpenGLRenderWindow in the same process would not work), first on the link line.
 *
 * Use:
 * @code
 *   vtkSmartPointer<vtkRenderWindow> win = tvMakeEGLWindow(512, 512);
 *   if (!win) { std::cerr << tvEGLLastError() << "\n"; return 1; }
 *   std::cout << tvEGLDescription(win) << "\n"; // which display, which GL version
 *   win->AddRenderer(renderer);
 *   win->Render();
 * @endcode
 */
#ifndef tvEGLWindow_h
#define tvEGLWindow_h

#include "vtkSmartPointer.h"

#include <string>

class vtkRenderWindow;

/// An EGL-backed render window of w x h pixels; nullptr when no EGL display or desktop GL
/// core-profile context (3.3 or newer) could be made (tvEGLLastError says why).
vtkSmartPointer<vtkRenderWindow> tvMakeEGLWindow(int w, int h);

/// Why the last tvMakeEGLWindow failed ("" after a success).
std::string tvEGLLastError();

/// How `window` (one of tvMakeEGLWindow's) got its context, e.g. "EGL 1.5 device 0
/// (EGL_EXT_device_drm ...), OpenGL 4.5 core, surfaceless"; "" for any other window.
std::string tvEGLDescription(vtkRenderWindow* window);

#endif
