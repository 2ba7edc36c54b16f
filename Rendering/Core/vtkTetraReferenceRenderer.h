// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraReferenceRenderer
 * @brief   exact CPU ray caster of a tetrahedral mesh: the ground truth of the project
 *
 * Renders the emission-absorption model of the design (section 1) per pixel,
 * in double precision, with no GPU and no GL:
 *
 * 1. Rays: pixel (i, j) is the ray through the pixel centre, from the near to
 *    the far clipping plane, obtained by unprojecting NDC z = -1 and z = +1
 *    with the inverse of the camera's composite projection matrix (aspect
 *    w / h), so that perspective and parallel cameras give the span OpenGL
 *    rasterizes. Row 0 of the output is the bottom row.
 * 2. Entry: the nearest boundary face that the ray enters through (a BVH over
 *    the boundary faces, built once per mesh); a near point inside the mesh
 *    starts in the tet that contains it (a BVH over the tets' boxes).
 * 3. Walk: from tet to tet through face adjacency. The exit face is chosen
 *    with Plücker-coordinate side tests (Platis & Theoharis, "Fast
 *    Ray-Tetrahedron Intersection Using Plücker Coordinates", JGT 2003): the
 *    side of the ray with respect to each edge is computed once per edge
 *    orientation (by global point ids), so two tets sharing a face always
 *    agree and no segment is lost or doubled at edges and vertices. Zero-length
 *    steps (rays through an edge or a vertex, degenerate tets) are walked
 *    through without revisiting a tet at the same ray parameter; the walk is
 *    bounded by MaxStepsPerRay and a walk that hits the bound or gets lost is
 *    counted (GetBrokenWalks).
 * 4. Re-entry: after leaving a non-convex mesh, the next boundary face the ray
 *    enters through is found with the same BVH (after the layer's entry when
 *    tets overlap, see 7).
 * 5. Integration: in each tet the scalar is linear (point scalars) or constant
 *    (cell scalars); the segment (s_f, s_b, L) is integrated exactly by
 *    vtkTetraTransferFunction::IntegrateSegment (split at every TF node, each
 *    piece in closed form through psi, Moreland & Angel 2004) and composited
 *    front to back. NaN scalars are transparent.
 * 6. Isosurfaces (SetIsoSurfaceMode WithVolume or Only; default Off): the
 *    isovalues of the property (vtkVolumeProperty::GetIsoSurfaceValues, at
 *    most tv::iso::MaxSurfaces = 8) are drawn with the volume or alone: each tet segment is split
 * where it crosses an isovalue, the volume before the crossing integrated, the surface (colour and
 * opacity of the transfer functions at the isovalue, headlight-shaded with the tet's gradient when
 * the property's Shade is on) composited there, exactly (the model is in tvIsoSurface.h, shared
 * with the GPU cell projection). GetDepthOutput gives the window depth of the first opaque surface
 * per pixel. Without isovalues nothing of this runs and the image is the plain volume's. 6b. Blend
 * modes (SetBlendMode): maximum, minimum, average and additive accumulate per segment, exactly (the
 * extremes at the segment's ends, the integrals in closed form per TF piece), and map at the ray's
 * end (tvBlendModes.h). 6c. Clipping planes (SetClippingPlanes, at most 6, VTK's convention: a
 * plane keeps the side its normal points to): the ray's kept parameter interval [t_in, t_out] is
 *    computed once (tvClipPlanes.h); the walk ends at t_out and every segment is cut to
 *    the interval, its scalar interpolated linearly, so the clipped image is exact in every
 *    mode and with isosurfaces. A ray with an empty interval is not walked.
 * 6d. Shading (the property's Shade, composite blend only, as VTK's ray casters): the
 *    emission is lit by the lights (SetLights) with the scalar gradient as the normal, flat
 *    per tet (InterpolationType nearest) or smooth from the vertices (linear); a flat
 *    segment is shaded exactly as an affine map of its integral, a smooth one split into
 *    8 pieces (midpoint rule, error O(h^2)); the model is tvShading.h's.
 *
 * 7. Overlapping and inverted tets (deformed meshes: nodes moved across their
 *    neighbours, parts pressed into each other). The answer is defined per
 *    tet, independently of any method: every tet is its own emitting and
 *    absorbing medium, so where tets overlap their contributions add; each
 *    tet's segment along the ray is integrated, i.e. the ray integral over
 *    the union of the tets with multiplicity (a point inside k tets counts k
 *    times). An inverted tet (negative orientation) is the same geometric tet
 *    with two vertices swapped (vtkTetraMesh reorients it; every method sees
 *    the reoriented one). Where segments overlap along a ray, the order in
 *    which they are composited is that of the boundary layers the ray enters
 *    (runs of tets connected through faces the ray crosses from one to the
 *    other, ordered by their entry parameter, ties by tet id); any order
 *    differs from the summed medium only by the product of the overlapping
 *    parts' opacities. Realisation: vtkTetraMesh does not connect the two
 *    tets of a folded face (both on the same side of it), so every walk stays
 *    inside tets it really crosses, and with overlaps (HasOverlaps) the
 *    re-entry after a layer is the next boundary face entered after that
 *    layer's own entry (not after its exit), so that a layer starting inside
 *    another's span is walked too. The GPU ray caster peels in that same
 *    order; cell projection composites every tet anyway.
 *
 * Pixels are rendered in parallel with vtkSMPTools over rows; every pixel is
 * independent, so the image does not depend on the thread count.
 */
#ifndef vtkTetraReferenceRenderer_h
#define vtkTetraReferenceRenderer_h

#include "vtkObject.h"
#include "vtkSmartPointer.h"          // for members
#include "vtkTetraVolumeCoreModule.h" // for export macro

#include <memory> // for std::unique_ptr
#include <vector> // for std::vector

class vtkCamera;
class vtkImageData;
class vtkLightCollection;
class vtkPlaneCollection;
class vtkTetraMesh;
class vtkTetraTransferFunction;
class vtkVolumeProperty;

class VTKTETRAVOLUMECORE_EXPORT vtkTetraReferenceRenderer : public vtkObject
{
public:
  static vtkTetraReferenceRenderer* New();
  vtkTypeMacro(vtkTetraReferenceRenderer, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// A built vtkTetraMesh (point or cell scalars).
  void SetMesh(vtkTetraMesh* mesh);
  /// Component 0: colour TF, scalar opacity, unit distance.
  void SetProperty(vtkVolumeProperty* p);
  /// Perspective or parallel; its clipping range bounds the rays.
  void SetCamera(vtkCamera* camera);
  void SetSize(int width, int height);

  ///@{
  /// Bound on the steps of one ray's walk; <= 0 (default): 4 * tets + 1000.
  vtkSetMacro(MaxStepsPerRay, vtkIdType);
  vtkGetMacro(MaxStepsPerRay, vtkIdType);
  ///@}

  /// What to do with the property's isovalues (the values of tv::iso::Modes, tvModes.h).
  enum IsoSurfaceModes
  {
    IsoSurfacesOff = 0,        ///< ignore them (default; a new property holds one, 0)
    IsoSurfacesWithVolume = 1, ///< draw the surfaces inside the volume
    IsoSurfacesOnly = 2        ///< draw the surfaces alone (VTK's ISOSURFACE blend)
  };

  ///@{
  /// Isosurface mode (IsoSurfaceModes, default IsoSurfacesOff).
  vtkSetClampMacro(IsoSurfaceMode, int, IsoSurfacesOff, IsoSurfacesOnly);
  vtkGetMacro(IsoSurfaceMode, int);
  ///@}

  ///@{
  /**
   * Blend mode, a vtkVolumeMapper::BlendModes value (tv::blend::Mode): COMPOSITE 0
   * (default), MAXIMUM_INTENSITY 1, MINIMUM_INTENSITY 2, AVERAGE_INTENSITY 3, ADDITIVE 4,
   * with the meaning of vtkGPUVolumeRayCastMapper on image data (tvBlendModes.h). Other
   * values make Render fail; so do isosurfaces with a mode other than composite.
   */
  vtkSetMacro(BlendMode, int);
  vtkGetMacro(BlendMode, int);
  ///@}

  ///@{
  /**
   * Clipping planes in the mesh's coordinates (null or empty: none; at most 6, more make
   * Render fail): a vtkPlane keeps the points x with (x - origin) . normal >= 0, as
   * vtkAbstractMapper::SetClippingPlanes does for vtkGPUVolumeRayCastMapper.
   */
  void SetClippingPlanes(vtkPlaneCollection* planes);
  vtkPlaneCollection* GetClippingPlanes() const;
  ///@}

  ///@{
  /**
   * The lights of the shading (vtkVolumeProperty::ShadeOn), as a vtkRenderer holds them
   * (null, default, or none switched on: one white headlight of intensity 1, as a renderer
   * creates). Headlights and directional scene and camera lights (at most 8); a positional
   * light makes Render fail. The model is in tvShading.h.
   */
  void SetLights(vtkLightCollection* lights);
  vtkLightCollection* GetLights() const;
  ///@}

  ///@{
  /**
   * Whether the property's Shade lights the volume (default on) or only the isosurfaces, as
   * the methods that shade their isosurfaces and not the volume draw (for comparisons with
   * them).
   */
  vtkSetMacro(ShadeVolume, bool);
  vtkGetMacro(ShadeVolume, bool);
  vtkBooleanMacro(ShadeVolume, bool);
  ///@}

  /// Render the image; false with an error on bad input (no mesh, TF error, too many isovalues).
  bool Render();

  /// width x height x 1, 4-component vtkFloatArray, premultiplied RGBA, row 0 at the bottom.
  vtkImageData* GetOutput();

  /**
   * width x height x 1, 1-component vtkFloatArray "Depth": the window depth
   * (OpenGL's [0, 1] convention, from the camera's projection) of the first
   * opaque isosurface along each pixel's ray, 1 where there is none (every
   * pixel when the property has no isovalues).
   */
  vtkImageData* GetDepthOutput();

  /// Rays of the last Render whose walk hit the step bound or got lost.
  vtkIdType GetBrokenWalks() const;

  /// One tet's piece of a ray: parameters and scalars at its front and back.
  struct RaySegment
  {
    vtkIdType Tet;
    double T0, T1;
    double S0, S1;
  };

  /**
   * Integrate one ray origin + t * dir (dir need not be unit; t in ray units)
   * over t in [tmin, tmax]; fills the segments (in order; may be null) and
   * the premultiplied RGBA. Returns false if the walk broke.
   */
  bool TraceRay(const double origin[3], const double dir[3], double tmin, double tmax,
    std::vector<RaySegment>* segments, double rgba[4]) const;

  /// The tet that contains x (-1 when outside).
  vtkIdType FindContainingTet(const double x[3]) const;

protected:
  vtkTetraReferenceRenderer();
  ~vtkTetraReferenceRenderer() override;

  bool Prepare() const; // structures for the current mesh, TF for the current property
  bool CheckInputs();   // what Render needs (false with an error message)

  vtkSmartPointer<vtkTetraMesh> Mesh;
  vtkSmartPointer<vtkVolumeProperty> Property;
  vtkSmartPointer<vtkCamera> Camera;
  vtkSmartPointer<vtkImageData> Output;
  vtkSmartPointer<vtkImageData> DepthOutput;
  vtkSmartPointer<vtkPlaneCollection> ClippingPlanes;
  vtkSmartPointer<vtkLightCollection> Lights;
  int IsoSurfaceMode = IsoSurfacesOff;
  int BlendMode = 0;
  bool ShadeVolume = true;
  int Width = 256;
  int Height = 256;
  vtkIdType MaxStepsPerRay = 0;
  vtkIdType BrokenWalks = 0;

  struct Internals;
  std::unique_ptr<Internals> Impl;

private:
  vtkTetraReferenceRenderer(const vtkTetraReferenceRenderer&) = delete;
  void operator=(const vtkTetraReferenceRenderer&) = delete;
};

#endif
