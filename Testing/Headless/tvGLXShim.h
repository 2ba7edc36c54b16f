// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvGLXShim.h
 * @brief The GLX shim of the headless windows (tvOSMesaWindow.h, tvEGLWindow.h).
 *
 * tvGLXShim.cxx defines glXGetProcAddressARB, glXGetProcAddress, glXGetCurrentDisplay,
 * glXQueryVersion and glXGetClientString; exported from the executable (the libraries'
 * link options), they take precedence over libGLX's for the GLEW that VTK uses, so that every
 * GL entry point VTK looks up resolves through the headless API instead of GLX. Each window
 * library compiles tvGLXShim.cxx and defines the two functions below for its API; an
 * executable links one such library at most.
 */
#ifndef tvGLXShim_h
#define tvGLXShim_h

/// The GL function `name` of the headless API (OSMesaGetProcAddress, eglGetProcAddress).
void* tvHeadlessGetProcAddress(const char* name);

/// True while a context of the headless API is current on this thread.
bool tvHeadlessContextIsCurrent();

/// True when the process's glXGetProcAddressARB is this shim (it is exported from the
/// executable). The windows check it before initialising VTK's GL, which also makes the
/// linker take the shim's object out of the static library.
bool tvGLXShimIsExported();

#endif
