// SPDX-License-Identifier: BSD-3-Clause
// tv::CPURayCaster's shading of the volume (tvShading.h): the normals per mesh and the shaded
// integration of one segment, the reference's (tvReferenceWalk.h) on the kernel's float data.
#include "tvCPURayCaster.h"
#include "tvCPUWalk.h"
#include "tvShading.h"
#include "vtkTetraMesh.h"

#include <algorithm>

namespace tv
{
void CPURayCaster::SetShading(const tv::shade::Model& model, const vtkTetraMesh* mesh)
{
  Impl& I = *this->I;
  I.Shade = model;
  if (!model.Active || !mesh)
  {
    return;
  }
  if (I.NormalsMesh == mesh && I.NormalsTime == mesh->GetBuildTime() &&
    I.NormalsSmooth == model.Smooth && !I.Normals.empty())
  {
    return;
  }
  if (model.Smooth)
  {
    std::vector<double> g;
    tv::shade::VertexGradients(*mesh, g);
    I.Normals.assign(g.begin(), g.end());
  }
  else
  {
    const vtkIdType nt = mesh->GetNumberOfTets();
    I.Normals.assign(3 * static_cast<size_t>(nt), 0.0f);
    for (vtkIdType t = 0; t < nt; ++t)
    {
      double g[3], g0;
      mesh->GetTetGradient(t, g, g0);
      std::copy(g, g + 3, I.Normals.begin() + 3 * t);
    }
  }
  if (I.Normals.empty())
  {
    I.Normals.assign(3, 0.0f); // no tets or points: Shading() stays true, zero normals
  }
  I.NormalsMesh = mesh;
  I.NormalsTime = mesh->GetBuildTime();
  I.NormalsSmooth = model.Smooth;
}

namespace cpu
{
bool RayWalker::ShadedPiece(
  vtkIdType cur, double z0, double z1, double s0, double s1, int mode, double piece[4], int& hint)
{
  double n0[3], n1[3];
  const CPURayCaster::TetRecord& tet = C.Tets[cur];
  if (!C.Shade.Smooth)
  {
    const float* g = C.Normals.data() + 3 * static_cast<size_t>(cur);
    n0[0] = n1[0] = g[0];
    n0[1] = n1[1] = g[1];
    n0[2] = n1[2] = g[2];
  }
  else
  {
    double p[4][3], gv[4][3];
    const double* g[4];
    for (int i = 0; i < 4; ++i)
    {
      const float* q = C.Pt(tet.V[i]);
      const float* n = C.Normals.data() + 3 * static_cast<size_t>(tet.V[i]);
      for (int k = 0; k < 3; ++k)
      {
        p[i][k] = q[k];
        gv[i][k] = n[k];
      }
      g[i] = gv[i];
    }
    double x0[3], x1[3];
    for (int k = 0; k < 3; ++k)
    {
      x0[k] = this->Od[k] + z0 * this->Dd[k];
      x1[k] = this->Od[k] + z1 * this->Dd[k];
    }
    tv::shade::SmoothNormal(p, g, x0, n0);
    tv::shade::SmoothNormal(p, g, x1, n1);
  }
  bool any = false;
  tv::shade::ShadeSegment(
    C.Shade, n0, n1, this->Dd, s0, s1, z1 - z0,
    [&](double a, double b, double l, double out[4])
    {
      float f[4] = { 0, 0, 0, 0 };
      if (cpu::IntegrateSegment(C.TF, mode, static_cast<float>(a), static_cast<float>(b),
            static_cast<float>(l), f, hint))
      {
        any = true;
      }
      else
      {
        f[0] = f[1] = f[2] = f[3] = 0.0f;
      }
      for (int k = 0; k < 4; ++k)
      {
        out[k] = f[k];
      }
    },
    piece);
  return any;
}

bool RayWalker::ShadeAndComposite(
  vtkIdType cur, double z0, double z1, float s0, float s1, int mode, float rgba[4], int& hint)
{
  double piece[4];
  if (!this->ShadedPiece(cur, z0, z1, s0, s1, mode, piece, hint))
  {
    return false;
  }
  const float f[4] = { static_cast<float>(piece[0]), static_cast<float>(piece[1]),
    static_cast<float>(piece[2]), static_cast<float>(piece[3]) };
  cpu::Composite(rgba, f);
  return true;
}
} // namespace cpu
} // namespace tv
