// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvOSMesaWindow.h
 * @brief A VTK render window on an OSMesa context: rendering with no X server (docs/design.md
 * section 7).
 *
 * Debian's VTK/ParaView are GLX builds. This library renders without any display:
 *
 * 1. an OSMesa context with a core profile (OSMesaCreateContextAttribs, OSMESA_PROFILE =
 *    OSMESA_CORE_PROFILE, version 3.2 or newer) drawing into a host RGBA8 buffer;
 * 2. wrapped in a vtkGenericOpenGLRenderWindow subclass whose MakeCurrent / IsCurrent /
 *    SupportsOpenGL / Frame act on that context;
 * 3. a GLX shim (tvGLXShim.h): glXGetProcAddressARB and glXGetProcAddress (exported from
 *    the executable) return OSMesaGetProcAddress(name), so the GLEW that VTK uses resolves
 *    every GL entry point through libOSMesa, and the few GLX queries GLEW's glewInit makes
 *    (current display, GLX version, client extensions) are answered without a display.
 *    libOSMesa is linked ahead of VTK's GL libraries so the GL 1.x functions that VTK
 *    calls directly also bind to OSMesa.
 *
 * Nothing here calls GLX. Because (3) changes how GL resolves for the whole process, link
 * this library only into executables that render with OSMesa exclusively (a
 * vtkXOpenGLRenderWindow in the same process would not work).
 *
 * Use:
 * @code
 *   vtkSmartPointer<vtkRenderWindow> win = tvMakeOSMesaWindow(512, 512);
 *   if (!win) { std::cerr << tvOSMesaLastError() << "\n"; return 1; }
 *   win->AddRenderer(renderer);
 *   win->Render();
 * @endcode
 */
#ifndef tvOSMesaWindow_h
#define tvOSMesaWindow_h

#include "vtkSmartPointer.h"

#include <string>

class vtkRenderWindow;

/// An OSMesa-backed render window of w x h pixels; nullptr when no core-profile OSMesa
/// context could be made (tvOSMesaLastError says why).
vtkSmartPointer<vtkRenderWindow> tvMakeOSMesaWindow(int w, int h);

/// Why the last tvMakeOSMesaWindow failed ("" after a success).
std::string tvOSMesaLastError();

#endif
