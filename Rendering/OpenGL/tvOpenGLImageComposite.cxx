// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLImageComposite.h"

#include "tvImageCompositeFS.h"
#include "tvOpenGLQuad.h"
#include "tvScopedVolumeGLState.h"
#include "tvShaderDefines.h"

#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

tvOpenGLImageComposite::tvOpenGLImageComposite() = default;
tvOpenGLImageComposite::~tvOpenGLImageComposite() = default;

bool tvOpenGLImageComposite::Blend(vtkOpenGLRenderWindow* window, vtkTextureObject* image,
  const int origin[2], const int size[2], std::string& error)
{
  if (this->QuadWindow && this->QuadWindow != window)
  {
    this->ReleaseGraphicsResources(this->QuadWindow); // made in another window's context
  }
  if (!tv::ReadyQuad(
        window, this->Quad, tv::WithShaderDefines(tvImageCompositeFS), "image composite", error))
  {
    return false;
  }
  this->QuadWindow = window;
  vtkOpenGLState* state = window->GetState();
  tvScopedVolumeGLState saved(state);
  state->vtkglViewport(origin[0], origin[1], size[0], size[1]);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  image->Activate();
  this->Quad->Program->SetUniformi("tvColor", image->GetTextureUnit());
  this->Quad->Render();
  image->Deactivate();
  return true;
}

void tvOpenGLImageComposite::Read(vtkOpenGLRenderWindow* window,
  vtkOpenGLFramebufferObject* framebuffer, vtkTextureObject* color, std::vector<float>& rgba)
{
  const int w = static_cast<int>(color->GetWidth()), h = static_cast<int>(color->GetHeight());
  rgba.resize(static_cast<size_t>(w) * h * 4);
  vtkOpenGLState* state = window->GetState();
  state->PushFramebufferBindings();
  framebuffer->Bind();
  framebuffer->AddColorAttachment(0, color);
  framebuffer->ActivateReadBuffer(0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  state->PopFramebufferBindings();
}

void tvOpenGLImageComposite::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Quad)
  {
    this->Quad->ReleaseGraphicsResources(window);
    this->Quad.reset();
  }
  this->QuadWindow = nullptr;
}
