// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLTransferFunction.h"

#include "vtkTetraTransferFunction.h"

#include "vtkOpenGLRenderWindow.h"
#include "vtkShaderProgram.h"

tvOpenGLTransferFunction::tvOpenGLTransferFunction() = default;
tvOpenGLTransferFunction::~tvOpenGLTransferFunction() = default;

bool tvOpenGLTransferFunction::Update(
  vtkOpenGLRenderWindow* window, const vtkTetraTransferFunction& tf, std::string& error)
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
    this->Scalars.IsReady())
  {
    return true;
  }
  if (n == 0)
  {
    this->NumNodes = 0;
    return true;
  }
  if (!this->Scalars.Upload(window, scalars, 1, "the transfer function's node scalars", error) ||
    !this->Values.Upload(window, values, 4, "the transfer function's node values", error))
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
    this->Scalars.Bind(program, "tvNodeScalar");
    this->Values.Bind(program, "tvNodeValue");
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
    this->Scalars.Unbind();
    this->Values.Unbind();
  }
}

void tvOpenGLTransferFunction::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Scalars.ReleaseGraphicsResources(window);
  this->Values.ReleaseGraphicsResources(window);
  this->LastScalars.clear();
  this->LastValues.clear();
  this->NumNodes = 0;
}
