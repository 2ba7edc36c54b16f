// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLImageComposite.h
 * @brief  the last step of every mapper: its float image blended over the window, and the
 *         readback of a float target
 *
 * All three mappers (cell projection, the GPU and the CPU ray casters) integrate into a
 * premultiplied RGBA float image and composite it "over" what the renderer has drawn
 * (ONE, ONE_MINUS_SRC_ALPHA) with a full-screen quad (shaders/tvImageCompositeFS.glsl) on
 * the renderer's viewport, with depth test and depth writes off. The GPU mappers also read
 * their float target back (CaptureFloatImage, statistics) with Read.
 */
#ifndef tvOpenGLImageComposite_h
#define tvOpenGLImageComposite_h

#include <memory>
#include <string>
#include <vector>

class vtkOpenGLFramebufferObject;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkWindow;

class tvOpenGLImageComposite
{
public:
  tvOpenGLImageComposite();
  ~tvOpenGLImageComposite();

  /**
   * Blend `image` over the framebuffer bound for drawing, in the viewport at `origin` of
   * `size` pixels; an image of another size is magnified by its texture's filter. The GL
   * state it changes is restored. False with `error` when the shader does not build.
   */
  bool Blend(vtkOpenGLRenderWindow* window, vtkTextureObject* image, const int origin[2],
    const int size[2], std::string& error);

  /**
   * Read the RGBA float colour texture `color` (row 0 at the bottom) into `rgba`, resized
   * to its width x height x 4, through `framebuffer`: `color` becomes its colour attachment
   * 0 (the other attachments stay). The framebuffer bindings are restored.
   */
  static void Read(vtkOpenGLRenderWindow* window, vtkOpenGLFramebufferObject* framebuffer,
    vtkTextureObject* color, std::vector<float>& rgba);

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  tvOpenGLImageComposite(const tvOpenGLImageComposite&) = delete;
  void operator=(const tvOpenGLImageComposite&) = delete;

  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  vtkOpenGLRenderWindow* QuadWindow = nullptr; // the context the quad was made in
};

#endif
