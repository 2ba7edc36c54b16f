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
// True when `t` already holds a w x h texture of `window`; else it is released and set up
// for nearest, clamped sampling, to be allocated.
bool Reuse(vtkOpenGLRenderWindow* window, vtkTextureObject* t, int w, int h)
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
  return false;
}

bool AllocateFloat(vtkOpenGLRenderWindow* window, vtkTextureObject* t, int w, int h, int comps)
{
  if (Reuse(window, t, w, h))
  {
    return true;
  }
  t->SetInternalFormat(comps == 4 ? GL_RGBA32F : GL_R32F);
  t->SetFormat(comps == 4 ? GL_RGBA : GL_RED);
  t->SetDataType(GL_FLOAT);
  return t->Allocate2D(w, h, comps, VTK_FLOAT);
}

bool AllocateDepth(vtkOpenGLRenderWindow* window, vtkTextureObject* t, int w, int h)
{
  return Reuse(window, t, w, h) || t->AllocateDepth(w, h, vtkTextureObject::Float32);
}
}

bool tvRayCastTargets::Resize(vtkOpenGLRenderWindow* window, int w, int h)
{
  bool ok = AllocateFloat(window, this->Entry, w, h, 4) &&
    AllocateDepth(window, this->EntryDepth, w, h) && AllocateFloat(window, this->Scratch, w, h, 1);
  for (int i = 0; i < 2 && ok; ++i)
  {
    ok = AllocateFloat(window, this->Color[i], w, h, 4) &&
      AllocateFloat(window, this->State[i], w, h, 4) &&
      AllocateFloat(window, this->Stats[i], w, h, 4);
  }
  this->FBO->SetContext(window);
  this->Width = w;
  this->Height = h;
  return ok;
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

void tvRayCastTargets::ReleaseGraphicsResources(vtkWindow* window)
{
  this->FBO->ReleaseGraphicsResources(window);
  for (vtkTextureObject* t : { this->Entry.Get(), this->EntryDepth.Get(), this->Color[0].Get(),
         this->Color[1].Get(), this->State[0].Get(), this->State[1].Get(), this->Stats[0].Get(),
         this->Stats[1].Get(), this->Scratch.Get() })
  {
    t->ReleaseGraphicsResources(window);
  }
  this->Width = this->Height = 0;
}
