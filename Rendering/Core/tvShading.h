// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvShading.h
 * @brief  The shading model of the volume (vtkVolumeProperty::ShadeOn) and of the
 *         isosurfaces, shared by vtkTetraReferenceRenderer and the CPU ray caster (GL-free,
 *         private).
 *
 * Blinn-Phong lighting (Blinn, "Models of light reflection for computer synthesized
 * pictures", SIGGRAPH 1977) of the emission, with the scalar gradient as the normal, as VTK's
 * GPU ray caster shades image data (Levoy, "Display of surfaces from volume data", IEEE CG&A
 * 1988):
 *
 * - Normal n: the scalar gradient. Flat (the property's InterpolationType is
 *   VTK_NEAREST_INTERPOLATION): the tet's constant gradient (vtkTetraMesh::GetTetGradient).
 *   Smooth (VTK_LINEAR_INTERPOLATION, what VTK users set for shaded volumes): per vertex the
 *   tets' gradients averaged with the tets' volumes as weights (VertexGradients), interpolated
 *   linearly inside the tet, so linearly along a segment between the normals at its ends.
 *   Cell scalars have no gradient.
 * - Two-sided: n is flipped to face the viewer (n . v >= 0, v = -d / |d| the direction to
 *   the eye, d the ray direction). A zero normal (cell scalars, a flat field, opposite
 *   gradients cancelling at a vertex) faces every light: all its cosines are 1.
 * - Lights (at most MaxLights, those switched on): a headlight (vtkLight
 *   LightTypeIsHeadlight) sits at the eye, l = v per ray (as VTK's GPU ray caster's single
 *   headlight and this project's isosurfaces); a scene or camera light is directional, l the
 *   unit vector from its focal point to its position (a camera light's in the camera's
 *   frame). Positional lights are unsupported. Light i has diffuse colour Cd_i, specular colour
 *   Cs_i and intensity I_i; the half vector is h_i = (l_i + v) / |l_i + v|.
 * - With Ka, Kd, Ks, p the property's Ambient, Diffuse, Specular, SpecularPower, and
 *   cd_i = max(n . l_i, 0) / |n|, cs_i = (max(n . h_i, 0) / |n|)^p, the shaded emission of
 *   colour c is the affine map per channel
 *     E = A c + S,  A = Ka + Kd sum_i I_i Cd_i cd_i,  S = Ks sum_i I_i Cs_i cs_i
 *   (Terms). With one white headlight of intensity 1 (the default when no lights are given)
 *   this is the isosurfaces' clamp(c (Ka + Kd k) + Ks k^p) before the clamp.
 * - Along a segment with a constant normal (flat), the volume's emission c(s) tau(s) becomes
 *   (A c(s) + S) tau(s), so the exactly integrated premultiplied segment (rgb, alpha) becomes
 *     (A rgb + S alpha, alpha)
 *   (Apply): exact, with no new integral. The emission is not clamped (an emission is no
 *   colour; the isosurfaces, which are colours, are).
 * - Smooth: the segment is split into N = Subdivisions equal pieces (the scalar is linear, so
 *   each piece's scalars are the linear interpolants), each integrated exactly and shaded
 *   with the normal at its midpoint, composited front to back (ShadeSegment). The midpoint
 *   rule's error on a piece of length h is O(h^3) (the first-order term vanishes to O(h) of
 *   the weight's variation), O(L h^2) = O(L^3 / N^2) over the segment; N = 8 by default.
 */
#ifndef tvShading_h
#define tvShading_h

#include "tvSegmentIntegration.h"
#include "tvWalk.h"
#include "vtkTetraMesh.h"

#include "vtkCamera.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix4x4.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace tv
{
namespace shade
{
constexpr int MaxLights = 8;
constexpr int DefaultSubdivisions = 8;

struct Light
{
  bool Headlight = true;             // at the eye: l = v per ray
  double Direction[3] = { 0, 0, 1 }; // towards the light (unit), when not a headlight
  double Diffuse[3] = { 1, 1, 1 };   // intensity * diffuse colour
  double Specular[3] = { 1, 1, 1 };  // intensity * specular colour
};

struct Model
{
  bool Active = false; // the property's Shade
  bool Smooth = false; // per-vertex normals (linear interpolation)
  int Subdivisions = DefaultSubdivisions;
  double Ambient = 0.0, Diffuse = 1.0, Specular = 0.0, SpecularPower = 1.0;
  int Count = 1; // lights; default: one white headlight
  Light Lights[MaxLights];
};

inline double Dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// |n . d| / (|n| |d|): the headlight's cosine (1 for a zero normal or direction).
inline double HeadlightCosine(const double n[3], const double d[3])
{
  const double nn = std::sqrt(Dot3(n, n)), dd = std::sqrt(Dot3(d, d));
  if (!(nn > 0.0) || !(dd > 0.0))
  {
    return 1.0;
  }
  return std::min(std::fabs(Dot3(n, d)) / (nn * dd), 1.0);
}

/// The specular factor cosine^p (0 for a cosine <= 0).
inline double SpecularFactor(double cosine, double power)
{
  return cosine > 0.0 ? std::pow(std::min(cosine, 1.0), power) : 0.0;
}

/// The affine map E = A c + S of the emission at normal n along ray direction d.
inline void Terms(const Model& m, const double n[3], const double d[3], double A[3], double S[3])
{
  const double dd = std::sqrt(Dot3(d, d)), nn = std::sqrt(Dot3(n, n));
  double v[3] = { 0, 0, 1 };
  if (dd > 0.0)
  {
    v[0] = -d[0] / dd;
    v[1] = -d[1] / dd;
    v[2] = -d[2] / dd;
  }
  const bool lit = nn > 0.0 && std::isfinite(nn);
  double u[3] = { 0, 0, 0 };
  if (lit)
  {
    const double sign = Dot3(n, v) < 0.0 ? -1.0 : 1.0; // two-sided: face the viewer
    for (int k = 0; k < 3; ++k)
    {
      u[k] = sign * n[k] / nn;
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    A[c] = m.Ambient;
    S[c] = 0.0;
  }
  for (int i = 0; i < m.Count; ++i)
  {
    const Light& L = m.Lights[i];
    const double* l = L.Headlight ? v : L.Direction;
    double h[3] = { l[0] + v[0], l[1] + v[1], l[2] + v[2] };
    const double hh = std::sqrt(Dot3(h, h));
    const double cd = lit ? std::max(Dot3(u, l), 0.0) : 1.0;
    const double cs = lit ? (hh > 0.0 ? std::max(Dot3(u, h) / hh, 0.0) : 0.0) : 1.0;
    const double spec = SpecularFactor(cs, m.SpecularPower);
    for (int c = 0; c < 3; ++c)
    {
      A[c] += m.Diffuse * cd * L.Diffuse[c];
      S[c] += m.Specular * spec * L.Specular[c];
    }
  }
}

/// A premultiplied segment (rgb, alpha) of constant normal shaded: (A rgb + S alpha, alpha).
inline void Apply(const double A[3], const double S[3], double piece[4])
{
  for (int c = 0; c < 3; ++c)
  {
    piece[c] = A[c] * piece[c] + S[c] * piece[3];
  }
}

/// The shading of property `p` (component 0): Shade, the coefficients, flat or smooth.
inline void FromProperty(vtkVolumeProperty* p, Model& m)
{
  m.Active = p && p->GetShade(0) != 0;
  if (!p)
  {
    return;
  }
  m.Smooth = p->GetInterpolationType() == VTK_LINEAR_INTERPOLATION;
  m.Ambient = p->GetAmbient(0);
  m.Diffuse = p->GetDiffuse(0);
  m.Specular = p->GetSpecular(0);
  m.SpecularPower = p->GetSpecularPower(0);
}

/**
 * The lights of `lights` (switched on) seen by `camera`, in the world's frame; null or no
 * light on: one white headlight of intensity 1. False with `error` for a positional light or
 * more than MaxLights.
 */
inline bool FromLights(vtkLightCollection* lights, vtkCamera* camera, Model& m, std::string& error)
{
  m.Count = 1;
  m.Lights[0] = Light();
  if (!lights)
  {
    return true;
  }
  int count = 0;
  vtkCollectionSimpleIterator it;
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch())
    {
      continue;
    }
    if (light->GetPositional())
    {
      error = "positional lights are unsupported (headlights and directional lights are)";
      return false;
    }
    if (count == MaxLights)
    {
      error = "more than " + std::to_string(MaxLights) + " lights are switched on";
      return false;
    }
    Light& L = m.Lights[count++];
    L = Light();
    L.Headlight = light->LightTypeIsHeadlight() != 0;
    if (!L.Headlight)
    {
      double pos[3], focal[3];
      light->GetPosition(pos);
      light->GetFocalPoint(focal);
      if (light->LightTypeIsCameraLight() && camera)
      {
        vtkMatrix4x4* toWorld = camera->GetCameraLightTransformMatrix();
        double p4[4] = { pos[0], pos[1], pos[2], 1.0 },
               f4[4] = { focal[0], focal[1], focal[2], 1.0 };
        toWorld->MultiplyPoint(p4, p4);
        toWorld->MultiplyPoint(f4, f4);
        for (int k = 0; k < 3; ++k)
        {
          pos[k] = p4[k] / p4[3];
          focal[k] = f4[k] / f4[3];
        }
      }
      double dir[3] = { pos[0] - focal[0], pos[1] - focal[1], pos[2] - focal[2] };
      const double len = std::sqrt(Dot3(dir, dir));
      for (int k = 0; k < 3; ++k)
      {
        L.Direction[k] = len > 0.0 ? dir[k] / len : (k == 2 ? 1.0 : 0.0);
      }
    }
    const double intensity = light->GetIntensity();
    for (int c = 0; c < 3; ++c)
    {
      L.Diffuse[c] = intensity * light->GetDiffuseColor()[c];
      L.Specular[c] = intensity * light->GetSpecularColor()[c];
    }
  }
  m.Count = count;
  if (count == 0)
  {
    m.Count = 1; // no light on: the default headlight, as vtkRenderer creates one
  }
  return true;
}

/**
 * The directional lights moved from the world's frame into the mesh's, placed by the
 * row-major `meshToWorld`: l_mesh = normalize(M^-1 l), which keeps the cosines when M is a
 * similarity (rotation, uniform scale, translation). False with `error` for any other M (the
 * normals of a sheared or unevenly scaled volume are not the mesh's gradients).
 */
inline bool ToMeshFrame(const double meshToWorld[16], Model& m, std::string& error)
{
  double g[3][3];
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      g[a][b] = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        g[a][b] += meshToWorld[4 * k + a] * meshToWorld[4 * k + b]; // M^T M
      }
    }
  }
  const double s2 = (g[0][0] + g[1][1] + g[2][2]) / 3.0;
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      if (!(std::fabs(g[a][b] - (a == b ? s2 : 0.0)) <= 1e-9 * s2))
      {
        error = "shading a volume whose matrix is not a similarity (rotation, uniform scale) "
                "is unsupported";
        return false;
      }
    }
  }
  for (int i = 0; i < m.Count; ++i)
  {
    Light& L = m.Lights[i];
    if (L.Headlight)
    {
      continue;
    }
    double d[3]; // M^-1 l = M^T l / s2, normalized below
    for (int k = 0; k < 3; ++k)
    {
      d[k] = meshToWorld[k] * L.Direction[0] + meshToWorld[4 + k] * L.Direction[1] +
        meshToWorld[8 + k] * L.Direction[2];
    }
    const double len = std::sqrt(Dot3(d, d));
    for (int k = 0; k < 3; ++k)
    {
      L.Direction[k] = len > 0.0 ? d[k] / len : 0.0;
    }
  }
  return true;
}

/**
 * Per point the volume-weighted average of the gradients of the tets around it (3 per
 * point; zero for a point in no tet and for cell scalars).
 */
inline void VertexGradients(const vtkTetraMesh& mesh, std::vector<double>& out)
{
  const vtkIdType np = mesh.GetNumberOfPoints(), nt = mesh.GetNumberOfTets();
  out.assign(3 * static_cast<size_t>(np), 0.0);
  if (!mesh.HasPointScalars())
  {
    return;
  }
  std::vector<double> weight(static_cast<size_t>(np), 0.0);
  const int32_t* T = mesh.GetTets();
  for (vtkIdType t = 0; t < nt; ++t)
  {
    double g[3], g0;
    mesh.GetTetGradient(t, g, g0);
    const double w = std::fabs(mesh.GetTetSignedVolume(t));
    if (!(w > 0.0) || !std::isfinite(g[0] + g[1] + g[2]))
    {
      continue;
    }
    for (int v = 0; v < 4; ++v)
    {
      const size_t p = static_cast<size_t>(T[4 * t + v]);
      weight[p] += w;
      for (int k = 0; k < 3; ++k)
      {
        out[3 * p + k] += w * g[k];
      }
    }
  }
  for (size_t p = 0; p < static_cast<size_t>(np); ++p)
  {
    for (int k = 0; k < 3 && weight[p] > 0.0; ++k)
    {
      out[3 * p + k] /= weight[p];
    }
  }
}

/**
 * The smooth normal at x in the tet with corners p and vertex gradients g: the gradients
 * interpolated with x's barycentric coordinates (their mean in a degenerate tet).
 */
inline void SmoothNormal(
  const double p[4][3], const double* const g[4], const double x[3], double n[3])
{
  double l[4] = { 0.25, 0.25, 0.25, 0.25 };
  tv::walk::Barycentric(p, x, l);
  for (int k = 0; k < 3; ++k)
  {
    n[k] = l[0] * g[0][k] + l[1] * g[1][k] + l[2] * g[2][k] + l[3] * g[3][k];
  }
}

/**
 * Integrate the segment (s0 -> s1, length L) shaded, into the premultiplied `rgba`: the
 * normal runs linearly from n0 at the front to n1 at the back (equal for flat normals: one
 * piece, exact); `integrate(a, b, l, piece)` integrates the unshaded volume from scalar a to
 * b over length l. Smooth: m.Subdivisions pieces shaded at their midpoints' normals.
 */
template <class Integrate>
inline void ShadeSegment(const Model& m, const double n0[3], const double n1[3], const double d[3],
  double s0, double s1, double L, const Integrate& integrate, double rgba[4])
{
  double A[3], S[3];
  const int n = m.Smooth ? std::max(m.Subdivisions, 1) : 1;
  if (n == 1)
  {
    const double mid[3] = { 0.5 * (n0[0] + n1[0]), 0.5 * (n0[1] + n1[1]), 0.5 * (n0[2] + n1[2]) };
    integrate(s0, s1, L, rgba);
    Terms(m, m.Smooth ? mid : n0, d, A, S);
    Apply(A, S, rgba);
    return;
  }
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  for (int k = 0; k < n; ++k)
  {
    const double f0 = static_cast<double>(k) / n, f1 = static_cast<double>(k + 1) / n;
    const double fm = 0.5 * (f0 + f1);
    const double nm[3] = { n0[0] + fm * (n1[0] - n0[0]), n0[1] + fm * (n1[1] - n0[1]),
      n0[2] + fm * (n1[2] - n0[2]) };
    double piece[4];
    integrate(s0 + f0 * (s1 - s0), s0 + f1 * (s1 - s0), L / n, piece);
    Terms(m, nm, d, A, S);
    Apply(A, S, piece);
    CompositeFrontToBack(rgba, piece);
  }
}
} // namespace shade
} // namespace tv

#endif
