// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLTransferFunction.h
 * @brief  GPU copy of a vtkTetraTransferFunction for shaders/tvIntegration.glsl
 *
 * Shared by the cell-projection and ray-casting mappers: uploads the node
 * scalars (R32F) and node colour + attenuation (RGBA32F) as buffer textures,
 * re-uploading only when the transfer function's nodes changed, and binds
 * them with the uniforms tvIntegration.glsl declares. Tables of the
 * PreIntegrated and PartialPreIntegrated modes are bound by their owners.
 */
#ifndef tvOpenGLTransferFunction_h
#define tvOpenGLTransferFunction_h

#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include <vector>

class vtkOpenGLBufferObject;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTetraTransferFunction;
class vtkTextureObject;
class vtkWindow;

class tvOpenGLTransferFunction
{
public:
  tvOpenGLTransferFunction();
  ~tvOpenGLTransferFunction();

  /// Upload when the nodes differ from the last upload; returns false on a GL failure.
  bool Update(vtkOpenGLRenderWindow* window, const vtkTetraTransferFunction& tf);

  /// Activate the textures and set tvNodeScalar, tvNodeValue, tvNumNodes, tvClamp*,
  /// tvIntegrationMode on the bound program.
  void Bind(vtkShaderProgram* program, int integrationMode);
  void Unbind();

  void ReleaseGraphicsResources(vtkWindow* window);

  /// GPU bytes of the node buffers.
  size_t GetGPUBytes() const { return this->Bytes; }

private:
  tvOpenGLTransferFunction(const tvOpenGLTransferFunction&) = delete;
  void operator=(const tvOpenGLTransferFunction&) = delete;

  vtkNew<vtkOpenGLBufferObject> ScalarBuffer;
  vtkNew<vtkOpenGLBufferObject> ValueBuffer;
  vtkNew<vtkTextureObject> ScalarTexture;
  vtkNew<vtkTextureObject> ValueTexture;
  std::vector<float> LastScalars;
  std::vector<float> LastValues;
  int NumNodes = 0;
  int ClampLow = 1;
  int ClampHigh = 1;
  size_t Bytes = 0;
};

#endif
