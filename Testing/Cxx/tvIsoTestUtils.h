// SPDX-License-Identifier: BSD-3-Clause
// The isosurface tests' helpers (the reference's, cell projection's and the CPU ray caster's):
// a scene's property with two surfaces; the slab and its closed form are in tvIsoSlab.h.
#ifndef tvIsoTestUtils_h
#define tvIsoTestUtils_h

#include "tvIsoSlab.h"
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

} // namespace tvtest

#endif
