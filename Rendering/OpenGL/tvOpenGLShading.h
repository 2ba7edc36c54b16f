// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLShading.h
 * @brief  the volume shading of the GPU mappers (shaders/tvShadingFS.glsl): its normals
 *         buffer and its uniforms
 *
 * Both GPU mappers compose their fragment shader with tvShadingFS.glsl (at the
 * "//TV::Shading" marker) when the volume property shades (tv::shade::Model::Active, composite
 * only), upload the normals here and set the uniforms here. The model is tvShading.h's, the
 * one the reference and the CPU ray caster use (Blinn 1977, Levoy 1988):
 * - tvNormals (tvGPULayout.h's GPUNormal, RGBA32F), allocated only while Shade is on: flat
 *   normals (nearest interpolation) one texel per tet, vtkTetraMesh::GetTetGradient; smooth
 *   (linear) one per point, tv::shade::VertexGradients. Re-uploaded when the mesh's points or
 *   scalars change or the interpolation switches; released when shading goes off.
 * - the lights (at most tv::shade::MaxLights) in the mesh's frame, where the normals are;
 *   `rayToNormals` maps a direction of the pass's rays into that frame (the identity for the
 *   ray caster, whose rays are in the mesh's frame; eye to mesh for cell projection).
 */
#ifndef tvOpenGLShading_h
#define tvOpenGLShading_h

#include "tvOpenGLBufferTexture.h"
#include "tvShading.h"

#include "vtkType.h"

#include <string>

class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTetraMesh;
class vtkWindow;

class tvOpenGLShading
{
public:
  /// The GLSL of shaders/tvShadingFS.glsl with TV_MAX_LIGHTS.
  static std::string Glsl();

  /// Substitute the chunk at "//TV::Shading" in `source` when `on` (nothing otherwise).
  static void Compose(std::string& source, bool on);

  /**
   * Upload the normals of `mesh` for `model` (flat or smooth) when they changed; release them
   * when the model is inactive. False with `error` when the upload fails.
   */
  bool Update(vtkOpenGLRenderWindow* window, const vtkTetraMesh* mesh,
    const tv::shade::Model& model, std::string& error);

  /// Bind tvNormals and set the uniforms of `model` (rayToNormals: row-major 3x3).
  void Bind(vtkShaderProgram* program, const tv::shade::Model& model, const double rayToNormals[9]);
  void Unbind();

  /// GPU bytes of the normals (0 while shading is off).
  size_t GetBytes() const { return this->Normals.GetBytes(); }

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  tvOpenGLBufferTexture Normals;
  const vtkTetraMesh* Mesh = nullptr; // what Normals holds
  vtkMTimeType MeshTime = 0;
  bool Smooth = false;
  bool Bound = false;
};

#endif
