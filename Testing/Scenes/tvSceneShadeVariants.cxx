// SPDX-License-Identifier: BSD-3-Clause
// Scene variants with shading (vtkVolumeProperty::ShadeOn, tvShading.h): the base scene's mesh,
// array, transfer function and camera path, lit by the renderer's headlight with the
// scalar gradient as the normal, smooth (linear interpolation) or flat (nearest).
#include "tvSceneBuilders.h"

#include "vtkVolumeProperty.h"

namespace tv
{
void ApplySceneShading(Scene& s)
{
  vtkVolumeProperty* p = s.Property;
  if (!p || s.Shading == 0)
  {
    return;
  }
  p->ShadeOn();
  p->SetAmbient(0.3);
  p->SetDiffuse(0.7);
  p->SetSpecular(0.4);
  p->SetSpecularPower(16.0);
  if (s.Shading == 2)
  {
    p->SetInterpolationTypeToLinear();
  }
  else
  {
    p->SetInterpolationTypeToNearest();
  }
}

bool BuildLoxPostShade(Scene& s, std::string& e)
{
  s.Shading = 2;
  return BuildLoxPost(s, e);
}

bool BuildTorusShade(Scene& s, std::string& e)
{
  s.Shading = 1;
  return BuildTorus(s, e);
}
} // namespace tv
