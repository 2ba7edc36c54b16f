// SPDX-License-Identifier: BSD-3-Clause
#include "tvRayCastTargets.h"

#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

tvRayCastTargets::tvRayCastTargets() = default;
tvRayCastTargets::~tvRayCastTargets() = default;

namespace
{
bool AllocateFloat(vtkOpenGLRenderWindow* window, vtkTextureObject* t, int w, int h, int comps)
{
  t->SetContext(window);
  if (t->GetHandle() != 0 && static_cast<int>(t->GetWidth()) == w &&
    static_cast<int>(t->GetHeight()) == h)
  {
    return true;
  }
  t->ReleaseGraphicsResources(window);
  t->SetContext(window);
  t->SetInternalFormat(comps == 4 ? GL_RGBA32F : GL_R32F);
  t->SetFormat(comps == 4 ? GL_RGBA : GL_RED);
  t->SetDataType(GL_FLOAT);
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  return t->Allocate2D(w, h, comps, VTK_FLOAT);
}

bool AllocateDepth(vtkOpenGLRenderWindow* window, vtkTextureObject* t, int w, int h)
{
  t->SetContext(window);
  if (t->GetHandle() != 0 && static_cast<int>(t->GetWidth()) == w &&
    static_cast<int>(t->GetHeight()) == h)
  {
    return true;
  }
  t->ReleaseGraphicsResources(window);
  t->SetContext(window);
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  return t->AllocateDepth(w, h, vtkTextureObject::Float32);
}
}

bool tvRayCastTargets::Resize(vtkOpenGLRenderWindow* window, int w, int h)
{
  bool ok = AllocateFloat(window, this->Entry, w, h, 4) &&
    AllocateDepth(window, this->EntryDepth, w, h) &&
    AllocateFloat(window, this->Scratch, w, h, 1);
  for (int i = 0; i < 2 && ok; ++i)
  {
    ok = AllocateFloat(window, this->Color[i], w, h, 4) &&
      AllocateFloat(window, this->State[i], w, h, 4) && AllocateFloat(window, this->Stats[i], w, h, 4);
  }
  this->FBO->SetContext(window);
  this->OpaqueDepth->SetContext(window);
  this->Width = w;
  this->Height = h;
  return ok;
}

void tvRayCastTargets::CopyOpaqueDepth(int x, int y, int w, int h)
{
  // A depth blit needs the same format on both sides: match the current target's depth.
  GLint draw = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(draw));
  const GLenum att = draw ? GL_DEPTH_ATTACHMENT : GL_DEPTH;
  GLint bits = 0, stencil = 0, type = 0;
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, att, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &bits);
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, att, GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &stencil);
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, att, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &type);
  int format = type == GL_FLOAT ? vtkTextureObject::Float32
    : bits >= 32               ? vtkTextureObject::Fixed32
    : bits >= 24               ? vtkTextureObject::Fixed24
                               : vtkTextureObject::Fixed16;
  if (stencil > 0)
  {
    format = -1; // packed depth-stencil
  }
  vtkTextureObject* t = this->OpaqueDepth;
  if (format != this->OpaqueDepthFormat || static_cast<int>(t->GetWidth()) != w ||
    static_cast<int>(t->GetHeight()) != h)
  {
    vtkOpenGLRenderWindow* window = t->GetContext();
    t->ReleaseGraphicsResources(window);
    t->SetContext(window);
    t->SetMinificationFilter(vtkTextureObject::Nearest);
    t->SetMagnificationFilter(vtkTextureObject::Nearest);
    if (format < 0)
    {
      t->AllocateDepthStencil(w, h);
    }
    else
    {
      t->AllocateDepth(w, h, format);
    }
    this->OpaqueDepthFormat = format;
  }
  if (this->CopyFBO == 0)
  {
    glGenFramebuffers(1, &this->CopyFBO);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(draw));
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, this->CopyFBO);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, format < 0 ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT,
    GL_TEXTURE_2D, t->GetHandle(), 0);
  glDrawBuffer(GL_NONE);
  glBlitFramebuffer(x, y, x + w, y + h, 0, 0, w, h,
    GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw));
}

void tvRayCastTargets::BindEntry()
{
  this->FBO->Bind();
  this->FBO->RemoveColorAttachments(3);
  this->FBO->AddColorAttachment(0, this->Entry);
  this->FBO->AddDepthAttachment(this->EntryDepth);
  this->FBO->ActivateDrawBuffers(1);
}

void tvRayCastTargets::BindWalk(int out)
{
  this->FBO->Bind();
  this->FBO->RemoveDepthAttachment();
  this->FBO->AddColorAttachment(0, this->Color[out]);
  this->FBO->AddColorAttachment(1, this->State[out]);
  this->FBO->AddColorAttachment(2, this->Stats[out]);
  this->FBO->ActivateDrawBuffers(3);
}

void tvRayCastTargets::BindCount()
{
  this->FBO->Bind();
  this->FBO->RemoveColorAttachments(3);
  this->FBO->RemoveDepthAttachment();
  this->FBO->AddColorAttachment(0, this->Scratch);
  this->FBO->ActivateDrawBuffers(1);
}

void tvRayCastTargets::Unbind()
{
  this->FBO->UnBind();
}

void tvRayCastTargets::Read(vtkTextureObject* tex, float* rgba)
{
  this->FBO->Bind();
  this->FBO->RemoveColorAttachments(3);
  this->FBO->AddColorAttachment(0, tex);
  this->FBO->ActivateReadBuffer(0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, this->Width, this->Height, GL_RGBA, GL_FLOAT, rgba);
}

void tvRayCastTargets::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->CopyFBO != 0)
  {
    glDeleteFramebuffers(1, &this->CopyFBO);
    this->CopyFBO = 0;
  }
  this->OpaqueDepthFormat = -2;
  this->FBO->ReleaseGraphicsResources(window);
  for (vtkTextureObject* t : { this->Entry.Get(), this->EntryDepth.Get(), this->Color[0].Get(),
         this->Color[1].Get(), this->State[0].Get(), this->State[1].Get(), this->Stats[0].Get(),
         this->Stats[1].Get(), this->OpaqueDepth.Get(), this->Scratch.Get() })
  {
    t->ReleaseGraphicsResources(window);
  }
  this->Width = this->Height = 0;
}
