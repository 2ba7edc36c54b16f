// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLTransferFunction.h"

#include "vtkTetraTransferFunction.h"

#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

tvOpenGLTransferFunction::tvOpenGLTransferFunction() = default;
tvOpenGLTransferFunction::~tvOpenGLTransferFunction() = default;

bool tvOpenGLTransferFunction::Update(vtkOpenGLRenderWindow* window, const vtkTetraTransferFunction& tf)
{
  const int n = tf.GetNumberOfNodes();
  std::vector<float> scalars(n), values(4 * n);
  for (int i = 0; i < n; ++i)
  {
    scalars[i] = static_cast<float>(tf.GetNodeScalars()[i]);
    for (int c = 0; c < 3; ++c)
    {
      values[4 * i + c] = static_cast<float>(tf.GetNodeColors()[3 * i + c]);
    }
    values[4 * i + 3] = static_cast<float>(tf.GetNodeAttenuations()[i]);
  }
  this->ClampLow = tf.GetClampLow() ? 1 : 0;
  this->ClampHigh = tf.GetClampHigh() ? 1 : 0;
  if (n == this->NumNodes && scalars == this->LastScalars && values == this->LastValues &&
    this->ScalarTexture->GetHandle() != 0)
  {
    return true;
  }
  if (n == 0)
  {
    this->NumNodes = 0;
    return true;
  }
  this->ScalarTexture->SetContext(window);
  this->ValueTexture->SetContext(window);
  if (!this->ScalarBuffer->Upload(scalars, vtkOpenGLBufferObject::TextureBuffer) ||
    !this->ValueBuffer->Upload(values, vtkOpenGLBufferObject::TextureBuffer))
  {
    return false;
  }
  if (!this->ScalarTexture->CreateTextureBuffer(n, 1, VTK_FLOAT, this->ScalarBuffer) ||
    !this->ValueTexture->CreateTextureBuffer(n, 4, VTK_FLOAT, this->ValueBuffer))
  {
    return false;
  }
  this->LastScalars.swap(scalars);
  this->LastValues.swap(values);
  this->NumNodes = n;
  this->Bytes = static_cast<size_t>(n) * 5 * sizeof(float);
  return true;
}

void tvOpenGLTransferFunction::Bind(vtkShaderProgram* program, int integrationMode)
{
  if (this->NumNodes > 0)
  {
    this->ScalarTexture->Activate();
    this->ValueTexture->Activate();
    program->SetUniformi("tvNodeScalar", this->ScalarTexture->GetTextureUnit());
    program->SetUniformi("tvNodeValue", this->ValueTexture->GetTextureUnit());
  }
  program->SetUniformi("tvNumNodes", this->NumNodes);
  program->SetUniformi("tvClampLow", this->ClampLow);
  program->SetUniformi("tvClampHigh", this->ClampHigh);
  program->SetUniformi("tvIntegrationMode", integrationMode);
}

void tvOpenGLTransferFunction::Unbind()
{
  if (this->NumNodes > 0)
  {
    this->ScalarTexture->Deactivate();
    this->ValueTexture->Deactivate();
  }
}

void tvOpenGLTransferFunction::ReleaseGraphicsResources(vtkWindow* window)
{
  this->ScalarTexture->ReleaseGraphicsResources(window);
  this->ValueTexture->ReleaseGraphicsResources(window);
  this->ScalarBuffer->ReleaseGraphicsResources();
  this->ValueBuffer->ReleaseGraphicsResources();
  this->LastScalars.clear();
  this->LastValues.clear();
  this->NumNodes = 0;
}
