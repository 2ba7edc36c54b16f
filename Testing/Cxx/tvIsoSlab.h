// SPDX-License-Identifier: BSD-3-Clause
// The isosurface slab of the isosurface tests (the reference and the GPU mappers): s = z + 0.5 x
// over the unit cube seen down -z by a parallel camera, a constant colour and opacity, and
// the closed form of a pixel (front volume, the shaded surface, back volume; tvIsoSurface.h).
#ifndef tvIsoSlab_h
#define tvIsoSlab_h

#include "tvReferenceTestUtils.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tvtest
{
namespace slab
{
constexpr int W = 48, H = 48;
const double Color[3] = { 0.2, 0.5, 0.8 };

// Shading on with the given coefficients (the volume-shading tests' slab).
inline void Lighting(vtkVolumeProperty* p, double ka, double kd, double ks, double power)
{
  p->ShadeOn();
  p->SetAmbient(ka);
  p->SetDiffuse(kd);
  p->SetSpecular(ks);
  p->SetSpecularPower(power);
}

// Shading on, with the lighting coefficients of the isosurface tests.
inline void ShadeOn(vtkVolumeProperty* p)
{
  Lighting(p, 0.2, 0.7, 0.3, 10.0);
}

// The volume-shading tests' colour and opacity ramp over the slab's scalars, flat normals.
inline vtkSmartPointer<vtkVolumeProperty> Ramp()
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(-0.5, 0.1, 0.3, 0.9);
  ctf->AddRGBPoint(2.0, 0.9, 0.6, 0.1);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(-0.5, 0.2);
  pwf->AddPoint(2.0, 0.9);
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(1.0);
  p->SetInterpolationTypeToNearest(); // flat normals
  return p;
}

// s = z + 0.5 x over the unit cube: a parallel view down -z enters at z = 1 and crosses
// the isovalue v at z = v - 0.5 x; the gradient (0.5, 0, 1) against d = (0, 0, -1).
inline double Field(const double* x)
{
  return x[2] + 0.5 * x[0];
}

inline vtkSmartPointer<vtkUnstructuredGrid> Grid()
{
  const double b[6] = { 0, 1, 0, 1, 0, 1 };
  return tvtest::Box(b, 3, Field);
}

inline void SetUpCamera(vtkCamera* c)
{
  c->ParallelProjectionOn();
  c->SetPosition(0.5, 0.5, 4.0);
  c->SetFocalPoint(0.5, 0.5, 0.5);
  c->SetViewUp(0, 1, 0);
  c->SetParallelScale(0.7);
  c->SetClippingRange(1.0, 6.0);
}

inline void Over(double acc[4], const double seg[4])
{
  for (int c = 0; c < 4; ++c)
  {
    acc[c] += (1.0 - acc[3]) * seg[c];
  }
}

// Expected pixel at (x, y): front volume of length lf, surface, back volume of length lb. With
// `litVolume` and `shade` the volume is lit too (tvShading.h, the reference's ShadeVolume): its
// emission c becomes c (Ka + Kd k) + Ks k^p, unclamped; the surface's colour is that, clamped.
inline void Expected(double x, double v, double tau, double a, bool shade, bool volume,
  double out[4], bool litVolume = false)
{
  const double zc = v - 0.5 * x;
  const double lf = 1.0 - zc, lb = zc;
  out[0] = out[1] = out[2] = out[3] = 0.0;
  // Ka 0.2, Kd 0.7, Ks 0.3, p 10; k = |g . d| / |g| = 1 / sqrt(1.25).
  const double k = 1.0 / std::sqrt(1.25);
  double lit[3], vol[3];
  for (int c = 0; c < 3; ++c)
  {
    lit[c] = shade ? Color[c] * (0.2 + 0.7 * k) + 0.3 * std::pow(k, 10.0) : Color[c];
    vol[c] = litVolume ? lit[c] : Color[c];
  }
  if (volume)
  {
    const double af = 1.0 - std::exp(-tau * lf);
    const double f[4] = { vol[0] * af, vol[1] * af, vol[2] * af, af };
    Over(out, f);
  }
  const double s[4] = { std::min(lit[0], 1.0) * a, std::min(lit[1], 1.0) * a,
    std::min(lit[2], 1.0) * a, a };
  Over(out, s);
  if (volume)
  {
    const double ab = 1.0 - std::exp(-tau * lb);
    const double bk[4] = { vol[0] * ab, vol[1] * ab, vol[2] * ab, ab };
    Over(out, bk);
  }
}

// Compare every pixel whose ray is well inside the slab with the closed form; the number of
// pixels compared, and the largest deviation in maxErr.
inline int Check(vtkCamera* camera, const std::vector<float>& img, double v, double tau, double a,
  bool shade, bool volume, double& maxErr, bool litVolume = false)
{
  int checked = 0;
  maxErr = 0.0;
  if (img.size() != static_cast<size_t>(4 * W * H))
  {
    maxErr = 1e30;
    return 0;
  }
  for (int j = 0; j < H; ++j)
  {
    for (int i = 0; i < W; ++i)
    {
      double o[3], d[3];
      tvtest::PixelRay(camera, W, H, i, j, o, d);
      if (o[0] < 0.02 || o[0] > 0.98 || o[1] < 0.02 || o[1] > 0.98)
      {
        continue;
      }
      double e[4];
      Expected(o[0], v, tau, a, shade, volume, e, litVolume);
      for (int c = 0; c < 4; ++c)
      {
        maxErr = std::max(maxErr, std::fabs(img[4 * (j * W + i) + c] - e[c]));
      }
      ++checked;
    }
  }
  return checked;
}
} // namespace slab
} // namespace tvtest

#endif
