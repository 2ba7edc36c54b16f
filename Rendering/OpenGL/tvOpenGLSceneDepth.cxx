// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLSceneDepth.h"

#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

tvOpenGLSceneDepth::tvOpenGLSceneDepth() = default;
tvOpenGLSceneDepth::~tvOpenGLSceneDepth() = default;

namespace
{
// The formats of the copy: a vtkTextureObject depth type, or DepthStencil (24 + 8 packed).
constexpr int DepthStencil = -2;

// The depth format of the bound read framebuffer (a multisampled one: a blit needs it).
int ReadFramebufferDepthFormat(GLint source)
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
  if (type == GL_FLOAT)
  {
    return vtkTextureObject::Float32;
  }
  if (stencil > 0)
  {
    return DepthStencil;
  }
  return bits <= 16 ? vtkTextureObject::Fixed16
                    : (bits <= 24 ? vtkTextureObject::Fixed24 : vtkTextureObject::Fixed32);
}
}

bool tvOpenGLSceneDepth::Allocate(
  vtkOpenGLRenderWindow* window, int format, const int size[2], bool resolve)
{
  if (format == this->Format && this->Size[0] == size[0] && this->Size[1] == size[1] &&
    this->Texture->GetHandle() != 0 && this->Texture->GetContext() == window &&
    (!resolve || this->ResolveAttached))
  {
    return true;
  }
  this->ResolveAttached = false;
  this->Texture->ReleaseGraphicsResources(window);
  this->Texture->SetContext(window);
  // vtkTextureObject keeps the internal format and type of an earlier allocation: forget
  // them, so that the new format is the one allocated.
  this->Texture->SetInternalFormat(0);
  this->Texture->SetDataType(0);
  this->Texture->SetMinificationFilter(vtkTextureObject::Nearest);
  this->Texture->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  const bool ok = format == DepthStencil ? this->Texture->AllocateDepthStencil(size[0], size[1])
                                         : this->Texture->AllocateDepth(size[0], size[1], format);
  if (!ok)
  {
    this->Format = -1;
    return false;
  }
  this->Format = format;
  this->Size[0] = size[0];
  this->Size[1] = size[1];
  if (resolve)
  {
    vtkOpenGLState* state = window->GetState();
    this->ResolveFramebuffer->SetContext(window);
    state->PushDrawFramebufferBinding();
    this->ResolveFramebuffer->Bind(GL_DRAW_FRAMEBUFFER);
    // The framebuffer does not attach the same texture object again by itself, whose GL
    // texture is a new one now: detach it first.
    this->ResolveFramebuffer->RemoveDepthAttachment();
    this->ResolveFramebuffer->AddDepthAttachment(this->Texture);
    state->PopDrawFramebufferBinding();
    this->ResolveAttached = true;
  }
  return true;
}

bool tvOpenGLSceneDepth::Copy(
  vtkOpenGLRenderWindow* window, const int origin[2], const int size[2], std::string& error)
{
  vtkOpenGLState* state = window->GetState();
  GLint source = 0, samples = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &source);
  glGetIntegerv(GL_SAMPLE_BUFFERS, &samples);
  state->PushReadFramebufferBinding();
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<unsigned int>(source));
  const bool resolve = samples > 0;
  const int format = resolve ? ReadFramebufferDepthFormat(source) : vtkTextureObject::Float32;
  if (!this->Allocate(window, format, size, resolve))
  {
    state->PopReadFramebufferBinding();
    error = "allocating the copy of the scene's depth (" + std::to_string(size[0]) + " x " +
      std::to_string(size[1]) + ") failed";
    return false;
  }
  if (!resolve)
  {
    this->Texture->Activate();
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, origin[0], origin[1], size[0], size[1]);
    this->Texture->Deactivate();
  }
  else
  {
    state->PushDrawFramebufferBinding();
    this->ResolveFramebuffer->Bind(GL_DRAW_FRAMEBUFFER);
    state->vtkglBlitFramebuffer(origin[0], origin[1], origin[0] + size[0], origin[1] + size[1], 0,
      0, size[0], size[1], GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    state->PopDrawFramebufferBinding();
  }
  state->PopReadFramebufferBinding();
  return true;
}

void tvOpenGLSceneDepth::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Texture->ReleaseGraphicsResources(window);
  this->ResolveFramebuffer->ReleaseGraphicsResources(window);
  this->Format = -1;
  this->Size[0] = this->Size[1] = 0;
  this->ResolveAttached = false;
}
