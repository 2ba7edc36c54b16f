// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLQuad.h"

#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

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

void tv::DrawDepthQuad(vtkOpenGLRenderWindow* window, vtkOpenGLQuadHelper* quad,
  vtkTextureObject* texture, const char* sampler, const int origin[2], const int size[2])
{
  vtkOpenGLState* state = window->GetState();
  state->vtkglViewport(origin[0], origin[1], size[0], size[1]);
  state->vtkglDisable(GL_BLEND);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthFunc(GL_LESS);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  texture->Activate();
  quad->Program->SetUniformi(sampler, texture->GetTextureUnit());
  quad->Render();
  texture->Deactivate();
}
