// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLMeshBuffers.h
 * @brief  the GPU-resident copy of a vtkTetraMesh, shared by the GPU mappers
 *
 * One declared layout (tvGPULayout.h, mirrored in shaders/tvMesh.glsl), as
 * buffer textures:
 *   tvPoints     RGBA32F per point: x, y, z (shifted by GetShift()), point scalar
 *   tvTets       RGBA32I per tet: the 4 point ids (positively oriented)
 *   tvNeighbors  RGBA32I per tet: the tet across face f (opposite vertex f), -1 on the boundary
 *                (uploaded only when asked: the ray caster needs it, cell projection does not)
 *   tvCellScalars R32F per tet (only for cell scalars)
 *   tvBoundaryFaces R32I per boundary face: tet * 4 + face (with the neighbours; the entry
 *                and peel passes of the ray caster rasterize them)
 * Coordinates are stored relative to the mesh's centre (GetShift) so that a
 * mesh far from the origin keeps its float precision; shaders work in that
 * shifted frame. Uploads happen only when the mesh (or its scalars) changed.
 * The limits of the GL (GL_MAX_TEXTURE_BUFFER_SIZE) are checked before any
 * upload and reported with the counts that exceed them.
 */
#ifndef tvOpenGLMeshBuffers_h
#define tvOpenGLMeshBuffers_h

#include "tvOpenGLBufferTexture.h"

#include "vtkType.h"

#include <string>

class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTetraMesh;
class vtkWindow;

class tvOpenGLMeshBuffers
{
public:
  tvOpenGLMeshBuffers();
  ~tvOpenGLMeshBuffers();

  /**
   * Upload the mesh when it changed since the last call (its MTime), with the
   * neighbour table and the boundary faces (what a walk through the mesh needs) when
   * withNeighbors. Returns false and sets `error` when the mesh exceeds the GL's
   * buffer-texture limit or an upload failed.
   */
  bool Update(
    vtkOpenGLRenderWindow* window, vtkTetraMesh* mesh, bool withNeighbors, std::string& error);

  /// Activate the textures and set tvPoints, tvTets, tvNeighbors, tvCellScalars,
  /// tvUseCellScalars on the bound program, and tvBoundaryFaces where the program uses it.
  void Bind(vtkShaderProgram* program);
  void Unbind();

  void ReleaseGraphicsResources(vtkWindow* window);

  /// The offset subtracted from every point (the mesh centre).
  const double* GetShift() const { return this->Shift; }

  /// GPU bytes allocated for the mesh (all buffers).
  size_t GetGPUBytes() const { return this->Bytes; }

  /// The boundary faces uploaded with the neighbours (0 without them).
  long long GetNumberOfBoundaryFaces() const { return this->BoundaryFaceCount; }

  /// The GL's largest buffer texture, in texels.
  static long long GetMaxTextureBufferSize();

private:
  tvOpenGLMeshBuffers(const tvOpenGLMeshBuffers&) = delete;
  void operator=(const tvOpenGLMeshBuffers&) = delete;

  bool UploadTopology(
    vtkOpenGLRenderWindow* window, vtkTetraMesh* mesh, bool withNeighbors, std::string& error);

  tvOpenGLBufferTexture Points;
  tvOpenGLBufferTexture Tets;
  tvOpenGLBufferTexture Neighbors;
  tvOpenGLBufferTexture CellScalarTexels;
  tvOpenGLBufferTexture BoundaryFaces;
  long long BoundaryFaceCount = 0;
  bool BindsBoundaryFaces = false; // the bound program uses tvBoundaryFaces
  vtkTetraMesh* LastMesh = nullptr;
  vtkMTimeType LastMeshTime = 0;     // the points and scalars (vtkTetraMesh::GetBuildTime)
  vtkMTimeType LastTopologyTime = 0; // the tets and neighbours (GetTopologyTime)
  size_t TopologyBytes = 0;
  bool HaveNeighbors = false;
  bool CellScalars = false;
  double Shift[3] = { 0, 0, 0 };
  size_t Bytes = 0;
};

#endif
