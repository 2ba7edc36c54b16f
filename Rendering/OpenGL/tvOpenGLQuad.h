// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLQuad.h
 * @brief  a full-screen pass (vtkOpenGLQuadHelper) built on first use and bound on every other
 *
 * Every screen pass of the GPU mappers (the ray caster's walk, count and resolve, the
 * composite of a float image, cell projection's isosurface depth) readies its program here.
 */
#ifndef tvOpenGLQuad_h
#define tvOpenGLQuad_h

#include <memory>
#include <string>

class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;

namespace tv
{
/**
 * Build `quad` from the fragment shader `fs` when it has no program, else bind its program.
 * False with `error` ("the <name> shader program does not compile or link"), and `quad`
 * reset, when it does not build.
 */
bool ReadyQuad(vtkOpenGLRenderWindow* window, std::unique_ptr<vtkOpenGLQuadHelper>& quad,
  const std::string& fs, const char* name, std::string& error);
}

#endif
