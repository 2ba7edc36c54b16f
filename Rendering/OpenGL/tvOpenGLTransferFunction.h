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

#include "tvOpenGLBufferTexture.h"

#include <string>
#include <vector>

class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTetraTransferFunction;
class vtkWindow;

class tvOpenGLTransferFunction
{
public:
  tvOpenGLTransferFunction();
  ~tvOpenGLTransferFunction();

  /// Upload when the nodes differ from the last upload; false with `error` on a GL failure.
  bool Update(
    vtkOpenGLRenderWindow* window, const vtkTetraTransferFunction& tf, std::string& error);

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

  tvOpenGLBufferTexture Scalars;
  tvOpenGLBufferTexture Values;
  std::vector<float> LastScalars;
  std::vector<float> LastValues;
  int NumNodes = 0;
  int ClampLow = 1;
  int ClampHigh = 1;
  size_t Bytes = 0;
};

#endif
