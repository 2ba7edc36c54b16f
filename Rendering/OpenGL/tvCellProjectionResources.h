// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCellProjectionResources.h
 * @brief  the GPU objects and passes of vtkOpenGLCellProjectionMapper
 *
 * - the visibility order as an R32I buffer texture (re-uploaded each frame,
 *   re-created only when its length changes);
 * - the RGBA32F target and a depth texture holding a copy of the scene's
 *   depth (the opaque geometry drawn before the volume);
 * - the projection pass (tvCellProjectionVS/FS: 12 attribute-less vertices
 *   per tet, faces dilated and kept on the exit face, depth clamp, back-to-front premultiplied
 *   blending), the readback of the float image, and the final blend onto the
 *   window with a full-screen quad;
 * - with isosurfaces only (Frame::Iso.Active()): the fragment shader variant
 *   with tvIsoSurfaceFS.glsl, an R32F second target that keeps the nearest
 *   opaque surface's window depth (MIN blending), and a depth-only quad
 *   (tvCellProjectionDepthFS) that writes it into the window's depth buffer.
 *   Without isovalues none of these is allocated or drawn.
 * - with the volume shaded only (Frame::Shade.Active, composite): the fragment shader
 *   variant with tvShadingFS.glsl and the normals buffer (tvOpenGLShading).
 * - with a blend mode other than composite only (Frame::Blend): an RGBA32F accumulator
 *   target that the projection pass (the fragment shader variant of that mode, the tets in
 *   any order) blends into with GL_MAX (maximum, minimum) or GL_FUNC_ADD (average,
 *   additive), and a full-screen pass (tvCellProjectionBlendFS) that maps it to colour into
 *   the float target, which is then read back and blended onto the window as in composite.
 * - with per-pixel layers only (Frame::Layers, meshes whose tets overlap): the projection
 *   pass draws the tets in any order into per-pixel fragment lists, and a resolve pass
 *   composites each pixel's layers in entry order into the float target
 *   (tvCellProjectionLayers); the rest is as in composite.
 */
#ifndef tvCellProjectionResources_h
#define tvCellProjectionResources_h

#include "tvBlendModes.h"
#include "tvCameraFrame.h"
#include "tvCellProjectionLayers.h"
#include "tvClipPlanes.h"
#include "tvIsoSurface.h"
#include "tvOpenGLBufferTexture.h"
#include "tvOpenGLImageComposite.h"
#include "tvOpenGLIntegrationTables.h"
#include "tvOpenGLMeshBuffers.h"
#include "tvOpenGLSceneDepth.h"
#include "tvOpenGLShading.h"
#include "tvOpenGLTransferFunction.h"

#include "vtkNew.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

class vtkOpenGLFramebufferObject;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkOpenGLState;
class vtkOpenGLVertexArrayObject;
class vtkTextureObject;
class vtkWindow;

class tvCellProjectionResources
{
public:
  tvCellProjectionResources();
  ~tvCellProjectionResources();

  tvOpenGLMeshBuffers Mesh;
  tvOpenGLTransferFunction TF;
  tvOpenGLIntegrationTables Tables;
  tvOpenGLShading Shading;    // the normals, only while the volume is shaded
  std::vector<int32_t> Order; // back to front, tet ids

  /// Per-tet colour and attenuation for categorical cell data (empty: not categorical).
  std::vector<float> CellColors;
  /// Call after CellColors changed.
  void CellColorsModified() { this->CellColorsDirty = true; }

  /// One frame: the camera, the viewport and what is drawn.
  struct Frame
  {
    tvCameraFrame Camera;    // in the mesh's shifted frame (Mesh.GetShift())
    int Origin[2];           // renderer's lower-left pixel in the window
    int Size[2];             // renderer's size in pixels
    int Mode;                // integration mode
    tv::iso::Model Iso;      // isosurfaces (inactive: none)
    tv::clip::Planes Clip;   // clipping planes in eye space (none: no clipping)
    tv::blend::Params Blend; // blend mode (composite: back-to-front Order)
    bool Layers = false;     // composite through per-pixel layers (Order in any order)
    tv::shade::Model Shade;  // volume shading, lights in the mesh's frame (inactive: none)
    double EyeToMesh[9];     // row-major: an eye-space direction into the mesh's frame
  };

  /**
   * Copy the scene's depth, draw Order into the float target, read it back
   * into `capture` when non-null, and blend it onto the current framebuffer.
   */
  bool Render(vtkOpenGLRenderWindow* window, const Frame& frame, std::vector<float>* capture,
    std::string& error);

  void ReleaseGraphicsResources(vtkWindow* window);

  /// GPU bytes of the order buffer.
  size_t GetOrderBytes() const { return this->OrderTexels.GetBytes(); }
  /// GPU bytes of the categorical colours (16 per tet when in use).
  size_t GetCellColorBytes() const { return this->CellColorBytes; }

  /// The per-pixel layers of overlapping meshes (Frame::Layers).
  tvCellProjectionLayers Layers;

private:
  tvCellProjectionResources(const tvCellProjectionResources&) = delete;
  void operator=(const tvCellProjectionResources&) = delete;

  bool UploadOrder(vtkOpenGLRenderWindow* window, std::string& error);
  bool UploadCellColors(vtkOpenGLRenderWindow* window, std::string& error);
  bool EnsureTargets(
    vtkOpenGLRenderWindow* window, const int size[2], bool isoDepth, std::string& error);
  bool Project(vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error);
  bool WriteIsoDepth(vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error);
  bool EnsureAccumulator(vtkOpenGLRenderWindow* window, const int size[2], std::string& error);
  void SetProjectionBlending(vtkOpenGLState* state, const Frame& frame);
  bool ResolveBlend(vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error);
  const std::string& FragmentSource(const Frame& frame);

  tvOpenGLBufferTexture OrderTexels;
  tvOpenGLBufferTexture CellColorTexels;
  bool CellColorsDirty = true;
  size_t CellColorBytes = 0;
  vtkNew<vtkOpenGLFramebufferObject> Framebuffer;
  vtkNew<vtkTextureObject> Color;
  tvOpenGLSceneDepth SceneDepth;
  tvOpenGLImageComposite Composite;
  int TargetSize[2] = { 0, 0 };
  vtkNew<vtkTextureObject> IsoDepth; // R32F, nearest opaque isosurface (isovalues only)
  bool IsoDepthAttached = false;
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  std::unique_ptr<vtkOpenGLQuadHelper> DepthQuad;
  std::string VS;
  std::string FS;             // plain composite; the base of the blend modes'
  std::string FSComposite[8]; // composite: + 1 with isosurfaces, + 2 with shading, + 4 through
                              // per-pixel layers (Layers)
  std::string FSBlend[tv::blend::NumberOfModes]; // the variants of the other blend modes
  vtkNew<vtkOpenGLFramebufferObject> BlendFramebuffer;
  vtkNew<vtkTextureObject> Accumulator; // RGBA32F, blend modes other than composite only
  int AccumulatorSize[2] = { 0, 0 };
  std::unique_ptr<vtkOpenGLQuadHelper> BlendQuad; // tvCellProjectionBlendFS for BlendQuadMode
  int BlendQuadMode = tv::blend::Composite;
};

#endif
