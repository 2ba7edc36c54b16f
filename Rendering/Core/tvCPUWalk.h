// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCPUWalk.h
 * @brief  The per-mesh data of tv::CPURayCaster and its walk of one ray in float (GL-free,
 *         private).
 *
 * Impl holds what SetMesh builds (tvCPURayCasterMesh.cxx). RayWalker is the float geometry
 * of the shared walk (tvWalk.h): every vertex is transformed once per visit to a ray frame,
 * (x, y) across the ray and z along it, and the Plücker side of an edge a -> b is the 2D cross
 * product a.x b.y - a.y b.x evaluated in double from the float coordinates. Both products are
 * exact in double, so the sign is the exact sign of the projected configuration; every tet
 * sees the same projected vertices, so the sides are exactly antisymmetric and realisable by a
 * real line, and the walk is watertight with no id ordering and no exact-arithmetic fallback.
 */
#ifndef tvCPUWalk_h
#define tvCPUWalk_h

#include "tvCPURayCaster.h"
#include "tvCPUScreenEntries.h"
#include "tvCPUSegmentIntegration.h"
#include "tvIsoSurface.h"
#include "tvWalk.h"

#include "tvBlendModes.h"
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include <mutex>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tv
{
struct CPURayCaster::Impl
{
  // Topology (per mesh).
  std::vector<TetRecord> Tets;
  std::vector<float> P; // 3 per point, relative to Center, and one unused float (ToFrame4)
  double Center[3] = { 0, 0, 0 };
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 }; // relative to Center
  double Diag = 1.0;
  std::vector<int64_t> Boundary;
  tv::BVH BoundaryTree;
  tv::BVH TetTree;
  std::atomic<bool> HaveTetTree{ false };
  std::mutex TreeLock;
  bool Overlaps = false;
  vtkIdType MaxSteps = 1000;
  // Scalars (per mesh and array).
  std::vector<float> S;
  bool PointScalars = true;
  // Empty-space skipping (tvCPUEmptySpace.cxx), per transfer function and scalars: the
  // records of the walked tets mark a skipped neighbour as NSkipped(n) (< -1), the skipped
  // tets' bits are set in Skipped, and the walk re-enters the walked tets through the faces
  // of VisibleTree (boundary faces of walked tets and faces into skipped tets; its items are
  // the faces, tet * 4 + face).
  bool SkipDirty = true;
  bool SkipActive = false;
  vtkIdType SkippedTets = 0;
  std::vector<uint64_t> Skipped;
  tv::BVH VisibleTree;
  // The frame's entry faces per tile of pixels (tvCPUScreenEntries.h), built by Render.
  cpu::ScreenEntries Screen;
  // Transfer function.
  cpu::TransferFunction TF;
  // Blend mode (tvBlendModes.h): its kernels read the exact TF (SetTransferFunction's).
  tv::blend::Params Blend;
  const vtkTetraTransferFunction* BlendTF = nullptr;
  bool Blending() const { return this->BlendTF && this->Blend.Mode != tv::blend::Composite; }
  // Clipping planes (tvClipPlanes.h), in the rays' frame.
  tv::clip::Planes Clip;
  // Isosurfaces (tvIsoSurface.h, composite only; tvCPUIsoSurface.cxx); shading reads the
  // tets' gradients of Mesh (SetMesh's).
  tv::iso::Model Iso;
  const vtkTetraMesh* Mesh = nullptr;

  /// Whether [lo, hi] holds an isovalue whose surface is visible (opacity > 0).
  bool IsoVisibleIn(float lo, float hi) const;

  // Shading (tvShading.h, tvCPUShading.cxx): the model in the rays' frame and the normals,
  // 3 floats per tet (flat) or per point (smooth), built for NormalsMesh at NormalsTime.
  tv::shade::Model Shade;
  std::vector<float> Normals;
  const vtkTetraMesh* NormalsMesh = nullptr;
  vtkMTimeType NormalsTime = 0;
  bool NormalsSmooth = false;
  bool Shading() const { return this->Shade.Active && !this->Normals.empty(); }

  const float* Pt(int32_t id) const { return this->P.data() + 3 * static_cast<size_t>(id); }

  /// A record's neighbour entry of a skipped neighbour, and back (an involution on < -1).
  static int32_t NSkipped(int32_t n) { return -2 - n; }
  /// The neighbour entry n (neighbour * 4 + face back, or -1), whether skipped or not.
  static int32_t NAny(int32_t n) { return n < -1 ? NSkipped(n) : n; }
  /// Whether a ray may jump the skipped tets (not in the other blend modes, nor with overlaps).
  bool RaysSkip() const { return this->SkipActive && !this->Blending() && !this->Overlaps; }
  bool IsSkipped(int64_t t) const
  {
    return this->SkipActive && ((this->Skipped[t >> 6] >> (t & 63)) & 1u);
  }

  /// The BVH of the faces (tet * 4 + face) of `faces`, boxes padded as the mesh's.
  void BuildFaceTree(const std::vector<int64_t>& faces, tv::BVH& tree) const;

  /// (Re)build the empty-space skipping for the current transfer function and scalars.
  void BuildEmptySpace();

  /// x relative to Center.
  vtkIdType Locate(const double x[3], double lambda[4]) const
  {
    if (!this->HaveTetTree.load())
    {
      return -1;
    }
    return tv::walk::Locate(
      this->TetTree, x, -1e-7, 1e-6,
      [this](int64_t t, double p[4][3])
      {
        for (int i = 0; i < 4; ++i)
        {
          const float* q = this->Pt(this->Tets[t].V[i]);
          p[i][0] = q[0];
          p[i][1] = q[1];
          p[i][2] = q[2];
        }
      },
      lambda);
  }
};

namespace cpu
{
// The Plücker side of a -> b for the ray through the frame's origin along +z: exact sign.
inline double Side(const float* a, const float* b)
{
  return static_cast<double>(a[0]) * b[1] - static_cast<double>(a[1]) * b[0];
}

// The walk of one ray in its frame: x, y across the ray, z the distance along it from O.
struct RayWalker
{
  using Real = float;
  const CPURayCaster::Impl& C;
  float O[3];          // origin of the frame, relative to the mesh centre
  float E[3][3];       // e1, e2, unit direction (right-handed)
  double Od[3], Dd[3]; // the same in double for the BVH (t = z)
  double Eps = 0.0, ZeroStep = 0.0, RecoverStep = 0.0;
  bool Overlaps = false, PointScalars = true;
  bool Skip = false; // this ray jumps the skipped tets (empty-space skipping)
  // The pixel's entry candidates (tvCPUScreenEntries.h), NCand of them; -1: the BVH's query.
  const ScreenEntries::Candidate* Cand = nullptr;
  int NCand = -1;
  vtkIdType MaxSteps = 0;
  double Tc = 0.0, Len = 1.0; // ray parameter t = Tc + z / Len
  tv::walk::Chain Chain;
  double OpaqueHit = -1.0;             // ray parameter of the first opaque isosurface, or -1
  tv::blend::Accumulator Acc;          // the blend mode's per-ray state
  std::vector<tv::LinearPiece> Pieces; // scratch of the blend integrals

  explicit RayWalker(const CPURayCaster::Impl& c)
    : C(c)
    , Eps(1e-6 * c.Diag)
    , RecoverStep(1e-5 * c.Diag)
    , Overlaps(c.Overlaps)
    , PointScalars(c.PointScalars)
    , MaxSteps(c.MaxSteps)
  {
  }

  // A vertex must have one frame position per ray, in every inlined copy (LoadTet's and
  // BoundaryFaces'): the module is compiled with -ffp-contract=off (cmake), since a compiler
  // free to fuse these sums into multiply-adds may fuse them differently at each copy. Each
  // coordinate is (a e_0 + b e_1) + c e_2 in float, in this order, on SSE2 as one vector
  // (lane k the frame's axis k) and elsewhere lane by lane: the same operations either way.
#if defined(__SSE2__)
  __m128 O4, EC[3]; // the origin, and the frame's axes as columns (lane k: E[k][c])

  /// Set O4 and EC from O and E (SetRay).
  void SetVectors()
  {
    this->O4 = _mm_setr_ps(this->O[0], this->O[1], this->O[2], 0.0f);
    for (int c = 0; c < 3; ++c)
    {
      this->EC[c] = _mm_setr_ps(this->E[0][c], this->E[1][c], this->E[2][c], 0.0f);
    }
  }

  /// Point id in the frame: lanes (x, y, z, unused). P holds one float past its last point.
  __m128 ToFrame4(int32_t id) const
  {
    const __m128 d = _mm_sub_ps(_mm_loadu_ps(C.Pt(id)), this->O4);
    const __m128 a = _mm_shuffle_ps(d, d, _MM_SHUFFLE(0, 0, 0, 0));
    const __m128 b = _mm_shuffle_ps(d, d, _MM_SHUFFLE(1, 1, 1, 1));
    const __m128 c = _mm_shuffle_ps(d, d, _MM_SHUFFLE(2, 2, 2, 2));
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a, this->EC[0]), _mm_mul_ps(b, this->EC[1])),
      _mm_mul_ps(c, this->EC[2]));
  }

  void ToFrame(int32_t id, float x[3]) const
  {
    alignas(16) float v[4];
    _mm_store_ps(v, this->ToFrame4(id));
    x[0] = v[0];
    x[1] = v[1];
    x[2] = v[2];
  }
#else
  void SetVectors() {}

  void ToFrame(int32_t id, float x[3]) const
  {
    const float* p = C.Pt(id);
    const float a = p[0] - O[0], b = p[1] - O[1], c = p[2] - O[2];
    x[0] = a * E[0][0] + b * E[0][1] + c * E[0][2];
    x[1] = a * E[1][0] + b * E[1][1] + c * E[1][2];
    x[2] = a * E[2][0] + b * E[2][1] + c * E[2][2];
  }
#endif

  // tv::walk geometry.
  const int32_t* Vertices(vtkIdType t) const
  {
    return C.Tets[t].V;
  }
  int Back(vtkIdType t, int f) const
  {
    return CPURayCaster::Impl::NAny(C.Tets[t].N[f]) & 3;
  }
  float CellScalar(vtkIdType t) const
  {
    return C.S[t];
  }
  float ScalarAt(vtkIdType tet, const int32_t* ids, const double* w, int n) const
  {
    if (!this->PointScalars)
    {
      return C.S[tet];
    }
    float s = 0.0f;
    for (int k = 0; k < n; ++k)
    {
      s += static_cast<float>(w[k]) * C.S[ids[k]];
    }
    return s;
  }

  // Every vertex is transformed on every visit (no cache of the last tet's vertices: its
  // lookup cost more in mispredicted branches than the transform); ToFrame is deterministic,
  // so a vertex has the same frame coordinates in every tet and boundary face.
  unsigned LoadTet(vtkIdType t, double fs[4][3], double z[4], int32_t nb[4]) const
  {
    const CPURayCaster::TetRecord& r = C.Tets[t];
#if defined(__SSE2__)
    // The neighbours' ids, four at a time: NAny (for a ray that does not skip), then
    // n >= 0 ? n >> 2 : -1.
    const __m128i raw = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r.N));
    const __m128i minus1 = _mm_set1_epi32(-1);
    const __m128i skipped =
      this->Skip ? _mm_setzero_si128() : _mm_cmplt_epi32(raw, minus1); // NAny's n < -1
    const __m128i n = _mm_or_si128(_mm_and_si128(skipped, _mm_sub_epi32(_mm_set1_epi32(-2), raw)),
      _mm_andnot_si128(skipped, raw));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(nb),
      _mm_or_si128(_mm_srai_epi32(n, 2), _mm_cmplt_epi32(n, _mm_setzero_si128())));
#else
    for (int k = 0; k < 4; ++k)
    {
      // A skipped neighbour is a boundary for a skipping ray, a neighbour for the others.
      const int32_t n = this->Skip ? r.N[k] : CPURayCaster::Impl::NAny(r.N[k]);
      nb[k] = n >= 0 ? (n >> 2) : -1;
    }
#endif
#if defined(__GNUC__)
    // The next tet is one of the neighbours: fetch their records while this one is worked
    // on (the walk is a chain of dependent loads otherwise). A boundary (-1) fetches the
    // record before the first, which a prefetch may.
    const char* base = reinterpret_cast<const char*>(C.Tets.data());
    for (int k = 0; k < 4; ++k)
    {
      __builtin_prefetch(base + static_cast<intptr_t>(nb[k]) * static_cast<intptr_t>(sizeof(r)));
    }
#endif
    // The six edge sides s = (01, 02, 03, 12, 13, 23).
#if defined(__SSE2__)
    // Per vertex (x, y) in double; two sides per vector: x_i y_j - y_i x_j, the products exact
    // and the difference rounded once, as Side.
    __m128d X[4], Y[4]; // (x, y) and (y, x)
    for (int k = 0; k < 4; ++k)
    {
      const __m128 v = this->ToFrame4(r.V[k]);
      X[k] = _mm_cvtps_pd(v);
      Y[k] = _mm_shuffle_pd(X[k], X[k], 1);
      z[k] = _mm_cvtss_f32(_mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 2, 2, 2)));
    }
    auto pair = [](__m128d a, __m128d b)
    {
      // a = (x_i y_j, y_i x_j), b = (x_k y_l, y_k x_l): (side ij, side kl).
      return _mm_sub_pd(_mm_unpacklo_pd(a, b), _mm_unpackhi_pd(a, b));
    };
    const __m128d s0 = pair(_mm_mul_pd(X[0], Y[1]), _mm_mul_pd(X[0], Y[2])); // 01, 02
    const __m128d s1 = pair(_mm_mul_pd(X[0], Y[3]), _mm_mul_pd(X[1], Y[2])); // 03, 12
    const __m128d s2 = pair(_mm_mul_pd(X[1], Y[3]), _mm_mul_pd(X[2], Y[3])); // 13, 23
    // FaceSides as six pairs of its twelve sides: (12, 23), (-13, 03), (-23, -02), (01, 13),
    // (-03, 02), (-12, -01) (the negations exact sign flips, as FaceSides').
    const __m128d sign = _mm_set1_pd(-0.0);
    const __m128d n0 = _mm_xor_pd(s0, sign), n1 = _mm_xor_pd(s1, sign), n2 = _mm_xor_pd(s2, sign);
    double* f = fs[0];
    _mm_storeu_pd(f, _mm_unpackhi_pd(s1, s2));
    _mm_storeu_pd(f + 2, _mm_shuffle_pd(n2, s1, 0));
    _mm_storeu_pd(f + 4, _mm_unpackhi_pd(n2, n0));
    _mm_storeu_pd(f + 6, _mm_unpacklo_pd(s0, s2));
    _mm_storeu_pd(f + 8, _mm_shuffle_pd(n1, s0, 2));
    _mm_storeu_pd(f + 10, _mm_shuffle_pd(n1, n0, 1));
    // The signs from the registers (the next tet's id waits on them, not on a store's
    // round trip through memory).
    const __m128d zero = _mm_setzero_pd();
    auto bits = [](__m128d m0, __m128d m1, __m128d m2)
    {
      return static_cast<unsigned>(_mm_movemask_pd(m0)) |
        (static_cast<unsigned>(_mm_movemask_pd(m1)) << 2) |
        (static_cast<unsigned>(_mm_movemask_pd(m2)) << 4);
    };
    const unsigned pos =
      bits(_mm_cmpgt_pd(s0, zero), _mm_cmpgt_pd(s1, zero), _mm_cmpgt_pd(s2, zero));
    const unsigned neg =
      bits(_mm_cmplt_pd(s0, zero), _mm_cmplt_pd(s1, zero), _mm_cmplt_pd(s2, zero));
    return tv::walk::FaceClasses(pos, neg);
#else
    double s[6];
    float X[4][3];
    for (int k = 0; k < 4; ++k)
    {
      this->ToFrame(r.V[k], X[k]);
      z[k] = X[k][2];
    }
    int e = 0;
    for (int i = 0; i < 4; ++i)
    {
      for (int j = i + 1; j < 4; ++j)
      {
        s[e++] = Side(X[i], X[j]);
      }
    }
    tv::walk::FaceSides(s, fs);
    return tv::walk::FaceClasses(s);
#endif
  }

  vtkIdType Locate(double z, bool start, float& s) const
  {
    double x[3], lambda[4];
    bool inBox = C.HaveTetTree.load();
    for (int k = 0; k < 3; ++k)
    {
      x[k] = this->Od[k] + z * this->Dd[k];
      const double pad = 1e-6 * C.Diag;
      inBox = inBox && x[k] >= C.Bounds[2 * k] - pad && x[k] <= C.Bounds[2 * k + 1] + pad;
    }
    vtkIdType t = (!start || inBox) ? C.Locate(x, lambda) : -1;
    if (t >= 0 && this->Skip && C.IsSkipped(t))
    {
      t = -1; // a skipping ray starts at the next walked tet (NextEntry)
    }
    if (t >= 0)
    {
      s = this->ScalarAt(t, C.Tets[t].V, lambda, 4);
    }
    return t;
  }

  template <class Leaf>
  void BoundaryFaces(double lo, double& hi, Leaf&& leaf) const
  {
    // Face bf (tet * 4 + face) tested in the ray's frame.
    auto face = [&](int64_t bf, double& h)
    {
      const vtkIdType t = static_cast<vtkIdType>(bf >> 2);
      const int f = static_cast<int>(bf & 3);
      const int32_t* v = C.Tets[t].V;
      const int* fv = vtkTetraMesh::FaceVertex[f];
      const int32_t ids[3] = { v[fv[0]], v[fv[1]], v[fv[2]] };
      float X[3][3];
      for (int k = 0; k < 3; ++k)
      {
        this->ToFrame(ids[k], X[k]);
      }
      const double e[3] = { Side(X[0], X[1]), Side(X[1], X[2]), Side(X[2], X[0]) };
      const double zv[3] = { X[0][2], X[1][2], X[2][2] };
      leaf(t, f, ids, e, zv, h);
    };
    if (this->NCand >= 0)
    {
      // The faces projected onto the pixel (a superset of those the ray crosses), by least
      // depth: those wholly before lo skipped, the scan ended at the first beyond hi.
      const double* r = C.Screen.DepthRow;
      const double k0 = r[3] + r[0] * (this->Od[0] + C.Center[0]) +
        r[1] * (this->Od[1] + C.Center[1]) + r[2] * (this->Od[2] + C.Center[2]);
      const double k1 = r[0] * this->Dd[0] + r[1] * this->Dd[1] + r[2] * this->Dd[2];
      // (Depth increases along the ray, k1 > 0, for every camera that has near and far
      // points in front of the eye; the general case is kept for safety.)
      const double tol = C.Screen.DepthTolerance;
      const double a = k0 + k1 * lo;
      for (int k = 0; k < this->NCand; ++k)
      {
        const ScreenEntries::Candidate& c = this->Cand[k];
        const double b = k0 + k1 * hi;
        if (c.DepthMin > std::max(a, b) + tol)
        {
          if (k1 >= 0.0)
          {
            break;
          }
          continue;
        }
        if (c.DepthMax >= std::min(a, b) - tol)
        {
          face(c.Face, hi);
        }
      }
      return;
    }
    // The visible boundary's tree holds the faces themselves (tvCPUEmptySpace.cxx).
    const bool skip = this->Skip;
    const tv::BVH& tree = skip ? C.VisibleTree : C.BoundaryTree;
    tree.Ray(this->Od, this->Dd, lo, hi,
      [&](int64_t item, double& h) { face(skip ? item : C.Boundary[item], h); });
  }

  /**
   * The segment of tet `cur` from z0 (scalar s0) to z1 (s1) split at the isosurfaces it
   * crosses (tv::iso::IntegrateWithSurfaces, tvCPUIsoSurface.cxx) and composited behind
   * rgba. True when an opaque surface ends the ray there (OpaqueHit set).
   */
  bool IntegrateWithSurfaces(
    vtkIdType cur, int mode, float s0, float s1, double z0, double z1, float rgba[4], int& hint);

  /// The frame of the ray origin + t dir; false for a degenerate one. [zmin, zmax]: [tmin, tmax].
  bool SetRay(const double origin[3], const double dir[3], double tmin, double tmax, double& zmin,
    double& zmax);

  /**
   * Trace's setup of the ray origin + t dir over [tmin, tmax]: rgba cleared, the frame set,
   * [zmin, zmax] the walk's range and zkeep where the clipping planes let segments begin.
   * False when nothing of the ray is walked.
   */
  bool Begin(const double origin[3], const double dir[3], double tmin, double tmax, float rgba[4],
    double& zmin, double& zmax, double& zkeep);

  /// Whether Trace takes the plain volume's path (no segments recorded, composite, no
  /// isosurface, no shading, no clipping plane cutting the ray's start).
  bool Plain(bool segments, double zmin, double zkeep) const;

  /**
   * Trace origin + t dir over [tmin, tmax]. rgba: premultiplied, front to back; stops once
   * alpha >= termination (> 1: never). segs: the segments (tests).
   */
  bool Trace(const double origin[3], const double dir[3], double tmin, double tmax, int mode,
    double termination, std::vector<CPURayCaster::Segment>* segs, float rgba[4]);

  /**
   * The segment of tet `cur` from z0 (scalar s0) to z1 (s1) integrated and shaded
   * (tvShading.h) into `piece`; false when nothing was integrated.
   */
  bool ShadedPiece(vtkIdType cur, double z0, double z1, double s0, double s1, int mode,
    double piece[4], int& hint);

  /**
   * The segment of tet `cur` from z0 (scalar s0) to z1 (s1) integrated, shaded
   * (tvShading.h) and composited into rgba; false when nothing was integrated.
   */
  bool ShadeAndComposite(
    vtkIdType cur, double z0, double z1, float s0, float s1, int mode, float rgba[4], int& hint);

  /// Trace with empty-space skipping where the mesh has it and the blend mode allows it.
  bool TraceSkipping(const double origin[3], const double dir[3], double tmin, double tmax,
    int mode, double termination, float rgba[4])
  {
    this->Skip = C.RaysSkip();
    const bool ok = this->Trace(origin, dir, tmin, tmax, mode, termination, nullptr, rgba);
    this->Skip = false;
    return ok;
  }
};

/**
 * Two rays traced as RayWalker::Trace traces each (tmin 0, no segments; with
 * emptySpaceSkipping as TraceSkipping): w[k] traces origin[k] + t dir[k] over [0, tmax[k]]
 * into rgba[k], ok[k] its return. Where both take the
 * plain volume's path their walks advance in turn, a step of each (their steps are
 * independent chains of dependent loads, which the processor overlaps); the images are the
 * same.
 */
void TracePair(RayWalker* w[2], const double* origin[2], const double* dir[2], const double tmax[2],
  int mode, double termination, bool emptySpaceSkipping, float* rgba[2], bool ok[2]);
} // namespace cpu
} // namespace tv

#endif
