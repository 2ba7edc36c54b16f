// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCPURayCaster.h
 * @brief  The kernel of vtkTetraCPURayCastMapper: a fast multithreaded CPU ray caster
 *         of a vtkTetraMesh (GL-free, private).
 *
 * The same optical model and walk as vtkTetraReferenceRenderer: the walk is tvWalk.h's,
 * shared with the reference (tvReferenceWalk.h, double) and run here on float geometry
 * (tvCPUWalk.h), in a form made for speed:
 *
 * - Per-mesh data built once (SetMesh): per tet its 4 vertex ids and its 4 neighbours packed
 *   with the neighbour's face back (32 bytes), the points in float relative to the mesh's
 *   centre, and a BVH over the boundary faces. The scalars live apart (float, per point or
 *   per tet) so that a new scalar array on the same cells only replaces them. The tets' BVH
 *   (camera inside the mesh) is built only when a frame's near plane meets the mesh.
 * - Entries: the faces the rays enter by (the boundary's, or with empty-space skipping those
 *   around the walked tets) are projected onto the image once per frame and binned per tile;
 *   each pixel's ray tests only the faces whose projected triangle holds its centre
 *   (tvCPUScreenEntries.h), a superset of those it crosses, so its entries are those of a
 *   BVH query. The back faces (wound on the image against the faces the rays enter by) are
 *   left out: the rays can only leave by them. A camera with a point at or behind its eye
 *   plane queries the BVH. A pixel with no candidate, where no ray may start inside the mesh,
 *   is cleared without a ray.
 * - Walk in a ray frame: every vertex is transformed once per visit to (x, y) across the ray
 *   and z along it (float; on SSE2 a vertex is one vector, and a tet's six edge sides are
 *   formed two per vector with the same operations as the scalar definition; the faces'
 *   classes are one table lookup of the sides' signs). The Plücker
 *   side of an edge a -> b is the 2D cross product a.x b.y - a.y b.x evaluated in double from
 *   the float coordinates: both products are exact in double, so the sign is the exact sign
 *   of the projected configuration. Every tet sees the same projected vertices, so the sides
 *   are exactly antisymmetric and realisable by a real line: the walk is watertight (no
 *   segment lost or doubled at edges or vertices) with no id ordering and no exact-arithmetic
 *   fallback. The tie rules for rays through edges and vertices, flat and inverted tets, the
 *   chain of tets visited at one parameter, re-entry of non-convex meshes and the entry-order
 *   re-entry of overlapping meshes are the reference's.
 * - Integration per segment: Exact (split at every TF node; psi by 4-point Gauss-Legendre
 *   where the piece's optical depth is <= 2, relative error < 2e-7, tv::Psi beyond), Constant
 *   (colour and attenuation averaged at the segment's ends) or PartialPreIntegrated (psi from
 *   the shared vtkPartialPreIntegrationTable), the TF read through one record per interval
 *   and each piece composited as it is integrated (tvCPUSegmentIntegration.h); a segment
 *   inside the last one's TF interval is one piece without the split's loop. The plain
 *   volume's segments are integrated 16 at a time once the walk has found them (the two
 *   chains of dependent operations then overlap), their pieces four at a time, in their order
 *   (tvCPUSegmentBatch.h), and its rays are walked two at a time, a step of each in turn (two
 *   independent chains of dependent loads; tv::cpu::TracePair). A TF piece
 *   with zero attenuation at both ends is walked through and not integrated; tets that a
 *   conservative 256-bin occupancy of the TF makes transparent mark the empty space: runs
 *   of at least 64 transparent tets are jumped where they hold at least two tets per face
 *   around them, the walk re-entering the visible tets through a BVH of those faces
 *   (tvCPUEmptySpace.cxx). The boundary-face BVHs are split by the surface area heuristic.
 * - Isosurfaces (SetIsoSurfaces, tvIsoSurface.h's model, tvCPUIsoSurface.cxx): a segment that
 *   crosses an isovalue is split there by tv::iso::IntegrateWithSurfaces, the volume pieces
 *   integrated in float as above; an opaque surface ends the ray (Frame::SurfaceT). Segments
 *   that cross none take the plain path; empty-space skipping keeps every tet whose range holds
 *   a visible isovalue.
 * - Shading (SetShading): each segment's integral through the affine map of tvShading.h with
 *   its tet's gradient (flat), or split into pieces shaded at their midpoints' interpolated
 *   vertex gradients (smooth), as the reference does (tvCPUShading.cxx).
 * - Early ray termination once alpha >= Termination (default 0.998: a pixel loses at most
 *   1 - Termination = 0.002 < 1/255 per channel).
 * - Tiles of 16 x 16 pixels under vtkSMPTools::For; every pixel is independent, so the image
 *   does not depend on the thread count.
 */
#ifndef tvCPURayCaster_h
#define tvCPURayCaster_h

#include "tvBVH.h"
#include "tvBlendModes.h"
#include "tvClipPlanes.h"
#include "tvModes.h"
#include "tvShading.h"
#include "vtkType.h"

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

class vtkTetraMesh;
class vtkTetraTransferFunction;

namespace tv
{
namespace iso
{
struct Model;
}

class CPURayCaster
{
public:
  /// Integration modes (those of tv::integration::Mode, tvModes.h, that the kernel has).
  enum Modes
  {
    Constant = integration::Constant,
    PartialPreIntegrated = integration::PartialPreIntegrated,
    Exact = integration::Exact
  };

  struct TetRecord
  {
    int32_t V[4]; // vertex ids
    int32_t N[4]; // neighbour * 4 + its face back to this tet; -1 on the boundary
  };

  /// One frame.
  struct Frame
  {
    const double* InverseComposite = nullptr; // 16, row-major inverse of the camera's composite
                                              // projection (aspect Width / Height)
    int Width = 0, Height = 0;
    const float* WindowDepth = nullptr; // Width * Height depths in [0, 1] ending each ray, or null
    float* RGBA = nullptr;              // out: Width * Height * 4 premultiplied, row 0 at bottom
    // Out, optional: per pixel the parameter t of the first opaque isosurface on the pixel's
    // ray from its near (t = 0) to its far (t = 1) point, -1 where there is none.
    float* SurfaceT = nullptr;
    int Mode = Exact;
    double Termination = 0.998;
    int Threads = 0; // <= 0: all cores
    // Jump the long runs of TF-transparent tets (tvCPUEmptySpace.cxx; the same image).
    bool EmptySpaceSkipping = true;
    // Find the rays' entry faces by projecting the faces onto the image once per frame
    // (tvCPUScreenEntries.h; the same image), where the camera allows it; false: a BVH query
    // per entry always.
    bool ScreenEntries = true;
    // Trace the plain volume's rays two at a time, their walks advanced in turn (the same
    // image; tvCPUWalk.h's TracePair); false: one at a time.
    bool RayPairs = true;
  };

  struct Segment
  {
    vtkIdType Tet;
    double T0, T1;
    double S0, S1;
  };

  CPURayCaster();
  ~CPURayCaster();

  /**
   * Use the built mesh (point or cell scalars). The topology and the boundary BVH are rebuilt
   * only when the tets, neighbours or points differ from the last mesh's; the scalars are
   * refreshed when they differ. False with `error` for an empty mesh or one too large for
   * 32-bit ids.
   */
  bool SetMesh(vtkTetraMesh* mesh, std::string& error);

  /// The transfer function to integrate (copied to float; call again after it changes).
  void SetTransferFunction(const vtkTetraTransferFunction& tf);

  /**
   * The blend mode (tvBlendModes.h; default Composite). The other modes read the exact
   * transfer function given to SetTransferFunction, which must outlive the renders; they
   * take every segment (no early termination, no empty-space skipping).
   */
  void SetBlend(const tv::blend::Params& blend);

  /**
   * Clipping planes in the rays' frame (the mesh's coordinates; default none,
   * tvClipPlanes.h). A ray starts at t_in, inside the mesh when the plane cuts it (where
   * tets overlap it starts at its near point and its segments before t_in are cut), and
   * ends at t_out; a ray whose kept interval is empty is not walked.
   */
  void SetClipPlanes(const tv::clip::Planes& planes);

  /**
   * The isosurfaces (tvIsoSurface.h's model, tv::iso::FromProperty; default none), drawn
   * exactly as vtkTetraReferenceRenderer draws them: each segment is split where it crosses
   * an isovalue, the surface composited there and an opaque surface ends the ray. Drawn in
   * the composite blend only (the mapper refuses the others with isosurfaces, as the
   * reference does); cell scalars cross none. Shading reads the tets' gradients of the mesh
   * given to SetMesh, which must outlive the renders.
   */
  void SetIsoSurfaces(const tv::iso::Model& model);

  /**
   * Shading of the volume (tvShading.h; default off), its lights in the rays' frame (the
   * mesh's coordinates). The normals of `mesh` (the mesh given to SetMesh: per tet when flat,
   * per point when smooth) are built when the mesh's build or the kind of normals changes.
   * Composite only: the other blend modes ignore it, as VTK's ray casters do.
   */
  void SetShading(const tv::shade::Model& model, const vtkTetraMesh* mesh);

  /// Render a frame; returns the number of rays whose walk broke (step bound, lost).
  vtkIdType Render(const Frame& frame);

  /**
   * One ray origin + t dir, t in [tmin, tmax] (the reference's TraceRay): segments (may be
   * null) and the premultiplied RGBA with integration `mode`, with no early termination.
   * Returns false when the walk broke. The tets' BVH must exist when origin + tmin dir may
   * lie inside the mesh (PrepareInside). With `emptySpaceSkipping` the ray jumps the runs of
   * transparent tets as Render's rays do (where the mesh and blend mode allow it), and the
   * segments are those of the tets it walks.
   */
  bool TraceRay(const double origin[3], const double dir[3], double tmin, double tmax,
    std::vector<Segment>* segments, double rgba[4], int mode = Exact,
    bool emptySpaceSkipping = false);

  /// Build the tets' BVH (used when a ray starts inside the mesh); done once per mesh.
  void PrepareInside();

  /// Bytes held for the mesh (topology, points, scalars, trees).
  size_t GetHostBytes() const;

  /// Whether the last frame's rays found their entries among the faces projected onto the
  /// image (Frame::ScreenEntries), rather than by BVH queries.
  bool GetLastScreenEntries() const;

  /// Tets that the last frame's empty-space skipping jumps (0: none, or no skipping).
  vtkIdType GetSkippedTets() const;

  /// Number of rebuilds of the topology (tests: a new scalar array must not redo it).
  int GetTopologyBuilds() const { return this->TopologyBuilds; }

  struct Impl;

private:
  std::unique_ptr<Impl> I;
  int TopologyBuilds = 0;
};
} // namespace tv

#endif
