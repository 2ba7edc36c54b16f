// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLQuad.h"

#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"

bool tv::ReadyQuad(vtkOpenGLRenderWindow* window, std::unique_ptr<vtkOpenGLQuadHelper>& quad,
  const std::string& fs, const char* name, std::string& error)
{
  if (quad && quad->Program)
  {
    window->GetShaderCache()->ReadyShaderProgram(quad->Program);
    return true;
  }
  quad.reset(new vtkOpenGLQuadHelper(window, nullptr, fs.c_str(), ""));
  if (!quad->Program)
  {
    error = std::string("the ") + name + " shader program does not compile or link";
    quad.reset();
    return false;
  }
  return true;
}
