// SPDX-License-Identifier: BSD-3-Clause
#include "tvCellProjectionResources.h"

#include "tvOpenGLClipPlanes.h"

#include "tvCellProjectionBlendFS.h"
#include "tvCellProjectionDepthFS.h"
#include "tvCellProjectionFS.h"
#include "tvCellProjectionVS.h"
#include "tvIsoSurfaceFS.h"
#include "tvShaderDefines.h"

#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "tvScopedVolumeGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

tvCellProjectionResources::tvCellProjectionResources() = default;
tvCellProjectionResources::~tvCellProjectionResources() = default;

bool tvCellProjectionResources::UploadOrder(vtkOpenGLRenderWindow* window, std::string& error)
{
  if (this->Order.empty())
  {
    return true;
  }
  if (!this->OrderBuffer->Upload(this->Order, vtkOpenGLBufferObject::TextureBuffer))
  {
    error = "uploading the visibility order failed";
    return false;
  }
  if (this->OrderTexels != this->Order.size() || this->OrderTexture->GetHandle() == 0)
  {
    this->OrderTexture->SetContext(window);
    this->OrderTexture->SetInternalFormat(GL_R32I);
    this->OrderTexture->SetFormat(GL_RED_INTEGER);
    this->OrderTexture->SetDataType(GL_INT);
    if (!this->OrderTexture->CreateTextureBuffer(
          static_cast<unsigned int>(this->Order.size()), 1, VTK_INT, this->OrderBuffer))
    {
      error = "creating the order buffer texture failed";
      return false;
    }
    this->OrderTexels = this->Order.size();
  }
  this->OrderBytes = this->Order.size() * sizeof(int32_t);
  return true;
}

bool tvCellProjectionResources::UploadCellColors(vtkOpenGLRenderWindow* window, std::string& error)
{
  if (!this->CellColorsDirty && this->CellColorTexture->GetHandle() != 0)
  {
    return true;
  }
  // Not categorical: one texel, so that the sampler always has a texture of its type.
  const std::vector<float> placeholder(4, 0.0f);
  const std::vector<float>& data = this->CellColors.empty() ? placeholder : this->CellColors;
  this->CellColorTexture->SetContext(window);
  if (!this->CellColorBuffer->Upload(data, vtkOpenGLBufferObject::TextureBuffer) ||
    !this->CellColorTexture->CreateTextureBuffer(
      static_cast<unsigned int>(data.size() / 4), 4, VTK_FLOAT, this->CellColorBuffer))
  {
    error = "uploading the categorical cell colours failed";
    return false;
  }
  this->CellColorBytes = this->CellColors.size() * sizeof(float);
  this->CellColorsDirty = false;
  return true;
}

bool tvCellProjectionResources::EnsureTargets(
  vtkOpenGLRenderWindow* window, const int size[2], bool isoDepth, std::string& error)
{
  if (size[0] == this->TargetSize[0] && size[1] == this->TargetSize[1] &&
    this->Color->GetHandle() != 0 && this->Color->GetContext() == window &&
    (!isoDepth || this->IsoDepthAttached))
  {
    return true;
  }
  this->Color->SetContext(window);
  this->Color->SetInternalFormat(GL_RGBA32F);
  this->Color->SetFormat(GL_RGBA);
  this->Color->SetMinificationFilter(vtkTextureObject::Nearest);
  this->Color->SetMagnificationFilter(vtkTextureObject::Nearest);
  if (!this->Color->Allocate2D(size[0], size[1], 4, VTK_FLOAT))
  {
    error = "allocating the float target failed";
    return false;
  }
  this->Framebuffer->SetContext(window);
  window->GetState()->PushFramebufferBindings();
  this->Framebuffer->Bind();
  this->Framebuffer->AddColorAttachment(0, this->Color);
  this->IsoDepthAttached = false;
  if (isoDepth)
  {
    this->IsoDepth->SetContext(window);
    this->IsoDepth->SetInternalFormat(GL_R32F);
    this->IsoDepth->SetFormat(GL_RED);
    this->IsoDepth->SetMinificationFilter(vtkTextureObject::Nearest);
    this->IsoDepth->SetMagnificationFilter(vtkTextureObject::Nearest);
    if (!this->IsoDepth->Allocate2D(size[0], size[1], 1, VTK_FLOAT))
    {
      window->GetState()->PopFramebufferBindings();
      error = "allocating the isosurface depth target failed";
      return false;
    }
    this->Framebuffer->AddColorAttachment(1, this->IsoDepth);
    this->IsoDepthAttached = true;
  }
  else
  {
    this->Framebuffer->RemoveColorAttachment(1);
  }
  this->Framebuffer->ActivateDrawBuffers(1);
  const bool complete = this->Framebuffer->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
  window->GetState()->PopFramebufferBindings();
  if (!complete)
  {
    error = "the RGBA32F framebuffer is incomplete";
    return false;
  }
  this->TargetSize[0] = size[0];
  this->TargetSize[1] = size[1];
  return true;
}

bool tvCellProjectionResources::CopySceneDepth(
  vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error)
{
  // The opaque scene's depth, from the framebuffer the renderer draws into. A single-sample
  // source is copied depth to depth (glCopyTexSubImage2D converts formats); a multisampled
  // one is resolved by a depth blit, which needs the source's exact depth format.
  vtkOpenGLState* state = window->GetState();
  GLint source = 0, samples = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &source);
  glGetIntegerv(GL_SAMPLE_BUFFERS, &samples);
  state->PushReadFramebufferBinding();
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<unsigned int>(source));
  int format = 0; // 0: float 32, 1: fixed 24, 2: fixed 16, 3: depth 24 + stencil 8, 4: fixed 32
  if (samples > 0)
  {
    const GLenum attachment = source == 0 ? GL_DEPTH : GL_DEPTH_ATTACHMENT;
    const GLenum stencilAttachment = source == 0 ? GL_STENCIL : GL_STENCIL_ATTACHMENT;
    GLint bits = 0, type = 0, stencil = 0, stencilObject = GL_NONE;
    glGetFramebufferAttachmentParameteriv(
      GL_READ_FRAMEBUFFER, attachment, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &bits);
    glGetFramebufferAttachmentParameteriv(
      GL_READ_FRAMEBUFFER, attachment, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &type);
    // Sizes of an absent attachment may not be queried (GL_INVALID_OPERATION).
    glGetFramebufferAttachmentParameteriv(
      GL_READ_FRAMEBUFFER, stencilAttachment, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &stencilObject);
    if (stencilObject != GL_NONE)
    {
      glGetFramebufferAttachmentParameteriv(
        GL_READ_FRAMEBUFFER, stencilAttachment, GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &stencil);
    }
    format = type == GL_FLOAT ? 0 : (stencil > 0 ? 3 : (bits <= 16 ? 2 : (bits <= 24 ? 1 : 4)));
  }
  if (format != this->DepthFormat || this->DepthSize[0] != frame.Size[0] ||
    this->DepthSize[1] != frame.Size[1] || this->Depth->GetHandle() == 0)
  {
    this->Depth->SetContext(window);
    this->Depth->SetMinificationFilter(vtkTextureObject::Nearest);
    this->Depth->SetMagnificationFilter(vtkTextureObject::Nearest);
    const bool ok = format == 3
      ? this->Depth->AllocateDepthStencil(frame.Size[0], frame.Size[1])
      : this->Depth->AllocateDepth(frame.Size[0], frame.Size[1],
          format == 0 ? vtkTextureObject::Float32
                      : (format == 1 ? vtkTextureObject::Fixed24
                                     : (format == 2 ? vtkTextureObject::Fixed16
                                                    : vtkTextureObject::Fixed32)));
    if (!ok)
    {
      state->PopReadFramebufferBinding();
      error = "allocating the depth copy failed";
      return false;
    }
    this->DepthFormat = format;
    this->DepthSize[0] = frame.Size[0];
    this->DepthSize[1] = frame.Size[1];
    if (samples > 0)
    {
      this->DepthFramebuffer->SetContext(window);
      state->PushDrawFramebufferBinding();
      this->DepthFramebuffer->Bind(GL_DRAW_FRAMEBUFFER);
      this->DepthFramebuffer->AddDepthAttachment(this->Depth);
      state->PopDrawFramebufferBinding();
    }
  }
  if (samples == 0)
  {
    this->Depth->Activate();
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, frame.Origin[0], frame.Origin[1], frame.Size[0],
      frame.Size[1]);
    this->Depth->Deactivate();
  }
  else
  {
    state->PushDrawFramebufferBinding();
    this->DepthFramebuffer->Bind(GL_DRAW_FRAMEBUFFER);
    state->vtkglBlitFramebuffer(frame.Origin[0], frame.Origin[1], frame.Origin[0] + frame.Size[0],
      frame.Origin[1] + frame.Size[1], 0, 0, frame.Size[0], frame.Size[1], GL_DEPTH_BUFFER_BIT,
      GL_NEAREST);
    state->PopDrawFramebufferBinding();
  }
  state->PopReadFramebufferBinding();
  return true;
}

bool tvCellProjectionResources::Project(
  vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error)
{
  vtkOpenGLState* state = window->GetState();
  state->vtkglViewport(0, 0, frame.Size[0], frame.Size[1]);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  const bool iso = frame.Iso.Active();
  if (iso)
  {
    const float far[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    glClearBufferfv(GL_COLOR, 1, far);
  }
  if (this->Order.empty())
  {
    return true;
  }
  if (this->VS.empty())
  {
    this->VS = tvOpenGLIntegrationTables::ComposeShader(tvCellProjectionVS);
    this->FS = tvOpenGLIntegrationTables::ComposeShader(tvCellProjectionFS);
    tvOpenGLClipPlanes::Compose(this->FS);
    this->FSIso = this->FS;
    vtkShaderProgram::Substitute(this->FS, "//TV::IsoSurface", "", false);
    vtkShaderProgram::Substitute(this->FSIso, "//TV::IsoSurface", tvIsoSurfaceFS, false);
  }
  vtkShaderProgram* program = window->GetShaderCache()->ReadyShaderProgram(
    this->VS.c_str(), (iso ? this->FSIso : this->FS).c_str(), "");
  if (!program)
  {
    error = "the cell projection shaders did not compile or link";
    return false;
  }
  this->Mesh.Bind(program);
  this->TF.Bind(program, frame.Mode);
  this->Tables.Bind(program);
  this->OrderTexture->Activate();
  this->Depth->Activate();
  this->CellColorTexture->Activate();
  program->SetUniformi("tvCellColors", this->CellColorTexture->GetTextureUnit());
  program->SetUniformi("tvCategorical", this->CellColors.empty() ? 0 : 1);
  program->SetUniformi("tvOrder", this->OrderTexture->GetTextureUnit());
  program->SetUniformi("tvDepth", this->Depth->GetTextureUnit());
  program->SetUniformMatrix4x4("tvMCVC", const_cast<float*>(frame.MCVC));
  program->SetUniformMatrix4x4("tvVCDC", const_cast<float*>(frame.VCDC));
  program->SetUniformMatrix4x4("tvInvVCDC", const_cast<float*>(frame.InvVCDC));
  const float viewport[2] = { static_cast<float>(frame.Size[0]), static_cast<float>(frame.Size[1]) };
  program->SetUniform2f("tvViewportSize", viewport);
  program->SetUniformi("tvParallel", frame.Parallel);
  program->SetUniform3f("tvRayDir", frame.RayDir);
  program->SetUniform2f("tvClipRange", frame.ClipRange);
  tvOpenGLClipPlanes::SetUniforms(program, frame.Clip);
  if (iso)
  {
    const tv::iso::Model& m = frame.Iso;
    float values[tv::iso::MaxSurfaces] = {};
    float colors[tv::iso::MaxSurfaces][4] = {};
    for (int k = 0; k < m.Count; ++k)
    {
      values[k] = static_cast<float>(m.Values[k]);
      for (int c = 0; c < 4; ++c)
      {
        colors[k][c] = static_cast<float>(m.Colors[k][c]);
      }
    }
    const float light[4] = { static_cast<float>(m.Ambient), static_cast<float>(m.Diffuse),
      static_cast<float>(m.Specular), static_cast<float>(m.SpecularPower) };
    program->SetUniformi("tvNumIso", m.Count);
    program->SetUniform1fv("tvIsoValues", tv::iso::MaxSurfaces, values);
    program->SetUniform4fv("tvIsoColors", tv::iso::MaxSurfaces, colors);
    program->SetUniformi("tvIsoOnly", m.SurfacesOnly ? 1 : 0);
    program->SetUniformi("tvIsoShade", m.Shade ? 1 : 0);
    program->SetUniform4f("tvIsoLight", light);
    program->SetUniformMatrix4x4("tvVCDC", const_cast<float*>(frame.VCDC));
  }

  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  if (iso)
  {
    // The surface depth target keeps the nearest value (order independent).
    glBlendEquationi(1, GL_MIN);
    glBlendFunci(1, GL_ONE, GL_ONE);
  }
  state->vtkglEnable(GL_CULL_FACE);
  state->vtkglCullFace(GL_FRONT);
  glEnable(GL_DEPTH_CLAMP);
  glProvokingVertex(GL_LAST_VERTEX_CONVENTION); // the VS fills the flat outputs of corner 2 only
  this->VAO->Bind();
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(12 * this->Order.size()));
  this->VAO->Release();
  glDisable(GL_DEPTH_CLAMP);
  if (iso)
  {
    // Back to the state vtkOpenGLState records for every draw buffer.
    glBlendEquationi(1, GL_FUNC_ADD);
    glBlendFuncSeparatei(1, GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  state->vtkglCullFace(GL_BACK);
  state->vtkglDisable(GL_CULL_FACE);
  this->CellColorTexture->Deactivate();
  this->Depth->Deactivate();
  this->OrderTexture->Deactivate();
  this->Tables.Unbind();
  this->TF.Unbind();
  this->Mesh.Unbind();
  return true;
}

void tvCellProjectionResources::Blend(vtkOpenGLRenderWindow* window, const Frame& frame)
{
  if (!this->Quad)
  {
    this->Quad.reset(new vtkOpenGLQuadHelper(
      window, nullptr, tv::WithShaderDefines(tvCellProjectionBlendFS).c_str(), ""));
  }
  else
  {
    window->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  }
  if (!this->Quad->Program)
  {
    return;
  }
  vtkOpenGLState* state = window->GetState();
  state->vtkglViewport(frame.Origin[0], frame.Origin[1], frame.Size[0], frame.Size[1]);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  this->Color->Activate();
  this->Quad->Program->SetUniformi("tvColor", this->Color->GetTextureUnit());
  this->Quad->Render();
  this->Color->Deactivate();
}

void tvCellProjectionResources::WriteIsoDepth(vtkOpenGLRenderWindow* window, const Frame& frame)
{
  if (!this->DepthQuad)
  {
    this->DepthQuad.reset(new vtkOpenGLQuadHelper(
      window, nullptr, tv::WithShaderDefines(tvCellProjectionDepthFS).c_str(), ""));
  }
  else
  {
    window->GetShaderCache()->ReadyShaderProgram(this->DepthQuad->Program);
  }
  if (!this->DepthQuad->Program)
  {
    return;
  }
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglColorMask savedColorMask(state);
  vtkOpenGLState::ScopedglDepthFunc savedDepthFunc(state);
  state->vtkglViewport(frame.Origin[0], frame.Origin[1], frame.Size[0], frame.Size[1]);
  state->vtkglDisable(GL_BLEND);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthFunc(GL_LESS);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  this->IsoDepth->Activate();
  this->DepthQuad->Program->SetUniformi("tvIsoDepth", this->IsoDepth->GetTextureUnit());
  this->DepthQuad->Render();
  this->IsoDepth->Deactivate();
}

bool tvCellProjectionResources::Render(vtkOpenGLRenderWindow* window, const Frame& frame,
  std::vector<float>* capture, std::string& error)
{
  if (!this->UploadOrder(window, error) || !this->UploadCellColors(window, error) ||
    !this->EnsureTargets(window, frame.Size, frame.Iso.Active(), error))
  {
    return false;
  }
  vtkOpenGLState* state = window->GetState();
  tvScopedVolumeGLState saved(state);

  if (!this->CopySceneDepth(window, frame, error))
  {
    return false;
  }

  state->PushFramebufferBindings();
  this->Framebuffer->Bind();
  this->Framebuffer->ActivateDrawBuffers(frame.Iso.Active() ? 2 : 1);
  const bool ok = this->Project(window, frame, error);
  if (ok && capture)
  {
    capture->resize(static_cast<size_t>(frame.Size[0]) * frame.Size[1] * 4);
    this->Framebuffer->ActivateReadBuffer(0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, frame.Size[0], frame.Size[1], GL_RGBA, GL_FLOAT, capture->data());
  }
  state->PopFramebufferBindings();
  if (ok)
  {
    this->Blend(window, frame);
    if (frame.Iso.Active() && !this->Order.empty())
    {
      this->WriteIsoDepth(window, frame);
    }
  }
  return ok;
}

void tvCellProjectionResources::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Mesh.ReleaseGraphicsResources(window);
  this->TF.ReleaseGraphicsResources(window);
  this->Tables.ReleaseGraphicsResources(window);
  this->OrderTexture->ReleaseGraphicsResources(window);
  this->OrderBuffer->ReleaseGraphicsResources();
  this->OrderTexels = 0;
  this->CellColorTexture->ReleaseGraphicsResources(window);
  this->CellColorBuffer->ReleaseGraphicsResources();
  this->CellColorsDirty = true;
  this->Color->ReleaseGraphicsResources(window);
  this->Depth->ReleaseGraphicsResources(window);
  this->DepthFramebuffer->ReleaseGraphicsResources(window);
  this->DepthSize[0] = this->DepthSize[1] = 0;
  this->Framebuffer->ReleaseGraphicsResources(window);
  this->TargetSize[0] = this->TargetSize[1] = 0;
  this->IsoDepth->ReleaseGraphicsResources(window);
  this->IsoDepthAttached = false;
  if (this->DepthQuad)
  {
    this->DepthQuad->ReleaseGraphicsResources(window);
    this->DepthQuad.reset();
  }
  this->VAO->ReleaseGraphicsResources();
  if (this->Quad)
  {
    this->Quad->ReleaseGraphicsResources(window);
    this->Quad.reset();
  }
}
