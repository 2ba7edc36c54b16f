// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOpenGLCellProjectionMapper
 * @brief   GPU cell projection of tetrahedra with the mesh resident on the GPU
 *
 * A drop-in replacement for vtkProjectedTetrahedraMapper (a
 * vtkUnstructuredGridVolumeMapper taking vtkColorTransferFunction +
 * vtkPiecewiseFunction through vtkVolumeProperty), after Weiler, Kraus, Merz &
 * Ertl, "Hardware-based view-independent cell projection" (IEEE TVCG 2003):
 *
 * 1. Mesh on the GPU (tvOpenGLMeshBuffers: points + scalars, 4 ids per tet,
 *    buffer textures), uploaded when the mesh changes; the transfer function's
 *    nodes (tvOpenGLTransferFunction) when it changes; the integration tables
 *    (tvOpenGLIntegrationTables) when the mode needs them.
 * 2. Visibility order, back to front, of the tets the TF does not cull
 *    (vtkTetraGPUVolumeMapper::Visible): by default MPVO (Williams 1992,
 *    vtkMPVOVisibilitySort) while the mesh is convex and XMPVO (Silva et al.
 *    1998, vtkXMPVOVisibilitySort) once MPVO's boundary test finds it is not,
 *    or the sort set with SetVisibilitySort. Per frame only this order (4
 *    bytes per drawn tet) is uploaded.
 * 3. One draw of 12 vertices per tet with no vertex attributes: gl_VertexID
 *    gives (slot, face, corner), the vertex shader fetches the tet and its
 *    points and computes the tet's four barycentric planes and vertex scalars
 *    as flat varyings. Front faces are culled, so each pixel of a tet's
 *    projection gets one fragment, on its exit face; depth clamping keeps
 *    faces beyond the far plane. This is what survives a camera inside the
 *    mesh or a tet cut by the near plane: the entry is max(near plane,
 *    entering planes), nothing is dropped (vtkProjectedTetrahedraMapper drops
 *    such tets).
 * 4. Fragment stage: the ray from the near plane through the pixel centre,
 *    entry and exit through the four planes (perspective or parallel), exit
 *    clipped at the far plane and at the depth of the opaque geometry already
 *    drawn (a copy of the scene's depth); s_f and s_b from the linear field
 *    (or the cell scalar); (s_f, s_b, l) integrated by the integration mode:
 *    - Constant: colour and attenuation averaged at the ends; loses accuracy
 *      wherever the TF varies inside a segment (sharp features, large cells);
 *    - PreIntegrated (Roettger et al. 2000, vtkPreIntegrationTable): limited
 *      by the table's resolution (trilinear interpolation across TF features
 *      narrower than a few samples), rebuilt on every TF edit;
 *    - PartialPreIntegrated (Moreland & Angel 2004, vtkPartialPreIntegrationTable):
 *      split at TF nodes, psi from a TF-independent table; loses ~1e-4 only
 *      where a piece's optical depth is large (psi's table interpolation);
 *    - Exact: split at TF nodes, psi by quadrature on the GPU; float rounding only.
 *    Segments are blended back to front (premultiplied over) into an RGBA32F
 *    framebuffer.
 * 5. The float image is blended onto the render window (premultiplied over)
 *    with a full-screen quad, and optionally kept (CaptureFloatImage).
 *
 * 6. Blend modes (SetBlendMode): maximum, minimum, average and additive as
 *    vtkGPUVolumeRayCastMapper defines them on image data (tvBlendModes.h),
 *    exact per segment (tvBlendModeFunctions.glsl). They combine segments in
 *    any order: no sort (LastSortName "none", LastSortSeconds 0) and no TF
 *    culling; the tets are drawn into an RGBA32F accumulator blended with
 *    GL_MAX (s_max, -s_min, met) or GL_FUNC_ADD (int tau n dt, L), and a
 *    full-screen pass maps it to the premultiplied colour of step 5.
 *    Clipping planes, the near plane and the opaque scene cut the segments
 *    as in composite.
 *
 * 7. Isosurfaces (the seed's isosurfaces through cell projection): with
 *    SetIsoSurfaceMode(IsoSurfacesWithVolume) or (IsoSurfacesOnly) the
 *    isovalues of the vtkVolumeProperty (GetIsoSurfaceValues(), a
 *    vtkContourValues; at most 8, more is an error naming the limit and the
 *    count, and nothing is drawn) are drawn inside the same pass, with the
 *    volume or alone (vtkUnstructuredGridVolumeMapper has no ISOSURFACE blend
 *    mode, hence the mapper's own setting). The default, IsoSurfacesOff,
 *    ignores them, as VTK's mappers do outside their ISOSURFACE blend: a new
 *    vtkVolumeProperty already holds one isovalue (0). A surface
 *    takes the colour TF's colour and the scalar-opacity TF's value at its
 *    isovalue as colour and opacity (opacity 1: opaque), and with the
 *    property's Shade on a two-sided headlight (Ambient, Diffuse, Specular,
 *    SpecularPower) with the tet's constant gradient as normal. Each fragment
 *    splits its segment where it crosses an isovalue, integrates the volume
 *    before the crossing with the integration mode, composites the surface
 *    (front to back) and goes on, and outputs one premultiplied RGBA. The model
 *    is tvIsoSurface.h (shared with vtkTetraReferenceRenderer), mirrored in
 *    shaders/tvIsoSurfaceFS.glsl. The window depth of the nearest opaque surface
 *    is kept per pixel in an R32F target (MIN blending) and written into the
 *    window's depth buffer after the colour (GL_LESS), so that geometry drawn
 *    later is hidden behind it; pixels without one keep their depth. Without
 *    isovalues the shader, targets and passes are those of the plain volume.
 *    Point scalars only: a cell scalar is constant in a tet and crosses no
 *    isovalue.
 *
 * 8. Shading (the property's Shade, composite only; SupportsShading): the model of
 *    vtkTetraReferenceRenderer and tvShading.h (Blinn-Phong, the scalar gradient as the
 *    normal, two-sided; the headlight and directional lights, at most 8, with colour and
 *    intensity; a positional light is an error and nothing is drawn), the fragment shader
 *    composed with shaders/tvShadingFS.glsl. Flat normals (nearest interpolation): the
 *    fragment's integral (rgb, alpha), in any integration mode, becomes
 *    (A rgb + S alpha, alpha) at the tet's gradient, exactly. Smooth (linear): the points'
 *    volume-weighted gradients interpolated with the barycentric coordinates of the
 *    segment's ends, the segment split into the reference's 8 pieces shaded at their
 *    midpoints. The volume between isosurfaces is lit the same way; categorical cells have
 *    no gradient (every cosine 1, as the reference's zero normal). The gradients are
 *    uploaded (16 bytes per tet, flat, or per point, smooth; in GetGPUBytesPerTet) only
 *    while shading; the lights are in the mesh's frame, the fragment's ray direction is
 *    taken there from eye space.
 *
 * Cost: per frame one sort, 12 vertex invocations per drawn tet (the full per-tet setup
 * only on each triangle's provoking vertex) and one fragment per tet per covered pixel.
 * On Mesa's llvmpipe the fragment stage's transfer-function lookups (buffer-texture
 * fetches, binary search over the nodes) dominate at 512x512; tets the TF culls cost
 * nothing.
 *
 * Categorical cell data (integer cell scalars with an indexed-lookup
 * vtkColorTransferFunction) is drawn per cell with the colour and attenuation
 * of its own value, in Constant mode (exact for a constant field).
 *
 * 8. Meshes whose tets overlap (vtkTetraMesh::HasOverlaps: folded faces of a deformed
 *    mesh, or AssumeOverlaps), composite blend: the reference composites each ray's
 *    layers (runs of tets through face adjacency from a boundary entry, folded faces
 *    counting as boundary) in the order the ray enters them, and across an
 *    interpenetration that order changes from ray to ray, so no visibility order of tets
 *    matches it. With OverlapLayers on (the default) such a mesh is drawn unsorted and
 *    unculled into per-pixel fragment lists (A-buffer, Carpenter 1984; GPU linked lists,
 *    Yang et al. 2010), and a resolve pass rebuilds and composites each pixel's layers as
 *    the reference does (tvCellProjectionLayers.h): clipping planes, the scene's depth and
 *    a camera inside (the first layer starts in the tet that holds the near point) as in
 *    the sorted path. The fragment pool grows to what a frame needs and draws again, up to
 *    SetFragmentPoolMaxBytes, beyond which the image is drawn in bands of rows; a frame
 *    that cannot fit is an error, never a cut image. It needs OpenGL 4.3 (shader storage
 *    buffers): without it the mapper warns once, says why (GetLayersUnsupportedReason),
 *    and draws the one-order image, which differs from the reference where tets
 *    interpenetrate. Isosurfaces and categorical data go through the same lists.
 */
#ifndef vtkOpenGLCellProjectionMapper_h
#define vtkOpenGLCellProjectionMapper_h

#include "vtkTetraGPUVolumeMapper.h"

#include "vtkSmartPointer.h"   // for members
#include "vtkVisibilitySort.h" // for vtkSmartPointer members

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class vtkOpenGLRenderWindow;
class vtkRenderer;
class vtkVisibilitySort;
class vtkWindow;
class tvCellProjectionResources;

class VTKTETRAVOLUMEOPENGL_EXPORT vtkOpenGLCellProjectionMapper : public vtkTetraGPUVolumeMapper
{
public:
  static vtkOpenGLCellProjectionMapper* New();
  vtkTypeMacro(vtkOpenGLCellProjectionMapper, vtkTetraGPUVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  ///@{
  /**
   * The visibility sort; nullptr (default) picks one from the mesh (see the
   * class description). A sort set here is used as given (back to front).
   */
  void SetVisibilitySort(vtkVisibilitySort* sort);
  vtkVisibilitySort* GetVisibilitySort() const { return this->UserSort; }
  ///@}

  /// The class name of the sort the last frame used.
  const char* GetLastSortName() const;

  double GetGPUBytesPerTet() const override;

  /**
   * Every blend mode (vtkVolumeMapper::BlendModes 0 to 4, tvBlendModes.h). Maximum, minimum,
   * average and additive need no visibility order: the tets are drawn unsorted and unculled
   * into an RGBA32F accumulator with GL_MAX (s_max, -s_min) or additive blending (the exact
   * per-segment integral of tau n and the length), then mapped to colour by a full-screen
   * pass. Not with isosurfaces or categorical cell data (an error; nothing is drawn).
   */
  bool SupportsBlendMode(int mode) const override;

  /// The volume is shaded as the reference shades it (tvShading.h; see above).
  bool SupportsShading() const override { return true; }

  ///@{
  /// Last frame: tets drawn, seconds spent sorting, and whether the pre-integration
  /// table was rebuilt (with its build time).
  vtkGetMacro(LastDrawnTets, vtkIdType);
  vtkGetMacro(LastSortSeconds, double);
  vtkGetMacro(LastTableRebuilt, bool);
  double GetLastTableBuildSeconds() const;
  ///@}

  /// Longest edge of the current mesh (the longest segment inside a tet).
  vtkGetMacro(LongestEdge, double);

  // Isosurfaces: SetIsoSurfaceMode and GetLastIsoSurfaces (vtkTetraGPUVolumeMapper).

  /// Whether the last frame drew categorical cell data (per-cell colours, Constant mode).
  vtkGetMacro(LastCategorical, bool);

  ///@{
  /**
   * Composite meshes whose tets overlap through per-pixel layers (item 8 above; default
   * on). Off: one visibility order of tets, as for any mesh.
   */
  vtkSetMacro(OverlapLayers, bool);
  vtkGetMacro(OverlapLayers, bool);
  vtkBooleanMacro(OverlapLayers, bool);
  ///@}

  ///@{
  /**
   * The fragment pool of the per-pixel layers: its first capacity in fragments (0, the
   * default: 8 per pixel of the viewport; it grows to what a frame needs) and its bound in
   * bytes (default 512 MiB, also bounded by the GL's shader storage block size), above
   * which the image is drawn in bands of rows. 48 bytes a fragment.
   */
  vtkSetMacro(FragmentPoolInitialCapacity, vtkIdType);
  vtkGetMacro(FragmentPoolInitialCapacity, vtkIdType);
  vtkSetMacro(FragmentPoolMaxBytes, vtkIdType);
  vtkGetMacro(FragmentPoolMaxBytes, vtkIdType);
  ///@}

  ///@{
  /**
   * Last frame's per-pixel layers: whether it used them, the fragments drawn, the pool's
   * capacity, the draws repeated with a larger pool, the bands of rows (1: whole image),
   * the longest list of a pixel, and the fragments found in no layer (linked by distance:
   * a ray through an edge, a vertex or a flat tet).
   */
  vtkGetMacro(LastLayers, bool);
  vtkGetMacro(LastFragments, vtkIdType);
  vtkGetMacro(LastFragmentPoolCapacity, vtkIdType);
  vtkGetMacro(LastFragmentPoolGrown, int);
  vtkGetMacro(LastFragmentBands, int);
  vtkGetMacro(LastMaxFragmentsPerPixel, int);
  vtkGetMacro(LastOrphanFragments, vtkIdType);
  ///@}

  /// Why the per-pixel layers are unsupported by this context (empty: supported or not tried).
  const std::string& GetLayersUnsupportedReason() const { return this->LayersUnsupported; }

protected:
  vtkOpenGLCellProjectionMapper();
  ~vtkOpenGLCellProjectionMapper() override;

  bool UpdateOrder(vtkRenderer* ren, vtkVolume* vol);
  void UpdateUnsortedOrder();
  bool UpdateCategorical(vtkVolume* vol);
  void UpdateMeshDerived();
  bool UseLayers(vtkOpenGLRenderWindow* window, bool blending);
  void KeepLayerStats();

  std::unique_ptr<tvCellProjectionResources> Resources;
  vtkSmartPointer<vtkVisibilitySort> UserSort;
  vtkSmartPointer<vtkVisibilitySort> AutoSort;
  vtkVisibilitySort* LastSort = nullptr;
  vtkMTimeType DerivedMeshTime = 0;
  double LongestEdge = 0.0;
  bool ConvexBoundary = true;
  vtkIdType LastDrawnTets = 0;
  double LastSortSeconds = 0.0;
  bool LastTableRebuilt = false;
  bool LastCategorical = false;
  BuiltFor Categorical; // the per-cell colours
  bool OverlapLayers = true;
  vtkIdType FragmentPoolInitialCapacity = 0;
  vtkIdType FragmentPoolMaxBytes = vtkIdType(512) << 20;
  bool LastLayers = false;
  vtkIdType LastFragments = 0;
  vtkIdType LastFragmentPoolCapacity = 0;
  int LastFragmentPoolGrown = 0;
  int LastFragmentBands = 0;
  int LastMaxFragmentsPerPixel = 0;
  vtkIdType LastOrphanFragments = 0;
  std::string LayersUnsupported;

private:
  vtkOpenGLCellProjectionMapper(const vtkOpenGLCellProjectionMapper&) = delete;
  void operator=(const vtkOpenGLCellProjectionMapper&) = delete;
};

#endif
