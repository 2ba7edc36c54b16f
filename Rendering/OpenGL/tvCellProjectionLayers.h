// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCellProjectionLayers.h
 * @brief  per-pixel fragment lists of vtkOpenGLCellProjectionMapper for meshes whose tets
 *         overlap (vtkTetraMesh::HasOverlaps)
 *
 * Where tets overlap no visibility order of tets (nor of their pieces) matches the
 * reference, which composites each ray's layers in the order the ray enters them
 * (vtkTetraReferenceRenderer, tvWalk.h): across an interpenetration some rays enter one
 * layer first and some the other. Here the order is found per pixel instead, after the
 * A-buffer (Carpenter 1984, "The A-buffer, an antialiased hidden surface method") as
 * per-pixel linked lists in shader storage buffers (Yang, Hensley, Grün, Thibieroz 2010,
 * "Real-time concurrent linked list construction on the GPU"):
 *
 * 1. the projection pass (tvCellProjectionFS with TV_FRAGMENT_LIST) appends every tet's
 *    fragment (entry and exit, tet, whether it was entered through a boundary face, the tet
 *    across its exit face, its integrated premultiplied colour) to its pixel's list;
 * 2. the resolve pass (tvCellProjectionLayersFS) links each pixel's fragments into layers
 *    (from a boundary entry, face to face) and composites the layers in entry order, each
 *    front to back, into the float target.
 *
 * The pool of fragments is bounded: it starts at SetInitialCapacity fragments (default from
 * the viewport) and a frame that needs more grows it to what the frame counted and draws
 * again, up to SetMaxBytes (and the GL's shader storage block size); beyond that the image
 * is drawn in bands of rows, each within the pool. Nothing is cut silently: a single row
 * that needs more than the pool is an error. A pixel with more fragments than the resolve
 * pass holds (TV_MAX_FRAGMENTS, from 64) is resolved again with a bound twice as large, up
 * to MaxFragmentsPerPixel.
 *
 * Needs OpenGL 4.3 (shader storage buffers, atomics on them, glClearBufferData);
 * IsSupported says why not.
 */
#ifndef tvCellProjectionLayers_h
#define tvCellProjectionLayers_h

#include "vtkNew.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

class vtkOpenGLVertexArrayObject;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkWindow;

class tvCellProjectionLayers
{
public:
  tvCellProjectionLayers();
  ~tvCellProjectionLayers();

  /// Bytes of one fragment in the pool (tvFragment in tvFragmentListFS.glsl).
  static constexpr size_t FragmentBytes = 48;
  /// The most fragments one pixel's list may hold in the resolve pass.
  static constexpr int MaxFragmentsPerPixel = 4096;

  /// Whether the context has what the lists need (OpenGL 4.3); `why` says what it lacks.
  static bool IsSupported(vtkOpenGLRenderWindow* window, std::string& why);

  /// The projection pass's fragment shader, composed, made the list variant.
  static std::string ListSource(const std::string& composedFS);

  ///@{
  /// The pool's first capacity in fragments (0: 8 per pixel of the viewport) and bound.
  void SetInitialCapacity(size_t fragments) { this->InitialCapacity = fragments; }
  void SetMaxBytes(size_t bytes) { this->MaxBytes = bytes; }
  ///@}

  /// The band of rows being drawn, for the list pass's uniforms.
  void SetListUniforms(vtkShaderProgram* program) const;

  /**
   * Draw the lists of the viewport of `size` pixels (`project` draws the tets with the list
   * variant; it is called once per band and pool size) and resolve them into the float
   * target bound for drawing. False with `error` when a row needs more than the pool.
   */
  bool Draw(vtkOpenGLRenderWindow* window, const int size[2], const std::function<bool()>& project,
    std::string& error);

  /// What the last Draw did.
  struct Stats
  {
    uint64_t Fragments = 0; // fragments drawn (all bands)
    size_t Capacity = 0;    // the pool's capacity, in fragments
    int Grown = 0;          // draws repeated with a larger pool
    int Bands = 0;          // bands of rows the image was drawn in (1: whole)
    uint32_t MaxDepth = 0;  // longest list of a pixel
    uint32_t Orphans = 0;   // fragments in no layer, linked by distance
    int ResolveBound = 0;   // TV_MAX_FRAGMENTS of the resolve pass used
  };
  const Stats& GetLastStats() const { return this->Last; }

  size_t GetBytes() const;
  void ReleaseGraphicsResources(vtkWindow* window);

private:
  tvCellProjectionLayers(const tvCellProjectionLayers&) = delete;
  void operator=(const tvCellProjectionLayers&) = delete;

  bool EnsureBuffers(const int size[2], size_t capacity, std::string& error);
  void BeginBand(const int band[4]);
  void ReadStats(uint32_t out[4]) const;
  bool Resolve(vtkOpenGLRenderWindow* window, const int size[2], std::string& error);
  bool DrawBand(vtkOpenGLRenderWindow* window, const int size[2], const int band[4],
    const std::function<bool()>& project, bool& split, std::string& error);

  unsigned int Heads = 0, Pool = 0, StatsBuffer = 0; // GL buffer names
  size_t HeadsPixels = 0;
  size_t Capacity = 0;
  size_t InitialCapacity = 0;
  size_t MaxBytes = size_t(512) << 20;
  int Band[4] = { 0, 0, 0, 0 }; // x0, x1, y0, y1
  int Width = 0;
  int ResolveBound = 64;
  std::string ResolveFS; // for ResolveProgramBound
  int ResolveProgramBound = 0;
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  Stats Last;
};

#endif
