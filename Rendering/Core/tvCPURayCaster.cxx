// SPDX-License-Identifier: BSD-3-Clause
#include "tvCPURayCaster.h"

#include "tvBlendModes.h"
#include "tvCPUSegmentIntegration.h"
#include "tvRayTet.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#if __has_include("vtkSMP.h")
#include "vtkSMP.h" // VTK_SMP_ENABLE_STDTHREAD (VTK >= 9.1)
#endif
#include "vtkSMPTools.h"
#include "vtkVersionMacros.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace tv
{
namespace
{
constexpr int MaxChain = 96; // tets visited at one ray parameter (around a vertex)
constexpr int Tile = 16;

inline double Volume6(const double* a, const double* b, const double* c, const double* d)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
    u[2] * (v[0] * w[1] - v[1] * w[0]);
}

// The Plücker side of a -> b for the ray through the frame's origin along +z: exact sign.
inline double Side(const float* a, const float* b)
{
  return static_cast<double>(a[0]) * b[1] - static_cast<double>(a[1]) * b[0];
}
} // namespace

struct CPURayCaster::Impl
{
  // Topology (per mesh).
  std::vector<TetRecord> Tets;
  std::vector<float> P; // 3 per point, relative to Center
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
  // Transfer function.
  cpu::TransferFunction TF;
  // Blend mode (tvBlendModes.h): its kernels read the exact TF (SetTransferFunction's).
  tv::blend::Params Blend;
  const vtkTetraTransferFunction* BlendTF = nullptr;
  bool Blending() const { return this->BlendTF && this->Blend.Mode != tv::blend::Composite; }

  const float* Pt(int32_t id) const { return this->P.data() + 3 * static_cast<size_t>(id); }

  float ScalarAt(vtkIdType tet, const int32_t* ids, const float* w, int n) const
  {
    if (!this->PointScalars)
    {
      return this->S[tet];
    }
    float s = 0.0f;
    for (int k = 0; k < n; ++k)
    {
      s += w[k] * this->S[ids[k]];
    }
    return s;
  }

  // Barycentric coordinates of x (relative to Center) in tet t; false for a degenerate tet.
  bool Barycentric(vtkIdType t, const double x[3], double l[4]) const
  {
    const int32_t* v = this->Tets[t].V;
    double p[4][3];
    for (int i = 0; i < 4; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        p[i][k] = this->Pt(v[i])[k];
      }
    }
    const double vol = Volume6(p[0], p[1], p[2], p[3]);
    double e = 0.0;
    for (int i = 0; i < 3; ++i)
    {
      e = std::max(e, std::fabs(p[1][i] - p[0][i]) + std::fabs(p[2][i] - p[0][i]) +
          std::fabs(p[3][i] - p[0][i]));
    }
    if (!(std::fabs(vol) > 1e-12 * e * e * e))
    {
      return false;
    }
    l[0] = Volume6(x, p[1], p[2], p[3]) / vol;
    l[1] = Volume6(p[0], x, p[2], p[3]) / vol;
    l[2] = Volume6(p[0], p[1], x, p[3]) / vol;
    l[3] = Volume6(p[0], p[1], p[2], x) / vol;
    return true;
  }

  vtkIdType Locate(const double x[3], double lambda[4]) const
  {
    if (!this->HaveTetTree.load() || this->TetTree.Empty())
    {
      return -1;
    }
    vtkIdType best = -1;
    double bestMin = -1e-7;
    this->TetTree.Point(x, [&](int64_t t) {
      double l[4];
      if (!this->Barycentric(t, x, l))
      {
        return false;
      }
      const double m = std::min(std::min(l[0], l[1]), std::min(l[2], l[3]));
      if (m > bestMin)
      {
        bestMin = m;
        best = t;
        std::copy(l, l + 4, lambda);
      }
      return m > 1e-6; // well inside: no better answer
    });
    return best;
  }
};

namespace
{
// The walk of one ray in its frame: x, y across the ray, z the distance along it from O.
struct Walker
{
  const CPURayCaster::Impl& C;
  float O[3];    // origin of the frame, relative to the mesh centre
  float E[3][3]; // e1, e2, unit direction (right-handed)
  double Od[3], Dd[3]; // the same in double for the BVH (t = z)
  double Eps = 0.0;
  vtkIdType Chain[MaxChain];
  int NChain = 0;
  tv::blend::Accumulator Acc;          // the blend mode's per-ray state
  std::vector<tv::LinearPiece> Pieces; // scratch of the blend integrals

  explicit Walker(const CPURayCaster::Impl& c)
    : C(c)
  {
  }

  void ToFrame(int32_t id, float x[3]) const
  {
    const float* p = C.Pt(id);
    const float a = p[0] - O[0], b = p[1] - O[1], c = p[2] - O[2];
    x[0] = a * E[0][0] + b * E[0][1] + c * E[0][2];
    x[1] = a * E[1][0] + b * E[1][1] + c * E[1][2];
    x[2] = a * E[2][0] + b * E[2][1] + c * E[2][2];
  }

  bool InChain(vtkIdType t) const
  {
    for (int i = 0; i < this->NChain; ++i)
    {
      if (this->Chain[i] == t)
      {
        return true;
      }
    }
    return false;
  }

  void Push(vtkIdType t, bool& ok)
  {
    if (this->NChain >= MaxChain)
    {
      ok = false;
      this->NChain = 0;
    }
    this->Chain[this->NChain++] = t;
  }

  // The nearest boundary face entered through at z >= zlo (not a tet of the chain); when
  // `ordered` (overlaps), the first in (z, tet) order strictly after (zlo, afterTet).
  bool NextEntry(double zlo, double zhi, vtkIdType& tet, int& face, double& z, float& s,
    bool ordered = false, vtkIdType afterTet = -1) const
  {
    double best = zhi + this->Eps;
    bool found = false;
    double thi = best;
    C.BoundaryTree.Ray(this->Od, this->Dd, zlo - this->Eps, thi, [&](int64_t item, double& hi) {
      const int64_t bf = C.Boundary[item];
      const vtkIdType t = static_cast<vtkIdType>(bf >> 2);
      const int f = static_cast<int>(bf & 3);
      const int32_t* v = C.Tets[t].V;
      const int32_t ids[3] = { v[vtkTetraMesh::FaceVertex[f][0]], v[vtkTetraMesh::FaceVertex[f][1]],
        v[vtkTetraMesh::FaceVertex[f][2]] };
      float X[3][3];
      for (int k = 0; k < 3; ++k)
      {
        this->ToFrame(ids[k], X[k]);
      }
      const double sab = Side(X[0], X[1]), sbc = Side(X[1], X[2]), sca = Side(X[2], X[0]);
      if (tv::Classify(sab, sbc, sca) != tv::Crossing::Entering)
      {
        return;
      }
      double wd[3];
      tv::CrossingWeights(sab, sbc, sca, wd);
      const double zf = wd[0] * X[0][2] + wd[1] * X[1][2] + wd[2] * X[2][2];
      if (ordered)
      {
        if (zf < zlo || (zf == zlo && t <= afterTet) || zf > best ||
          (found && zf == best && t >= tet))
        {
          return;
        }
      }
      else if (zf < zlo - this->Eps || zf >= best || this->InChain(t))
      {
        return;
      }
      best = zf;
      hi = zf + this->Eps;
      tet = t;
      face = f;
      const float w[3] = { static_cast<float>(wd[0]), static_cast<float>(wd[1]),
        static_cast<float>(wd[2]) };
      s = C.ScalarAt(t, ids, w, 3);
      found = true;
    });
    z = ordered ? best : std::max(best, zlo);
    return found;
  }

  // The face through which the ray leaves `tet` (entered through `entry`, -1: none), the
  // reference's rules (tvReferenceWalk.h ExitFace). -1 when every way out leads back into
  // the chain. X: the tet's vertices in the ray frame.
  int ExitFace(vtkIdType tet, int entry, const float X[4][3], double w[3]) const
  {
    double side[4][4];
    for (int i = 0; i < 4; ++i)
    {
      side[i][i] = 0.0;
      for (int j = i + 1; j < 4; ++j)
      {
        side[i][j] = Side(X[i], X[j]);
        side[j][i] = -side[i][j];
      }
    }
    const int32_t* nbs = C.Tets[tet].N;
    tv::Crossing out = tv::Crossing::Leaving;
    if (entry >= 0)
    {
      const int* fv = vtkTetraMesh::FaceVertex[entry];
      if (tv::Classify(side[fv[0]][fv[1]], side[fv[1]][fv[2]], side[fv[2]][fv[0]]) ==
        tv::Crossing::Leaving)
      {
        out = tv::Crossing::Entering;
      }
    }
    // Fast path: one face whose interior the ray leaves through, into a tet not in the chain.
    if (out == tv::Crossing::Leaving)
    {
      int only = -1, count = 0;
      for (int f = 0; f < 4; ++f)
      {
        if (f == entry)
        {
          continue;
        }
        const int* fv = vtkTetraMesh::FaceVertex[f];
        const double e0 = side[fv[0]][fv[1]], e1 = side[fv[1]][fv[2]], e2 = side[fv[2]][fv[0]];
        if (e0 > 0.0 && e1 > 0.0 && e2 > 0.0)
        {
          only = f;
          ++count;
        }
      }
      if (count == 1 && (nbs[only] < 0 || !this->InChain(nbs[only] >> 2)))
      {
        const int* fv = vtkTetraMesh::FaceVertex[only];
        tv::CrossingWeights(side[fv[0]][fv[1]], side[fv[1]][fv[2]], side[fv[2]][fv[0]], w);
        return only;
      }
    }
    int best = -1;
    double bestKey[4] = { 0, 0, 0, 0 };
    double bestE[3] = { 0, 0, 0 };
    for (int f = 0; f < 4; ++f)
    {
      if (f == entry)
      {
        continue;
      }
      const int* fv = vtkTetraMesh::FaceVertex[f];
      const double e[3] = { side[fv[0]][fv[1]], side[fv[1]][fv[2]], side[fv[2]][fv[0]] };
      const tv::Crossing cr = tv::Classify(e[0], e[1], e[2]);
      const int32_t nb = nbs[f] >= 0 ? (nbs[f] >> 2) : -1;
      if (nb >= 0 && this->InChain(nb))
      {
        continue;
      }
      const double mn = std::min(e[0], std::min(e[1], e[2]));
      const double mx = std::max(e[0], std::max(e[1], e[2]));
      const double sum = e[0] + e[1] + e[2];
      double key[4];
      if (cr != tv::Crossing::None)
      {
        const bool leaving = cr == tv::Crossing::Leaving;
        key[0] = cr == out ? 0 : 1;
        key[1] = (leaving ? mn > 0 : mx < 0) ? 0 : 1;
        key[3] = leaving ? -sum : sum;
      }
      else
      {
        const double a = std::fabs(e[0]) + std::fabs(e[1]) + std::fabs(e[2]);
        key[0] = 2;
        key[1] = 0;
        key[3] = a > 0 ? -std::max(mn, -mx) / a : 1.0;
      }
      key[2] = nb >= 0 ? 0 : 1;
      if (best < 0 || std::lexicographical_compare(key, key + 4, bestKey, bestKey + 4))
      {
        best = f;
        std::copy(key, key + 4, bestKey);
        std::copy(e, e + 3, bestE);
      }
    }
    if (best < 0)
    {
      return -1;
    }
    double e[3] = { bestE[0], bestE[1], bestE[2] };
    if (bestKey[0] == 2)
    {
      const double sgn = (e[0] + e[1] + e[2]) >= 0 ? 1.0 : -1.0;
      for (double& x : e)
      {
        x = std::max(sgn * x, 0.0);
      }
      if (e[0] + e[1] + e[2] == 0.0)
      {
        e[0] = e[1] = e[2] = 1.0;
      }
    }
    tv::CrossingWeights(e[0], e[1], e[2], w);
    return best;
  }

  /**
   * Trace origin + t dir over [tmin, tmax]. rgba: premultiplied, front to back; stops once
   * alpha >= termination (> 1: never). segs: the segments (tests).
   */
  bool Trace(const double origin[3], const double dir[3], double tmin, double tmax, int mode,
    double termination, std::vector<CPURayCaster::Segment>* segs, float rgba[4])
  {
    if (!C.Blending())
    {
      return this->Walk(origin, dir, tmin, tmax, mode, termination, segs, rgba);
    }
    this->Acc = tv::blend::Accumulator();
    const bool ok = this->Walk(origin, dir, tmin, tmax, mode, 2.0, segs, rgba);
    double c[4];
    tv::blend::Resolve(*C.BlendTF, C.Blend, this->Acc, c);
    for (int k = 0; k < 4; ++k)
    {
      rgba[k] = static_cast<float>(c[k]);
    }
    return ok;
  }

  /// The walk; composites each segment, or accumulates it for the blend mode.
  bool Walk(const double origin[3], const double dir[3], double tmin, double tmax, int mode,
    double termination, std::vector<CPURayCaster::Segment>* segs, float rgba[4])
  {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0f;
    const double DD = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];
    if (!(tmax > tmin) || !(DD > 0.0) || !std::isfinite(DD))
    {
      return true;
    }
    const double len = std::sqrt(DD);
    // The frame's origin: the point of the line nearest the mesh centre.
    double rel[3];
    for (int k = 0; k < 3; ++k)
    {
      rel[k] = C.Center[k] - origin[k];
    }
    const double tc = (rel[0] * dir[0] + rel[1] * dir[1] + rel[2] * dir[2]) / DD;
    double d[3], e1[3], e2[3];
    for (int k = 0; k < 3; ++k)
    {
      d[k] = dir[k] / len;
      this->Od[k] = origin[k] + tc * dir[k] - C.Center[k];
      this->O[k] = static_cast<float>(this->Od[k]);
      this->Od[k] = this->O[k];
    }
    // e1 perpendicular to d, e2 = d x e1 (so that e1 x e2 = d).
    const int a = std::fabs(d[0]) <= std::fabs(d[1]) && std::fabs(d[0]) <= std::fabs(d[2])
      ? 0
      : (std::fabs(d[1]) <= std::fabs(d[2]) ? 1 : 2);
    double ax[3] = { 0, 0, 0 };
    ax[a] = 1.0;
    e1[0] = ax[1] * d[2] - ax[2] * d[1];
    e1[1] = ax[2] * d[0] - ax[0] * d[2];
    e1[2] = ax[0] * d[1] - ax[1] * d[0];
    const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (double& x : e1)
    {
      x /= n1;
    }
    e2[0] = d[1] * e1[2] - d[2] * e1[1];
    e2[1] = d[2] * e1[0] - d[0] * e1[2];
    e2[2] = d[0] * e1[1] - d[1] * e1[0];
    for (int k = 0; k < 3; ++k)
    {
      this->E[0][k] = static_cast<float>(e1[k]);
      this->E[1][k] = static_cast<float>(e2[k]);
      this->E[2][k] = static_cast<float>(d[k]);
      this->Dd[k] = this->E[2][k];
    }
    this->Eps = 1e-6 * C.Diag;
    const double zmin = (tmin - tc) * len, zmax = (tmax - tc) * len;
    const auto toT = [tc, len](double z) { return tc + z / len; };
    bool ok = true;
    this->NChain = 0;

    vtkIdType cur = -1;
    int entry = -1;
    double zcur = zmin;
    float scur = 0.0f;
    double x0[3];
    bool inBox = C.HaveTetTree.load();
    for (int k = 0; k < 3; ++k)
    {
      x0[k] = this->Od[k] + zmin * this->Dd[k];
      const double pad = 1e-6 * C.Diag;
      inBox = inBox && x0[k] >= C.Bounds[2 * k] - pad && x0[k] <= C.Bounds[2 * k + 1] + pad;
    }
    double lambda[4];
    if (inBox && (cur = C.Locate(x0, lambda)) >= 0)
    {
      const float l[4] = { static_cast<float>(lambda[0]), static_cast<float>(lambda[1]),
        static_cast<float>(lambda[2]), static_cast<float>(lambda[3]) };
      scur = C.ScalarAt(cur, C.Tets[cur].V, l, 4);
    }
    else if (!this->NextEntry(zmin, zmax, cur, entry, zcur, scur, C.Overlaps))
    {
      return true;
    }
    double layerZ = zcur;
    vtkIdType layerTet = cur;
    int recoveries = 0;
    float X[4][3];
    for (vtkIdType step = 0; step < C.MaxSteps; ++step)
    {
      const int32_t* v = C.Tets[cur].V;
      for (int k = 0; k < 4; ++k)
      {
        this->ToFrame(v[k], X[k]);
      }
      double wd[3];
      const int f = this->ExitFace(cur, entry, X, wd);
      if (f < 0)
      {
        // Lost (every way out leads back into the chain): recover just ahead.
        ok = false;
        if (++recoveries > 8)
        {
          return false;
        }
        const double z = zcur + 10.0 * this->Eps;
        double x[3];
        for (int k = 0; k < 3; ++k)
        {
          x[k] = this->Od[k] + z * this->Dd[k];
        }
        this->NChain = 0;
        entry = -1;
        cur = C.Locate(x, lambda);
        zcur = z;
        if (cur >= 0)
        {
          const float l[4] = { static_cast<float>(lambda[0]), static_cast<float>(lambda[1]),
            static_cast<float>(lambda[2]), static_cast<float>(lambda[3]) };
          scur = C.ScalarAt(cur, C.Tets[cur].V, l, 4);
        }
        else if (!this->NextEntry(z, zmax, cur, entry, zcur, scur))
        {
          return false;
        }
        continue;
      }
      const int* fv = vtkTetraMesh::FaceVertex[f];
      double ze = wd[0] * X[fv[0]][2] + wd[1] * X[fv[1]][2] + wd[2] * X[fv[2]][2];
      if (ze <= zcur)
      {
        ze = zcur; // through an edge or a vertex, or a flat tet: a zero-length step
      }
      const int32_t ids[3] = { v[fv[0]], v[fv[1]], v[fv[2]] };
      const float w[3] = { static_cast<float>(wd[0]), static_cast<float>(wd[1]),
        static_cast<float>(wd[2]) };
      float se = C.ScalarAt(cur, ids, w, 3);
      const bool last = ze >= zmax;
      if (last)
      {
        se = ze > zcur ? scur + (se - scur) * static_cast<float>((zmax - zcur) / (ze - zcur)) : scur;
        ze = zmax;
      }
      if (ze > zcur)
      {
        if (segs)
        {
          segs->push_back({ cur, toT(zcur), toT(ze), scur, se });
        }
        float piece[4];
        if (C.Blending())
        {
          tv::blend::AccumulateSegment(*C.BlendTF, C.Blend, scur, se, ze - zcur, this->Acc,
            this->Pieces);
        }
        else if (cpu::IntegrateSegment(C.TF, mode, scur, se, static_cast<float>(ze - zcur), piece))
        {
          const float tr = 1.0f - rgba[3];
          for (int k = 0; k < 4; ++k)
          {
            rgba[k] += tr * piece[k];
          }
          if (rgba[3] >= termination)
          {
            return ok;
          }
        }
        this->NChain = 0;
      }
      if (last && !C.Overlaps)
      {
        return ok;
      }
      this->Push(cur, ok);
      const int32_t nb = last ? -1 : C.Tets[cur].N[f];
      if (nb >= 0)
      {
        cur = nb >> 2;
        entry = nb & 3;
        zcur = ze;
        scur = C.PointScalars ? se : C.S[cur];
        continue;
      }
      double zn;
      if (C.Overlaps)
      {
        if (!this->NextEntry(layerZ, zmax, cur, entry, zn, scur, true, layerTet))
        {
          return ok;
        }
        this->NChain = 0;
        layerZ = zn;
        layerTet = cur;
      }
      else if (!this->NextEntry(ze, zmax, cur, entry, zn, scur))
      {
        return ok;
      }
      if (zn > ze + this->Eps)
      {
        this->NChain = 0;
      }
      zcur = zn;
    }
    return false; // the step bound
  }
};
} // namespace

CPURayCaster::CPURayCaster()
  : I(new Impl)
{
}

CPURayCaster::~CPURayCaster() = default;

bool CPURayCaster::SetMesh(vtkTetraMesh* mesh, std::string& error)
{
  Impl& I = *this->I;
  if (!mesh || mesh->GetNumberOfTets() == 0)
  {
    error = "no mesh, or a mesh without tetrahedra";
    return false;
  }
  const vtkIdType nt = mesh->GetNumberOfTets();
  const vtkIdType np = mesh->GetNumberOfPoints();
  if (nt >= (vtkIdType(1) << 29))
  {
    error = "the mesh has " + std::to_string(nt) + " tets, more than the CPU ray caster's limit " +
      std::to_string(vtkIdType(1) << 29);
    return false;
  }
  const int32_t* T = mesh->GetTets();
  const int32_t* N = mesh->GetNeighbors();
  const double* P = mesh->GetPoints();
  double b[6];
  mesh->GetBounds(b);
  double center[3];
  for (int k = 0; k < 3; ++k)
  {
    center[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
  }
  // Same topology and points as the last mesh? (O(n), far cheaper than the trees.)
  bool same = static_cast<vtkIdType>(I.Tets.size()) == nt &&
    static_cast<vtkIdType>(I.P.size()) == 3 * np && std::equal(center, center + 3, I.Center);
  for (vtkIdType t = 0; same && t < nt; ++t)
  {
    for (int k = 0; k < 4; ++k)
    {
      const int32_t n = I.Tets[t].N[k];
      same = same && I.Tets[t].V[k] == T[4 * t + k] && (n < 0 ? -1 : n >> 2) == N[4 * t + k];
    }
  }
  for (vtkIdType i = 0; same && i < 3 * np; ++i)
  {
    same = I.P[i] == static_cast<float>(P[i] - center[i % 3]);
  }
  if (!same)
  {
    ++this->TopologyBuilds;
    std::copy(center, center + 3, I.Center);
    I.P.resize(3 * static_cast<size_t>(np));
    for (vtkIdType i = 0; i < 3 * np; ++i)
    {
      I.P[i] = static_cast<float>(P[i] - center[i % 3]);
    }
    I.Tets.resize(nt);
    for (vtkIdType t = 0; t < nt; ++t)
    {
      TetRecord& r = I.Tets[t];
      for (int k = 0; k < 4; ++k)
      {
        r.V[k] = T[4 * t + k];
        const int32_t nb = N[4 * t + k];
        r.N[k] = -1;
        if (nb >= 0)
        {
          for (int j = 0; j < 4; ++j)
          {
            if (N[4 * static_cast<vtkIdType>(nb) + j] == t)
            {
              r.N[k] = nb * 4 + j;
              break;
            }
          }
        }
      }
    }
    double dg = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      I.Bounds[2 * k] = b[2 * k] - center[k];
      I.Bounds[2 * k + 1] = b[2 * k + 1] - center[k];
      dg += (b[2 * k + 1] - b[2 * k]) * (b[2 * k + 1] - b[2 * k]);
    }
    I.Diag = dg > 0.0 ? std::sqrt(dg) : 1.0;
    I.Boundary = mesh->GetBoundaryFaces();
    std::vector<double> boxes(6 * I.Boundary.size());
    for (size_t i = 0; i < I.Boundary.size(); ++i)
    {
      const int64_t t = I.Boundary[i] >> 2;
      const int f = static_cast<int>(I.Boundary[i] & 3);
      double* bx = &boxes[6 * i];
      bx[0] = bx[1] = bx[2] = 1e300;
      bx[3] = bx[4] = bx[5] = -1e300;
      for (int k = 0; k < 3; ++k)
      {
        const float* p = I.Pt(I.Tets[t].V[vtkTetraMesh::FaceVertex[f][k]]);
        for (int a = 0; a < 3; ++a)
        {
          bx[a] = std::min(bx[a], static_cast<double>(p[a]));
          bx[a + 3] = std::max(bx[a + 3], static_cast<double>(p[a]));
        }
      }
    }
    I.BoundaryTree.Build(boxes, 1e-6 * I.Diag);
    std::lock_guard<std::mutex> guard(I.TreeLock);
    I.TetTree = tv::BVH();
    I.HaveTetTree = false;
  }
  I.Overlaps = mesh->HasOverlaps();
  I.MaxSteps = 4 * nt + 1000;
  I.PointScalars = mesh->HasPointScalars();
  const vtkIdType ns = I.PointScalars ? np : nt;
  const double* S = mesh->GetScalars();
  I.S.resize(ns);
  for (vtkIdType i = 0; i < ns; ++i)
  {
    I.S[i] = static_cast<float>(S[i]);
  }
  return true;
}

void CPURayCaster::PrepareInside()
{
  Impl& I = *this->I;
  std::lock_guard<std::mutex> guard(I.TreeLock);
  if (I.HaveTetTree.load())
  {
    return;
  }
  const size_t nt = I.Tets.size();
  std::vector<double> boxes(6 * nt);
  for (size_t t = 0; t < nt; ++t)
  {
    double* b = &boxes[6 * t];
    b[0] = b[1] = b[2] = 1e300;
    b[3] = b[4] = b[5] = -1e300;
    for (int k = 0; k < 4; ++k)
    {
      const float* p = I.Pt(I.Tets[t].V[k]);
      for (int a = 0; a < 3; ++a)
      {
        b[a] = std::min(b[a], static_cast<double>(p[a]));
        b[a + 3] = std::max(b[a + 3], static_cast<double>(p[a]));
      }
    }
  }
  I.TetTree.Build(boxes, 1e-6 * I.Diag);
  I.TetTree.Nodes.shrink_to_fit();
  I.HaveTetTree = true;
}

void CPURayCaster::SetTransferFunction(const vtkTetraTransferFunction& tf)
{
  this->I->TF.Build(tf);
  this->I->BlendTF = &tf;
}

void CPURayCaster::SetBlend(const tv::blend::Params& blend)
{
  this->I->Blend = blend;
}

size_t CPURayCaster::GetHostBytes() const
{
  const Impl& I = *this->I;
  return I.Tets.capacity() * sizeof(TetRecord) + I.P.capacity() * sizeof(float) +
    I.S.capacity() * sizeof(float) + I.Boundary.capacity() * sizeof(int64_t) +
    I.BoundaryTree.GetBytes() + (I.HaveTetTree.load() ? I.TetTree.GetBytes() : 0);
}

bool CPURayCaster::TraceRay(const double origin[3], const double dir[3], double tmin, double tmax,
  std::vector<Segment>* segments, double rgba[4], int mode)
{
  this->PrepareInside();
  Walker w(*this->I);
  float c[4];
  const bool ok = w.Trace(origin, dir, tmin, tmax, mode, 2.0, segments, c);
  for (int k = 0; k < 4; ++k)
  {
    rgba[k] = c[k];
  }
  return ok;
}

vtkIdType CPURayCaster::Render(const Frame& fr)
{
  Impl& I = *this->I;
  const int w = fr.Width, h = fr.Height;
  if (w <= 0 || h <= 0 || !fr.RGBA || !fr.InverseComposite || I.Tets.empty())
  {
    return 0;
  }
  const double* m = fr.InverseComposite;
  auto unproject = [m](double x, double y, double z, double p[3]) {
    double q[4];
    for (int r = 0; r < 4; ++r)
    {
      q[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
    }
    for (int k = 0; k < 3; ++k)
    {
      p[k] = q[k] / q[3];
    }
  };
  // Does a pixel's near point lie in the mesh's box? Then rays may start inside: the tets' tree.
  if (!I.HaveTetTree.load())
  {
    const double pad = 1e-6 * I.Diag;
    bool inside = false;
    for (int j = 0; j < h && !inside; ++j)
    {
      for (int i = 0; i < w && !inside; ++i)
      {
        double p[3];
        unproject(2.0 * (i + 0.5) / w - 1.0, 2.0 * (j + 0.5) / h - 1.0, -1.0, p);
        bool in = true;
        for (int k = 0; k < 3; ++k)
        {
          const double x = p[k] - I.Center[k];
          in = in && x >= I.Bounds[2 * k] - pad && x <= I.Bounds[2 * k + 1] + pad;
        }
        inside = in;
      }
    }
    if (inside)
    {
      this->PrepareInside();
    }
  }
  const int tx = (w + Tile - 1) / Tile, ty = (h + Tile - 1) / Tile;
  std::atomic<vtkIdType> broken{ 0 };
  const float* depth = fr.WindowDepth;
  auto tiles = [&](vtkIdType t0, vtkIdType t1) {
    Walker walker(I);
    vtkIdType localBroken = 0;
    for (vtkIdType t = t0; t < t1; ++t)
    {
      const int i0 = static_cast<int>(t % tx) * Tile, j0 = static_cast<int>(t / tx) * Tile;
      const int i1 = std::min(i0 + Tile, w), j1 = std::min(j0 + Tile, h);
      for (int j = j0; j < j1; ++j)
      {
        for (int i = i0; i < i1; ++i)
        {
          const size_t pix = static_cast<size_t>(j) * w + i;
          const double x = 2.0 * (i + 0.5) / w - 1.0;
          const double y = 2.0 * (j + 0.5) / h - 1.0;
          double p0[3], p1[3];
          unproject(x, y, -1.0, p0);
          unproject(x, y, 1.0, p1);
          const double d[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
          double tmax = 1.0;
          if (depth && depth[pix] < 1.0f)
          {
            double q[3];
            unproject(x, y, 2.0 * depth[pix] - 1.0, q);
            const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            tmax = ((q[0] - p0[0]) * d[0] + (q[1] - p0[1]) * d[1] + (q[2] - p0[2]) * d[2]) / dd;
          }
          float* o = fr.RGBA + 4 * pix;
          if (!walker.Trace(p0, d, 0.0, tmax, fr.Mode, fr.Termination, nullptr, o))
          {
            ++localBroken;
          }
        }
      }
    }
    broken += localBroken;
  };
  auto run = [&]() { vtkSMPTools::For(0, static_cast<vtkIdType>(tx) * ty, 1, tiles); };
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 2, 0)
  std::string backend = vtkSMPTools::GetBackend();
#if defined(VTK_SMP_ENABLE_STDTHREAD) && VTK_SMP_ENABLE_STDTHREAD
  // A build whose default backend is Sequential (Debian's ParaView) would render on one core.
  if (backend == "Sequential" && !std::getenv("VTK_SMP_BACKEND_IN_USE"))
  {
    backend = "STDThread";
  }
#endif
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ std::max(fr.Threads, 0), backend, false }, run);
#else
  run();
#endif
  return broken;
}
} // namespace tv
