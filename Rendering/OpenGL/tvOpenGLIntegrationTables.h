// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLIntegrationTables.h
 * @brief  GPU copies of the PreIntegrated and PartialPreIntegrated tables for tvIntegration.glsl
 *
 * Shared by the GPU mappers. The psi table (vtkPartialPreIntegrationTable,
 * TF independent, R32F 2D texture) is uploaded once per context; the
 * (s_f, s_b, l) table (vtkPreIntegrationTable, RGBA32F 3D texture) is rebuilt
 * and re-uploaded only when the transfer function, scalar range or longest
 * segment changed, and only while the PreIntegrated mode is in use (a 2^3
 * placeholder otherwise, so that both samplers always have a texture of their
 * type). Both are sampled with linear filtering at texel centres, which is
 * what the tables' CPU Lookup/Psi reproduce.
 *
 * A program using them is composed with ComposeShader(), which inserts the
 * defines of tvModes.h (tvShaderDefines.h), and tvMesh.glsl and tvIntegration.glsl at
 * the markers //TV::Mesh and //TV::Integration.
 */
#ifndef tvOpenGLIntegrationTables_h
#define tvOpenGLIntegrationTables_h

#include "vtkNew.h"
#include "vtkTetraVolumeOpenGLModule.h" // for export macro
#include "vtkType.h"

#include <string>

class vtkOpenGLRenderWindow;
class vtkPreIntegrationTable;
class vtkShaderProgram;
class vtkTetraTransferFunction;
class vtkTextureObject;
class vtkWindow;

class VTKTETRAVOLUMEOPENGL_EXPORT tvOpenGLIntegrationTables
{
public:
  tvOpenGLIntegrationTables();
  ~tvOpenGLIntegrationTables();

  /**
   * Make the textures current for `mode` (tv::integration::Mode, tvModes.h).
   * Returns false with `error` on a failure.
   */
  bool Update(vtkOpenGLRenderWindow* window, int mode, vtkTetraTransferFunction* tf,
    const double scalarRange[2], double maxLength, std::string& error);

  /// Activate both textures and set tvPreIntTable, tvPreIntRange, tvPsiTable.
  void Bind(vtkShaderProgram* program);
  void Unbind();

  void ReleaseGraphicsResources(vtkWindow* window);

  /// The CPU table (its resolution, build time, build count).
  vtkPreIntegrationTable* GetPreIntegrationTable() const { return this->PreInt; }
  /// Whether the last Update rebuilt the (s_f, s_b, l) table.
  bool GetLastUpdateRebuilt() const { return this->Rebuilt; }
  /// GPU bytes of both tables.
  size_t GetGPUBytes() const { return this->PreIntBytes + this->PsiBytes; }

  /// `source` with the defines of tvModes.h, and //TV::Mesh and //TV::Integration replaced by
  /// the shared GLSL.
  static std::string ComposeShader(const std::string& source);

private:
  tvOpenGLIntegrationTables(const tvOpenGLIntegrationTables&) = delete;
  void operator=(const tvOpenGLIntegrationTables&) = delete;

  vtkNew<vtkPreIntegrationTable> PreInt;
  vtkNew<vtkTextureObject> PreIntTexture;
  vtkNew<vtkTextureObject> PsiTexture;
  vtkMTimeType UploadedTableTime = 0;
  bool Placeholder = false;
  bool Rebuilt = false;
  size_t PreIntBytes = 0;
  size_t PsiBytes = 0;
};

#endif
