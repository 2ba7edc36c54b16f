// SPDX-License-Identifier: BSD-3-Clause
// The isosurface tests' helpers (the reference's, cell projection's and the CPU ray caster's):
// a scene's property with two surfaces, and the slab s = z + 0.5 x over the unit cube (a
// constant colour and opacity, viewed down -z) with its closed form.
#ifndef tvIsoTestUtils_h
#define tvIsoTestUtils_h

#include "tvScenes.h"

#include "vtkContourValues.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

namespace tvtest
{
/// Shading on, with the lighting coefficients of IsoProperty.
inline void IsoShade(vtkVolumeProperty* p)
{
  p->ShadeOn();
  p->SetAmbient(0.3);
  p->SetDiffuse(0.6);
  p->SetSpecular(0.2);
  p->SetSpecularPower(20.0);
}

/**
 * The scene's property with a translucent (opacity 0.35) and an opaque (opacity 1) surface
 * at 35% and 65% of the scalar range, shaded; the opacity nodes there shape the volume too.
 */
inline vtkSmartPointer<vtkVolumeProperty> IsoProperty(const tv::Scene& s, const double range[2])
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->DeepCopy(s.Property);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->DeepCopy(s.Property->GetScalarOpacity(0));
  const double v1 = range[0] + 0.35 * (range[1] - range[0]);
  const double v2 = range[0] + 0.65 * (range[1] - range[0]);
  pwf->AddPoint(v1, 0.35);
  pwf->AddPoint(v2, 1.0);
  p->SetScalarOpacity(pwf);
  p->GetIsoSurfaceValues()->SetNumberOfContours(0);
  p->GetIsoSurfaceValues()->SetValue(0, v1);
  p->GetIsoSurfaceValues()->SetValue(1, v2);
  IsoShade(p);
  return p;
}

namespace slab
{
const double Color[3] = { 0.2, 0.5, 0.8 };

// Shading on, with the lighting coefficients of these tests.
inline void ShadeOn(vtkVolumeProperty* p)
{
  p->ShadeOn();
  p->SetAmbient(0.2);
  p->SetDiffuse(0.7);
  p->SetSpecular(0.3);
  p->SetSpecularPower(10.0);
}

// s = z + 0.5 x over the unit cube: a parallel view down -z enters at z = 1 and crosses
// the isovalue v at z = v - 0.5 x; the gradient (0.5, 0, 1) against d = (0, 0, -1).
inline double Field(const double* x)
{
  return x[2] + 0.5 * x[0];
}

inline void Over(double acc[4], const double seg[4])
{
  for (int c = 0; c < 4; ++c)
  {
    acc[c] += (1.0 - acc[3]) * seg[c];
  }
}

// Expected pixel at (x, y): front volume of length lf, surface, back volume of length lb.
inline void Expected(
  double x, double v, double tau, double a, bool shade, bool volume, double out[4])
{
  const double zc = v - 0.5 * x;
  const double lf = 1.0 - zc, lb = zc;
  out[0] = out[1] = out[2] = out[3] = 0.0;
  if (volume)
  {
    const double af = 1.0 - std::exp(-tau * lf);
    const double f[4] = { Color[0] * af, Color[1] * af, Color[2] * af, af };
    Over(out, f);
  }
  // Ka 0.2, Kd 0.7, Ks 0.3, p 10; k = |g . d| / |g| = 1 / sqrt(1.25).
  const double k = 1.0 / std::sqrt(1.25);
  double rgb[3];
  for (int c = 0; c < 3; ++c)
  {
    rgb[c] = shade ? std::min(Color[c] * (0.2 + 0.7 * k) + 0.3 * std::pow(k, 10.0), 1.0) : Color[c];
  }
  const double s[4] = { rgb[0] * a, rgb[1] * a, rgb[2] * a, a };
  Over(out, s);
  if (volume)
  {
    const double ab = 1.0 - std::exp(-tau * lb);
    const double bk[4] = { Color[0] * ab, Color[1] * ab, Color[2] * ab, ab };
    Over(out, bk);
  }
}
} // namespace slab
} // namespace tvtest

#endif
