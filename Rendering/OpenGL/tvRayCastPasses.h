// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvRayCastPasses.h
 * @brief  the GPU inputs and the per-frame passes of vtkOpenGLTetraRayCastMapper
 *
 * The ray caster's counterpart of tvCellProjectionResources: the mapper decides (limits,
 * modes, the camera, warnings) and this runs a frame (Weiler et al. 2003, "Hardware-based
 * ray casting for tetrahedral meshes"; the passes are described in
 * vtkOpenGLTetraRayCastMapper.h):
 * - inputs: the mesh with its neighbours and boundary faces (tvOpenGLMeshBuffers), the
 *   transfer function and integration tables, the boundary faces' BVH (tvBoundaryBVH.h, for
 *   the walk's own re-entry) and the per-tet visibility flags, as buffer textures;
 * - Render: the scene's depth copied (tvOpenGLSceneDepth), the entry pass, per boundary layer
 *   a walk and a peel pass (or one walk pass that re-enters from the BVH), the blend modes'
 *   resolve, the count of the rays past the step bound (and, for the one-pass walk, the most
 *   layers of a ray, by bisection on occlusion-query counts), then the float image blended
 *   over the window (tvOpenGLImageComposite) and, with isosurfaces, the depth of the opaque
 *   ones written into the window's depth buffer;
 * - Read: the last frame's colour or statistics target back on the host.
 * The float targets are tvRayCastTargets, the programs tvRayCastPrograms.
 */
#ifndef tvRayCastPasses_h
#define tvRayCastPasses_h

#include "tvBlendModes.h"
#include "tvCameraFrame.h"
#include "tvClipPlanes.h"
#include "tvIsoSurface.h"
#include "tvOpenGLBufferTexture.h"
#include "tvOpenGLImageComposite.h"
#include "tvOpenGLIntegrationTables.h"
#include "tvOpenGLMeshBuffers.h"
#include "tvOpenGLSceneDepth.h"
#include "tvOpenGLShading.h"
#include "tvOpenGLTransferFunction.h"
#include "tvRayCastPrograms.h"
#include "tvRayCastTargets.h"

#include "vtkNew.h"

#include <string>
#include <vector>

class vtkOpenGLRenderWindow;
class vtkOpenGLVertexArrayObject;
class vtkShaderProgram;
class vtkTetraMesh;
class vtkWindow;

/// What one frame of vtkOpenGLTetraRayCastMapper draws, decided by the mapper.
struct tvRayCastFrame
{
  vtkOpenGLRenderWindow* Window = nullptr;
  tvCameraFrame Camera; // in the mesh's shifted frame (Mesh.GetShift())
  tv::blend::Params Blend;
  tv::clip::Planes Clip;  // in the same frame
  tv::iso::Model Iso;     // isosurfaces (inactive: none; composite only)
  tv::shade::Model Shade; // volume shading, lights in the same frame (inactive: none)
  int IntegrationMode = 0;
  bool PointScalars = true;
  bool Overlaps = false;
  bool InShader = false; // every layer's entry from the BVH, in the walk itself
  bool EmptySpaceSkipping = true;
  double Termination = 1.0; // early ray termination (composite only)
  int MaxSteps = 0;
  int MaxLayers = 1;         // the layers past which LayerBoundHit is set
  long long LayerLimit = 1;  // the layers past which the image is cut
  int Width = 0, Height = 0; // the targets (half the viewport when reduced)
  int Origin[2] = { 0, 0 };  // the renderer's viewport in the window
  int Viewport[2] = { 0, 0 };
  bool Blending() const { return this->Blend.Mode != tv::blend::Composite; }
  bool Surfaces() const { return this->Iso.Active() && !this->Blending(); }
  bool Shaded() const { return this->Shade.Active && !this->Blending(); }
};

class tvRayCastPasses
{
public:
  tvRayCastPasses();
  ~tvRayCastPasses();

  tvOpenGLMeshBuffers Mesh; // uploaded with the neighbours and the boundary faces
  tvOpenGLTransferFunction TF;
  tvOpenGLIntegrationTables Tables;
  tvOpenGLShading Shading; // the normals, only while the volume is shaded

  /**
   * Upload the BVH of `mesh`'s boundary faces (after Mesh); HasBVH() is false, and a
   * placeholder is bound, when the tree does not fit the GPU layout or the buffer limit.
   */
  bool UploadBVH(vtkOpenGLRenderWindow* window, vtkTetraMesh* mesh, std::string& error);
  bool HasBVH() const { return this->HaveBVH; }

  /// Upload the per-tet visibility flags (1: the tet can contribute).
  bool UploadVisibility(
    vtkOpenGLRenderWindow* window, const std::vector<unsigned char>& visible, std::string& error);

  /// GPU bytes of the mesh, the BVH, the visibility flags and the normals (shading).
  size_t GetGPUBytes() const;

  /// What the passes found.
  struct Result
  {
    int Layers = 0;               // boundary layers walked (the most of any ray)
    bool LayerBoundHit = false;   // more than MaxLayers
    bool LayersTruncated = false; // layers left at LayerLimit
    long long StepBoundHits = 0;  // rays that hit the step bound or found no exit face
  };

  /// Size the targets and ready the programs for `frame`; false with `error`.
  bool Prepare(const tvRayCastFrame& frame, std::string& error);

  /**
   * Run the passes of `frame` (after Prepare) and blend the image over the framebuffer the
   * renderer draws into; the GL state and bindings are restored. False with `error`.
   */
  bool Render(const tvRayCastFrame& frame, Result& result, std::string& error);

  /**
   * The last frame's premultiplied colour (Color), or its per-pixel statistics (Statistics:
   * steps, integrated steps, summed length, backward steps), as GetWidth() x GetHeight() x 4
   * floats, row 0 at the bottom. False when no frame was drawn since the last release.
   */
  enum Target
  {
    Color,
    Statistics
  };
  bool Read(vtkOpenGLRenderWindow* window, Target target, std::vector<float>& values);
  int GetWidth() const { return this->Targets.Width; }
  int GetHeight() const { return this->Targets.Height; }

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  tvRayCastPasses(const tvRayCastPasses&) = delete;
  void operator=(const tvRayCastPasses&) = delete;

  void SetRayUniforms(vtkShaderProgram* program, const tvRayCastFrame& frame);
  bool DrawBoundaryFaces(const tvRayCastFrame& frame, bool peel, int stateIn);
  void WalkLayer(const tvRayCastFrame& frame, int in, int out);
  int WalkLayers(const tvRayCastFrame& frame, Result& result);
  int ResolveBlend(const tvRayCastFrame& frame, int in);
  long long CountPixels(const tvRayCastFrame& frame, int in, int above);
  void MeasureLayers(const tvRayCastFrame& frame, int in, Result& result);

  tvRayCastTargets Targets;
  tvRayCastPrograms Programs;
  tvOpenGLSceneDepth SceneDepth;
  tvOpenGLImageComposite Composite;
  tvOpenGLBufferTexture BVHNodes;   // 2 RGBA32F texels per node
  tvOpenGLBufferTexture BVHItems;   // R32I face codes in leaf order
  tvOpenGLBufferTexture BVHCorners; // 3 RGBA32F texels per item
  tvOpenGLBufferTexture Visible;    // R8 per tet
  bool HaveBVH = false;
  vtkNew<vtkOpenGLVertexArrayObject> EmptyVAO;
  unsigned int Query = 0;      // GL_ANY_SAMPLES_PASSED of the peel passes
  unsigned int CountQuery = 0; // GL_SAMPLES_PASSED of the counting pass
  int LastColor = -1;          // the targets of the last frame's result
};

#endif
