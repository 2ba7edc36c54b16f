// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLBufferTexture.h"

#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

tvOpenGLBufferTexture::tvOpenGLBufferTexture() = default;
tvOpenGLBufferTexture::~tvOpenGLBufferTexture() = default;

namespace
{
// The sized internal format and the pixel format of a buffer texture of `components` values.
void Formats(int vtkType, int components, unsigned int& internal, unsigned int& format)
{
  static const unsigned int floats[4] = { GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F };
  static const unsigned int ints[4] = { GL_R32I, GL_RG32I, GL_RGB32I, GL_RGBA32I };
  static const unsigned int floatFormats[4] = { GL_RED, GL_RG, GL_RGB, GL_RGBA };
  static const unsigned int intFormats[4] = { GL_RED_INTEGER, GL_RG_INTEGER, GL_RGB_INTEGER,
    GL_RGBA_INTEGER };
  const int c = components - 1;
  if (vtkType == VTK_INT)
  {
    internal = ints[c];
    format = intFormats[c];
  }
  else if (vtkType == VTK_UNSIGNED_CHAR)
  {
    internal = GL_R8;
    format = GL_RED;
  }
  else
  {
    internal = floats[c];
    format = floatFormats[c];
  }
}
}

bool tvOpenGLBufferTexture::Upload(vtkOpenGLRenderWindow* window, const float* data, size_t texels,
  int components, const char* what, std::string& error)
{
  return this->Finish(window, data, texels, components, VTK_FLOAT, sizeof(float), what, error);
}

bool tvOpenGLBufferTexture::Upload(vtkOpenGLRenderWindow* window, const int32_t* data,
  size_t texels, int components, const char* what, std::string& error)
{
  return this->Finish(window, data, texels, components, VTK_INT, sizeof(int32_t), what, error);
}

bool tvOpenGLBufferTexture::Upload(vtkOpenGLRenderWindow* window, const unsigned char* data,
  size_t texels, const char* what, std::string& error)
{
  return this->Finish(window, data, texels, 1, VTK_UNSIGNED_CHAR, 1, what, error);
}

bool tvOpenGLBufferTexture::Finish(vtkOpenGLRenderWindow* window, const void* data, size_t texels,
  int components, int vtkType, size_t valueBytes, const char* what, std::string& error)
{
  const size_t bytes = texels * components * valueBytes;
  bool ok = this->Buffer->Upload(
    static_cast<const unsigned char*>(data), bytes, vtkOpenGLBufferObject::TextureBuffer);
  if (ok &&
    (this->Texture->GetHandle() == 0 || this->Texture->GetContext() != window ||
      this->Texels != texels || this->Components != components || this->Type != vtkType))
  {
    unsigned int internal = 0, format = 0;
    Formats(vtkType, components, internal, format);
    this->Texture->SetContext(window);
    this->Texture->SetInternalFormat(internal);
    this->Texture->SetFormat(format);
    this->Texture->SetDataType(vtkType == VTK_INT ? GL_INT
        : vtkType == VTK_UNSIGNED_CHAR            ? GL_UNSIGNED_BYTE
                                                  : GL_FLOAT);
    ok = this->Texture->CreateTextureBuffer(
      static_cast<unsigned int>(texels), components, vtkType, this->Buffer);
  }
  if (!ok)
  {
    error = std::string("uploading ") + what + " failed";
    this->Texels = 0;
    return false;
  }
  this->Texels = texels;
  this->Components = components;
  this->Type = vtkType;
  this->Bytes = bytes;
  return true;
}

void tvOpenGLBufferTexture::Bind(vtkShaderProgram* program, const char* name)
{
  this->Texture->Activate();
  program->SetUniformi(name, this->Texture->GetTextureUnit());
}

void tvOpenGLBufferTexture::Unbind()
{
  this->Texture->Deactivate();
}

bool tvOpenGLBufferTexture::IsReady()
{
  return this->Texture->GetHandle() != 0 && this->Texels > 0;
}

void tvOpenGLBufferTexture::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Texture->ReleaseGraphicsResources(window);
  this->Buffer->ReleaseGraphicsResources();
  this->Texels = 0;
  this->Bytes = 0;
}
