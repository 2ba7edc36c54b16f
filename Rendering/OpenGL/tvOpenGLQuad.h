// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLQuad.h
 * @brief  a full-screen pass (vtkOpenGLQuadHelper) built on first use and bound on every other
 *
 * Every screen pass of the GPU mappers (the ray caster's walk, count and resolve, the
 * composite of a float image, the isosurface depth of both GPU mappers) readies its program
 * here.
 */
#ifndef tvOpenGLQuad_h
#define tvOpenGLQuad_h

#include <memory>
#include <string>

class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkTextureObject;

namespace tv
{
/**
 * Build `quad` from the fragment shader `fs` when it has no program, else bind its program.
 * False with `error` ("the <name> shader program does not compile or link"), and `quad`
 * reset, when it does not build.
 */
bool ReadyQuad(vtkOpenGLRenderWindow* window, std::unique_ptr<vtkOpenGLQuadHelper>& quad,
  const std::string& fs, const char* name, std::string& error);

/**
 * Draw the ready `quad` into the depth of the framebuffer bound for drawing, on the viewport
 * at `origin` of `size` pixels, with `texture` on its sampler `sampler`: colour writes and
 * blending off, the depth test on (GL_LESS) with depth writes, so that the quad's
 * gl_FragDepth (the opaque isosurfaces' depth; other pixels discarded) stays where it is
 * nearer than the scene's. The caller saves and restores the GL state (tvScopedVolumeGLState).
 */
void DrawDepthQuad(vtkOpenGLRenderWindow* window, vtkOpenGLQuadHelper* quad,
  vtkTextureObject* texture, const char* sampler, const int origin[2], const int size[2]);
}

#endif
