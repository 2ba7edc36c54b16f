// SPDX-License-Identifier: BSD-3-Clause
// tv::CPURayCaster's isosurfaces: the model of tvIsoSurface.h (the reference's and cell
// projection's), called with the caster's float integration of the volume pieces.
#include "tvCPUWalk.h"

#include "vtkTetraMesh.h"

#include <algorithm>

namespace tv
{
namespace
{
bool SameModel(const tv::iso::Model& a, const tv::iso::Model& b)
{
  bool same = a.Count == b.Count && a.Shade == b.Shade && a.SurfacesOnly == b.SurfacesOnly &&
    a.Ambient == b.Ambient && a.Diffuse == b.Diffuse && a.Specular == b.Specular &&
    a.SpecularPower == b.SpecularPower;
  for (int k = 0; same && k < a.Count; ++k)
  {
    same = a.Values[k] == b.Values[k] && std::equal(a.Colors[k], a.Colors[k] + 4, b.Colors[k]);
  }
  return same;
}
} // namespace

void CPURayCaster::SetIsoSurfaces(const tv::iso::Model& model)
{
  if (!SameModel(model, this->I->Iso))
  {
    this->I->Iso = model;
    this->I->SkipDirty = true; // the skipped tets must hold no visible surface
  }
}

bool CPURayCaster::Impl::IsoVisibleIn(float lo, float hi) const
{
  for (int k = 0; k < this->Iso.Count; ++k)
  {
    const double v = this->Iso.Values[k];
    if (this->Iso.Colors[k][3] > 0.0 && v >= lo && v <= hi)
    {
      return true;
    }
  }
  return false;
}

namespace cpu
{
bool RayWalker::IntegrateWithSurfaces(
  vtkIdType cur, int mode, float s0, float s1, double z0, double z1, float rgba[4], int& hint)
{
  const tv::iso::Model& m = C.Iso;
  double cosine = 1.0;
  if (m.Shade && this->PointScalars && C.Mesh)
  {
    double g[3], g0;
    C.Mesh->GetTetGradient(cur, g, g0);
    cosine = tv::iso::HeadlightCosine(g, this->Dd);
  }
  const TransferFunction& tf = C.TF;
  const double ds = static_cast<double>(s1) - s0;
  auto volume = [&](double a, double b, double l, double out[4])
  {
    if (C.Shading())
    {
      // The piece's ends on the segment (the surfaces split it where s crosses them).
      const double fa = ds != 0.0 ? (a - s0) / ds : 0.0, fb = ds != 0.0 ? (b - s0) / ds : 1.0;
      if (!this->ShadedPiece(cur, z0 + fa * (z1 - z0), z0 + fb * (z1 - z0), a, b, mode, out, hint))
      {
        out[0] = out[1] = out[2] = out[3] = 0.0;
      }
      return;
    }
    float piece[4] = { 0.0f, 0.0f, 0.0f, 0.0f }; // stays 0 where the piece is transparent
    cpu::IntegrateSegment(
      tf, mode, static_cast<float>(a), static_cast<float>(b), static_cast<float>(l), piece, hint);
    std::copy(piece, piece + 4, out);
  };
  double seg[4];
  const double hit = tv::iso::IntegrateWithSurfaces(m, s0, s1, z1 - z0, cosine, volume, seg);
  const float piece[4] = { static_cast<float>(seg[0]), static_cast<float>(seg[1]),
    static_cast<float>(seg[2]), static_cast<float>(seg[3]) };
  cpu::Composite(rgba, piece);
  if (hit < 0.0)
  {
    return false;
  }
  if (this->OpaqueHit < 0.0)
  {
    this->OpaqueHit = this->Tc + (z0 + hit) / this->Len;
  }
  return true;
}
} // namespace cpu
} // namespace tv
