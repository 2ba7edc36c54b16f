// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvRayCastTargets.h
 * @brief  the float render targets of vtkOpenGLTetraRayCastMapper, and their framebuffer
 *
 * Per pixel, all RGBA32F at the viewport's size:
 *   Entry        (t, tet, face [+4 back face], 0): where the layer's walk starts
 *   EntryDepth   32F depth of the entry / peel passes (t / (1 + t))
 *   Color[2]     premultiplied RGBA so far (ping-pong between layers)
 *   State[2]     (t at exit, status, entry tet, t at entry)
 *   Stats[2]     (steps, integrated steps, summed length, backward steps)
 */
#ifndef tvRayCastTargets_h
#define tvRayCastTargets_h

#include "vtkNew.h"

class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkWindow;

class tvRayCastTargets
{
public:
  tvRayCastTargets();
  ~tvRayCastTargets();

  /// (Re)allocate for a w x h viewport; false on a GL failure.
  bool Resize(vtkOpenGLRenderWindow* window, int w, int h);

  /// Bind the framebuffer with `n` colour attachments and optionally the entry depth.
  void BindEntry();
  void BindWalk(int out);
  void BindCount();
  void Unbind();

  void ReleaseGraphicsResources(vtkWindow* window);

  int Width = 0;
  int Height = 0;
  vtkNew<vtkOpenGLFramebufferObject> FBO;
  vtkNew<vtkTextureObject> Entry;
  vtkNew<vtkTextureObject> EntryDepth;
  vtkNew<vtkTextureObject> Color[2];
  vtkNew<vtkTextureObject> State[2];
  vtkNew<vtkTextureObject> Stats[2];
  vtkNew<vtkTextureObject> Scratch; // colour target of the counting pass

private:
  tvRayCastTargets(const tvRayCastTargets&) = delete;
  void operator=(const tvRayCastTargets&) = delete;
};

#endif
