// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOpenGLTetraRayCastMapper
 * @brief   GPU ray casting through the face adjacency of a tetrahedral mesh
 *
 * Weiler, Kraus, Merz and Ertl 2003, "Hardware-based ray casting for
 * tetrahedral meshes", with the compact data of Espinha and Celes 2005: the
 * mesh stays on the GPU as 4 point ids and 4 neighbours per tet plus one
 * position and scalar per point (tvOpenGLMeshBuffers, ~35 bytes per tet on
 * the grids), and every pixel's ray walks it in a fragment shader:
 *
 * 1. Entry: the boundary faces are rasterized (both orientations, depth test
 *    on the ray parameter) into a float target holding the nearest crossing
 *    (tet, face, t). A back face nearest means the pixel's near-plane point is
 *    inside the mesh (camera inside): the walk first goes backwards from that
 *    face to the tet holding the near-plane point, so every pixel starts in
 *    the right tet without a CPU locator, whatever the mesh's shape.
 * 2. Walk: one full-screen pass; each ray finds its exit face (smallest
 *    crossing over the faces it leaves through, planes computed identically
 *    in both tets of a face), integrates the segment with the chosen mode
 *    (tvIntegration.glsl, Exact by default), composites front to back in
 *    float and steps to the neighbour; it stops at the boundary, at alpha >=
 *    EarlyTerminationAlpha, at the far plane or at the depth of opaque
 *    geometry, or at MaxStepsPerRay (counted: GetStepBoundHits()). Tets the
 *    transfer function makes fully transparent cost one step, no integration.
 * 3. Re-entry (non-convex meshes): depth peeling of the boundary faces; the
 *    front faces strictly behind each ray's exit are rasterized, the nearest
 *    kept, and the walk continues from there with the accumulated colour
 *    (ping-pong float targets), until an occlusion query finds no pixel with
 *    a further layer. The layer bound: a frame whose rays cross more than
 *    MaxLayers boundary layers is not cut short; peeling goes on in further
 *    passes (GetLayerBoundHit() true, a warning once) until no pixel has a
 *    layer left. Every pass takes a boundary face per pixel strictly after
 *    the last in the peel's order, so the passes are bounded by the boundary
 *    faces + 1 and by HardLayerLimit (4096); only there is the image cut
 *    (GetLayersTruncated(), a warning, and vtkTetraVolumeMapper falls back
 *    to cell projection on the next frame).
 *
 * Overlapping tets (vtkTetraMesh::HasOverlaps(): folded faces of a deformed
 * mesh, or AssumeOverlaps): the answer is the union of the tets with
 * multiplicity, every tet its own medium (vtkTetraReferenceRenderer). The
 * mesh does not connect the two tets of a folded face (both sides are
 * boundary), so a walk never steps into a tet the ray does not enter, which
 * integrated the neighbour over a span outside it (the brighter pixels of
 * overlapping tets); and the peel goes in the order rays enter the layers
 * (the front faces after the last layer's entry, ties by tet id) instead of
 * after its exit, so a layer that starts inside another's span (the other
 * side of a fold, interpenetrating parts) is walked as well. Each boundary
 * layer a ray enters is walked once, and each tet segment is integrated in
 * exactly one layer. Layers are composited in the order they are entered.
 * 3b. Re-entry in the walk (BVHReentry, default): the entry pass and the peel
 *    cost a screen pass (and a raster of every boundary face) per layer, which
 *    grows with the layers (each fold of a deformed mesh is one). Instead the
 *    walk shader finds the first entry and, after leaving the mesh, the next one
 *    itself, in a BVH of the boundary faces (the reference's tree,
 *    tvBoundaryBVH.h, in buffer textures), with the entry and peel passes'
 *    rules (nearest crossing; nearest front face after the exit; with overlaps
 *    the next in entry order), collected four at a time (the first four after
 *    the last key, kept in registers), so the tree is walked about once per
 *    four layers; the crossing test is watertight on shared edges.
 *    One screen pass walks every layer of every ray; the most layers of a ray
 *    (GetLastLayers) comes from a few occlusion-query counts. The layer bound
 *    warns past MaxLayers as above, and cuts a ray at HardLayerLimit layers.
 * 4. The float image (premultiplied RGBA) is blended over the window.
 *
 * Isosurfaces: SetIsoSurfaceMode(IsoSurfacesWithVolume) or (IsoSurfacesOnly)
 * draws the volume property's isovalues (at most 8; more is an error naming
 * the limit and the count, and nothing is drawn) with the model of
 * vtkOpenGLCellProjectionMapper and vtkTetraReferenceRenderer (tvIsoSurface.h,
 * the walk composed with the same shaders/tvIsoSurfaceFS.glsl): each walk step
 * splits its segment at the isovalues it crosses, integrates the volume
 * between them with the integration mode and composites the surfaces (the
 * colour and opacity TFs at the isovalue, the property's Shade as a two-sided
 * headlight with the tet's gradient as normal); tets the transfer function
 * makes transparent are still tested for crossings. An opaque surface ends the
 * ray, in every walk (re-entry in the BVH or by peeling, camera inside,
 * clipping planes, which cut the surfaces as the volume), and its window depth
 * is written into the window's depth buffer after the colour (GL_LESS), so that
 * geometry drawn later is hidden behind it. Composite only (as the reference):
 * another blend mode with isosurfaces is an error saying "unsupported". Cell
 * scalars are constant in a tet and cross no isovalue: they draw no surfaces.
 *
 * Shading (the property's Shade, composite only; SupportsShading): the model of
 * vtkTetraReferenceRenderer and tvShading.h (Blinn-Phong with the scalar gradient as the
 * normal, two-sided; the headlight and directional lights, at most 8, with colour and
 * intensity; a positional light is an error and nothing is drawn), the walk composed with
 * shaders/tvShadingFS.glsl. Flat normals (nearest interpolation): each segment's integral
 * (rgb, alpha), in any integration mode, becomes (A rgb + S alpha, alpha) at the tet's
 * gradient, exactly. Smooth (linear): the points' volume-weighted gradients interpolated
 * along the segment, which is split into the reference's 8 pieces shaded at their
 * midpoints. The volume between isosurfaces is lit the same way. The gradients are uploaded
 * (16 bytes per tet, flat, or per point, smooth; in GetGPUBytesPerTet) only while shading.
 *
 * Robustness. Face planes and the barycentric scalar on a face are computed
 * from the face's vertices in increasing id order, so both tets of a face get
 * the same crossing bit for bit; ties on edges and vertices go to a face the
 * ray really leaves through (an interior one first); faces without area (the
 * sides of slivers, at float rounding) are never crossed; a flat tet is left
 * through the other face that holds the crossing point, towards the
 * neighbour reaching furthest along the ray. A walk that cannot go on is
 * counted with the step-bound hits (vtkTetraVolumeMapper then falls back).
 * The peel accepts a front face at the exit point itself after a walk that
 * advanced, so that cracks (coincident boundary faces of blocks that do not
 * share points, non-conforming splits) are crossed, and needs a strictly
 * later face otherwise, so that peeling ends.
 *
 * Camera inside. Rather than locating the eye's tet on the CPU and walking
 * every pixel's near-plane point from it (which fails where the near plane's
 * section of the mesh is not convex), the entry pass finds, per pixel, the
 * nearest boundary crossing beyond the near plane; when that is a back face,
 * the near-plane point is inside the mesh and the walk runs backwards from it
 * (without integrating) to the tet holding the near-plane point. This is
 * exact for any mesh and costs, for those pixels only, one extra walk over
 * the tets between the near plane and the first boundary behind it.
 */
#ifndef vtkOpenGLTetraRayCastMapper_h
#define vtkOpenGLTetraRayCastMapper_h

#include "vtkTetraGPUVolumeMapper.h"
#include "vtkTetraVolumeOpenGLModule.h" // for export macro

#include <memory>
#include <string>
#include <vector>

struct tvRayCastFrame;
class vtkOpenGLRenderWindow;
class vtkRenderWindow;
class vtkRenderer;
class vtkVolume;
class vtkWindow;

class VTKTETRAVOLUMEOPENGL_EXPORT vtkOpenGLTetraRayCastMapper : public vtkTetraGPUVolumeMapper
{
public:
  static vtkOpenGLTetraRayCastMapper* New();
  vtkTypeMacro(vtkOpenGLTetraRayCastMapper, vtkTetraGPUVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  ///@{
  /// Bound on the steps of one ray in one layer; <= 0 (default): 4096 + 8 * cbrt(tets)^2.
  vtkSetMacro(MaxStepsPerRay, int);
  vtkGetMacro(MaxStepsPerRay, int);
  ///@}

  ///@{
  /**
   * Boundary layers a frame peels before it warns (default 64). A frame whose rays cross
   * more goes on peeling in further passes (GetLayerBoundHit), up to HardLayerLimit.
   */
  vtkSetClampMacro(MaxLayers, int, 1, 4096);
  vtkGetMacro(MaxLayers, int);
  ///@}

  ///@{
  /**
   * Where the walk finds a ray's boundary entries (default on): in the BVH of the boundary
   * faces, inside the walk (one screen pass for all layers, the number of passes independent
   * of the layer count); off, or for a mesh with more than tv::GPUBVHMaxFaces boundary faces:
   * the entry pass and one depth-peel pass per layer. Both give the same entries.
   */
  vtkSetMacro(BVHReentry, bool);
  vtkGetMacro(BVHReentry, bool);
  vtkBooleanMacro(BVHReentry, bool);
  ///@}

  ///@{
  /// A ray stops when its opacity reaches this (default 0.998, as the CPU ray caster's: a
  /// pixel differs from the full integral by at most 1 - 0.998 per channel, below 1/255).
  vtkSetClampMacro(EarlyTerminationAlpha, double, 0.0, 1.0);
  vtkGetMacro(EarlyTerminationAlpha, double);
  ///@}

  ///@{
  /// Skip the integration in tets the transfer function makes transparent (default on).
  vtkSetMacro(EmptySpaceSkipping, bool);
  vtkGetMacro(EmptySpaceSkipping, bool);
  vtkBooleanMacro(EmptySpaceSkipping, bool);
  ///@}

  ///@{
  /**
   * Interactivity: when on (default off) and the window's desired update rate exceeds
   * InteractiveUpdateRate (an interactor raises it while the camera moves, VTK's
   * convention), the frame casts rays at half the viewport's size in each direction and
   * is magnified onto the window; the still frame that follows is full size.
   */
  vtkSetMacro(InteractiveReduction, bool);
  vtkGetMacro(InteractiveReduction, bool);
  vtkBooleanMacro(InteractiveReduction, bool);
  vtkSetMacro(InteractiveUpdateRate, double);
  vtkGetMacro(InteractiveUpdateRate, double);
  /// Whether the last frame was cast at the reduced size.
  vtkGetMacro(LastReduced, bool);
  ///@}

  ///@{
  /// Read the per-pixel walk statistics back after each frame (default off; costs a readback).
  vtkSetMacro(CollectStatistics, bool);
  vtkGetMacro(CollectStatistics, bool);
  vtkBooleanMacro(CollectStatistics, bool);
  ///@}

  /**
   * Read the last frame's float image back now (into what GetLastFloatImage returns), for
   * callers that do not want CaptureFloatImage's readback inside every frame. The window
   * of the last frame must still exist. False when there is no frame to read.
   */
  bool ReadBackLastFloatImage();

  /// Pixels whose walk hit the step bound (or found no exit face) in the last frame.
  vtkGetMacro(StepBoundHits, long long);
  /// Boundary layers walked in the last frame (1 for a convex mesh).
  vtkGetMacro(LastLayers, int);
  /// True when the last frame peeled more than MaxLayers layers (it went on past the bound).
  vtkGetMacro(LayerBoundHit, bool);
  /// True when the last frame stopped at HardLayerLimit passes with layers left (cut image).
  vtkGetMacro(LayersTruncated, bool);
  /// The most peel passes of one frame, whatever MaxLayers says.
  static constexpr int HardLayerLimit = 4096;

  /// Walk statistics of the last frame (with CollectStatistics).
  struct Statistics
  {
    double Steps = 0;           // tets entered, all rays
    double IntegratedSteps = 0; // of which integrated (the rest: empty-space skips)
    double BackwardSteps = 0;   // steps locating near-plane points inside the mesh
    long long Rays = 0;         // pixels that entered the mesh
  };
  const Statistics& GetLastStatistics() const { return this->LastStatistics; }

  /**
   * Per pixel of the last frame (with CollectStatistics): the summed length
   * of the segments the walk integrated or skipped, in world units; for a
   * watertight walk it equals the length of the ray inside the mesh. Row 0 at
   * the bottom.
   */
  const std::vector<float>& GetLastSegmentLengths() const { return this->SegmentLengths; }

  /**
   * An estimate, before rendering, of the boundary layers the renderer's view crosses: the
   * most boundary faces entered by one of samples x samples rays spread over the viewport
   * (the boundary faces' BVH on the host, tvBoundaryBVH.h). Builds the mesh (PrepareInput)
   * when needed; 0 without a mesh. vtkTetraVolumeMapper decides with it before a first frame.
   */
  int EstimateLayers(vtkRenderer* ren, vtkVolume* vol, int samples = 16);

  double GetGPUBytesPerTet() const override;

  // Isosurfaces: SetIsoSurfaceMode and GetLastIsoSurfaces (vtkTetraGPUVolumeMapper).

  /**
   * Every blend mode: composite, maximum, minimum, average and additive. The walk
   * accumulates per segment (the extremes, the integral split at the TF's nodes) in the
   * colour target and a resolve pass maps it (tvBlendModeFunctions.glsl, the mirror of
   * tvBlendModes.h); early termination and empty-space skipping are off in those modes.
   */
  bool SupportsBlendMode(int mode) const override;

  /// The volume is shaded as the reference shades it (tvShading.h; see above).
  bool SupportsShading() const override { return true; }

  /// Whether this GL can run the ray caster (texture buffers, float targets, GL >= 3.3).
  static bool IsSupported(vtkRenderWindow* window, std::string& why);

  /**
   * Whether the volume's mesh fits the GL's buffer limits (GL_MAX_TEXTURE_BUFFER_SIZE for
   * tets, points and boundary faces; tet ids exact in float, < 2^24). Builds the mesh
   * (PrepareInput) when needed; false with `why` when it does not fit or cannot be built.
   */
  bool CheckLimits(vtkRenderer* ren, vtkVolume* vol, std::string& why);

  ///@{
  /// Use this instead of the GL's GL_MAX_TEXTURE_BUFFER_SIZE when > 0 (tests of the limits).
  vtkSetMacro(MaxTextureBufferSizeForTesting, long long);
  vtkGetMacro(MaxTextureBufferSizeForTesting, long long);
  ///@}

protected:
  vtkOpenGLTetraRayCastMapper();
  ~vtkOpenGLTetraRayCastMapper() override;

  int MaxStepsPerRay = 0;
  long long MaxTextureBufferSizeForTesting = 0;
  int MaxLayers = 64;
  bool BVHReentry = true;
  double EarlyTerminationAlpha = 0.998;
  bool EmptySpaceSkipping = true;
  bool CollectStatistics = false;
  bool InteractiveReduction = false;
  double InteractiveUpdateRate = 1.0;
  bool LastReduced = false;
  long long StepBoundHits = 0;
  int LastLayers = 0;
  bool LayerBoundHit = false;
  bool LayersTruncated = false;
  std::string LastLayerWarning;
  Statistics LastStatistics;
  vtkRenderWindow* LastWindow = nullptr; // not owned: only for ReadBackLastFloatImage
  std::vector<float> SegmentLengths;

  struct Internals;
  std::unique_ptr<Internals> Impl;

  ///@{
  /**
   * The steps of Render; the passes themselves are tvRayCastPasses. UploadInputs brings the
   * mesh with its boundary faces, their BVH, the visibility flags and the transfer function
   * to the GPU; SetUpFrame decides the frame (camera, sizes, modes, bounds) and readies the
   * targets and programs (false with an empty `error`: nothing to draw); WarnAboutLayers
   * reports the layer bound once per message; ReadBackResults reads the float image and the
   * statistics back when asked.
   */
  bool UploadInputs(vtkOpenGLRenderWindow* win, std::string& error);
  bool SetUpFrame(vtkRenderer* ren, vtkVolume* vol, tvRayCastFrame& frame, std::string& error);
  void WarnAboutLayers(const tvRayCastFrame& frame);
  void ReadBackResults(vtkOpenGLRenderWindow* win);
  ///@}

private:
  vtkOpenGLTetraRayCastMapper(const vtkOpenGLTetraRayCastMapper&) = delete;
  void operator=(const vtkOpenGLTetraRayCastMapper&) = delete;
};

#endif
