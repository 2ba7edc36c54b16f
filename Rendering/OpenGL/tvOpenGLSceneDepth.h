// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLSceneDepth.h
 * @brief  a copy of the scene's depth (the opaque geometry drawn before the volume), the
 *         input every GPU mapper's rays and fragments end at
 *
 * VTK's own volume mapper (vtkOpenGLGPUVolumeRayCastMapper::CaptureDepthTexture) copies the
 * depth with vtkTextureObject::CopyFromFrameBuffer, a glCopyTex(Sub)Image2D into a depth
 * texture that converts any depth format. That copy cannot read a multisampled framebuffer,
 * and in VTK 9.2 CopyFromFrameBuffer decides whether to resolve from the window's
 * MultiSamples setting (not the framebuffer being read) and resolves into a 24-bit depth,
 * which a blit from a float or depth-stencil buffer rejects. So here:
 * - a single-sample source is copied as VTK does (glCopyTexSubImage2D into a Float32 depth
 *   texture);
 * - a multisampled source is resolved by a depth blit (vtkOpenGLState::vtkglBlitFramebuffer)
 *   into a texture of the source's own depth format, since a depth blit needs identical
 *   formats.
 * Every framebuffer binding goes through vtkOpenGLState (pushed and popped), so its cache
 * stays true. The texture is re-allocated only when the size or the format changes.
 */
#ifndef tvOpenGLSceneDepth_h
#define tvOpenGLSceneDepth_h

#include "vtkNew.h"

#include <string>

class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkWindow;

class tvOpenGLSceneDepth
{
public:
  tvOpenGLSceneDepth();
  ~tvOpenGLSceneDepth();

  /**
   * Copy the depth of the framebuffer bound for drawing, the rectangle at `origin` of `size`
   * pixels (the renderer's viewport), into GetTexture() (size[0] x size[1]). False with
   * `error` when the texture cannot be allocated.
   */
  bool Copy(
    vtkOpenGLRenderWindow* window, const int origin[2], const int size[2], std::string& error);

  vtkTextureObject* GetTexture() { return this->Texture; }

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  tvOpenGLSceneDepth(const tvOpenGLSceneDepth&) = delete;
  void operator=(const tvOpenGLSceneDepth&) = delete;

  bool Allocate(vtkOpenGLRenderWindow* window, int format, const int size[2], bool resolve);

  vtkNew<vtkTextureObject> Texture;
  vtkNew<vtkOpenGLFramebufferObject> ResolveFramebuffer; // draw side of the resolve blit
  int Format = -1;
  int Size[2] = { 0, 0 };
  bool ResolveAttached = false;
};

#endif
