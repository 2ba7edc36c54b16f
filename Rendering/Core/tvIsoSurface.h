// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvIsoSurface.h
 * @brief  The isosurface model shared by vtkTetraReferenceRenderer, the cell projection and
 *         the GPU ray caster (GL-free, private).
 *
 * Isovalues are the VTK user's: vtkVolumeProperty::GetIsoSurfaceValues() (a
 * vtkContourValues), at most MaxSurfaces of them. As in VTK's own volume
 * mappers they are used only when the renderer is asked to (a new
 * vtkVolumeProperty already holds one isovalue, 0, which a plain volume must
 * ignore): the IsoSurfaceMode of vtkOpenGLCellProjectionMapper,
 * vtkOpenGLTetraRayCastMapper and vtkTetraReferenceRenderer, WithVolume (the surfaces and the
 * volume) or Only (the surfaces alone, like vtkVolumeMapper's ISOSURFACE blend mode, which
 * vtkUnstructuredGridVolumeMapper lacks). Each isovalue v is a surface:
 *
 * - colour c = the colour transfer function at v, opacity a = the scalar-opacity
 *   function at v (clamped to [0, 1]), as VTK's GPU ray caster does for its
 *   ISOSURFACE blend mode (both transfer functions looked up at the isovalue);
 *   a = 1 is an opaque surface;
 * - shading (vtkVolumeProperty::GetShade on): a headlight at the eye, so the light
 *   and view directions are both -d (d the ray direction) and the half vector is
 *   -d too; two-sided, with n the tet's (constant) scalar gradient and
 *   k = |n . d| / (|n| |d|):
 *     rgb = clamp(c (Ka + Kd k) + Ks k^p, 0, 1)
 *   with Ka, Kd, Ks, p the property's Ambient, Diffuse, Specular, SpecularPower
 *   (white light, white specular; the lighting of tvShading.h with its default headlight,
 *   clamped). Shading off: rgb = c.
 * - along a ray segment (s_f, s_b, L) inside one tet (s linear), isovalue v is
 *   crossed at t = (v - s_f) / (s_b - s_f) L when s_f != v and s_b is on the
 *   other side of v or on it (so a crossing exactly on a shared face counts in
 *   one tet only). The crossings, sorted by t (by value in the direction s
 *   runs), split the segment: the volume before a crossing is integrated, the
 *   surface composited (premultiplied, front to back), and so on; an opaque
 *   surface ends the segment. Cell scalars are constant in a tet and cross no
 *   isovalue inside it: they draw no surfaces.
 *
 * ShadeSurface and IntegrateWithSurfaces are mirrored in GLSL by
 * Rendering/OpenGL/shaders/tvIsoSurfaceFS.glsl: the two must match.
 */
#ifndef tvIsoSurface_h
#define tvIsoSurface_h

#include "tvModes.h"
#include "tvSegmentIntegration.h"
#include "tvShading.h"

#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace tv
{
namespace iso
{
// MaxSurfaces and Modes (the isosurface mode) are in tvModes.h.

struct Model
{
  int Count = 0;
  double Values[MaxSurfaces] = {};    // increasing, no duplicates
  double Colors[MaxSurfaces][4] = {}; // colour at the value, opacity in [0, 1]
  bool Shade = false;
  double Ambient = 0.0, Diffuse = 1.0, Specular = 0.0, SpecularPower = 1.0;
  bool SurfacesOnly = false; // draw the surfaces and not the volume
  bool Active() const { return this->Count > 0 || this->SurfacesOnly; }
};

/// Number of isovalues of component 0 of `p` (0 when none or no property).
inline int CountValues(vtkVolumeProperty* p)
{
  return p ? p->GetIsoSurfaceValues()->GetNumberOfContours() : 0;
}

/**
 * The model of `p`'s isovalues under `mode` (Modes; Off: an inactive model);
 * false (with `error` naming the limit and the count) when it holds more than
 * MaxSurfaces.
 */
inline bool FromProperty(vtkVolumeProperty* p, int mode, Model& m, std::string& error)
{
  m = Model();
  if (mode != WithVolume && mode != Only)
  {
    return true;
  }
  m.SurfacesOnly = mode == Only;
  if (!p)
  {
    return true;
  }
  const int n = CountValues(p);
  if (n > MaxSurfaces)
  {
    error = "the volume property has " + std::to_string(n) + " isovalues; at most " +
      std::to_string(MaxSurfaces) + " isosurfaces can be drawn";
    return false;
  }
  std::vector<double> v(
    p->GetIsoSurfaceValues()->GetValues(), p->GetIsoSurfaceValues()->GetValues() + n);
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  vtkColorTransferFunction* ctf = p->GetRGBTransferFunction(0);
  vtkPiecewiseFunction* pwf = p->GetScalarOpacity(0);
  m.Count = static_cast<int>(v.size());
  for (int k = 0; k < m.Count; ++k)
  {
    m.Values[k] = v[k];
    double rgb[3] = { 1.0, 1.0, 1.0 };
    if (ctf)
    {
      ctf->GetColor(v[k], rgb);
    }
    for (int c = 0; c < 3; ++c)
    {
      m.Colors[k][c] = std::min(std::max(rgb[c], 0.0), 1.0);
    }
    m.Colors[k][3] = pwf ? std::min(std::max(pwf->GetValue(v[k]), 0.0), 1.0) : 1.0;
  }
  m.Shade = p->GetShade(0) != 0;
  m.Ambient = p->GetAmbient(0);
  m.Diffuse = p->GetDiffuse(0);
  m.Specular = p->GetSpecular(0);
  m.SpecularPower = p->GetSpecularPower(0);
  return true;
}

/// |n . d| / (|n| |d|): the headlight's cosine (1 for a zero gradient or direction).
using tv::shade::HeadlightCosine;

/// The surface colour of isovalue k seen at cosine k (see the file's description).
inline void ShadeSurface(const Model& m, int k, double cosine, double rgb[3])
{
  const double* c = m.Colors[k];
  if (!m.Shade)
  {
    std::copy(c, c + 3, rgb);
    return;
  }
  const double spec = tv::shade::SpecularFactor(cosine, m.SpecularPower);
  for (int i = 0; i < 3; ++i)
  {
    rgb[i] =
      std::min(std::max(c[i] * (m.Ambient + m.Diffuse * cosine) + m.Specular * spec, 0.0), 1.0);
  }
}

/// Whether a segment from s_f to s_b crosses v (the half-open rule of the description).
inline bool Crosses(double sf, double sb, double v)
{
  return (sf < v && sb >= v) || (sf > v && sb <= v);
}

/// Whether a segment from s_f to s_b crosses any isovalue of the model.
inline bool CrossesAny(const Model& m, double sf, double sb)
{
  for (int k = 0; k < m.Count; ++k)
  {
    if (Crosses(sf, sb, m.Values[k]))
    {
      return true;
    }
  }
  return false;
}

/**
 * Integrate the segment (s_f, s_b, L) with the surfaces it crosses, front to
 * back, into the premultiplied `rgba`. `volume(s0, s1, l, piece)` integrates a
 * piece of the volume. Returns the distance from the segment's front of the
 * first opaque surface, or -1 when none.
 */
template <class Volume>
inline double IntegrateWithSurfaces(const Model& m, double sf, double sb, double L, double cosine,
  const Volume& volume, double rgba[4])
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  const double ds = sb - sf;
  const bool up = ds > 0.0;
  double s0 = sf, t0 = 0.0;
  for (int j = 0; j < m.Count; ++j)
  {
    const int k = up ? j : m.Count - 1 - j;
    const double v = m.Values[k];
    if (!Crosses(sf, sb, v))
    {
      continue;
    }
    const double t = std::min(std::max((v - sf) / ds * L, t0), L);
    if (!m.SurfacesOnly && t > t0)
    {
      double piece[4];
      volume(s0, v, t - t0, piece);
      CompositeFrontToBack(rgba, piece);
    }
    const double a = m.Colors[k][3];
    double rgb[3];
    ShadeSurface(m, k, cosine, rgb);
    const double surface[4] = { rgb[0] * a, rgb[1] * a, rgb[2] * a, a };
    CompositeFrontToBack(rgba, surface);
    if (a >= 1.0)
    {
      return t;
    }
    s0 = v;
    t0 = t;
  }
  if (!m.SurfacesOnly && L > t0)
  {
    double piece[4];
    volume(s0, sb, L - t0, piece);
    CompositeFrontToBack(rgba, piece);
  }
  return -1.0;
}
} // namespace iso
} // namespace tv

#endif
