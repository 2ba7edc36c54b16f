// SPDX-License-Identifier: BSD-3-Clause
// Scene variants with a fixed blend mode (vtkVolumeMapper::BlendModes), plane set or isosurfaces:
// the base scene's mesh, array, transfer function and camera path, drawn in maximum intensity
// (MIP), clipped, or with two isosurfaces in the volume.
#include "tvSceneBuilders.h"

#include "tvBlendModes.h"
#include "tvModes.h"

#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

namespace tv
{
bool BuildBluntFinMIP(Scene& s, std::string& e)
{
  s.BlendMode = tv::blend::Maximum;
  return BuildBluntFin(s, e);
}

bool BuildLoxPostMIP(Scene& s, std::string& e)
{
  s.BlendMode = tv::blend::Maximum;
  return BuildLoxPost(s, e);
}

bool BuildTorusClip(Scene& s, std::string& e)
{
  // The torus (ring radius 1 about the y axis, tube radius 0.4): a tilted plane through the
  // axis keeps about half of the ring, and y <= 0.15 takes the top of the tube off, so that
  // many rays start at a plane inside the tube.
  s.ClipPlanes = { { 0.1, 0.0, 0.0, 1.0, 0.0, 0.3 }, { 0.0, 0.15, 0.0, 0.0, -1.0, 0.0 } };
  return BuildTorus(s, e);
}

namespace
{
// Two isosurfaces drawn with the volume (tv::iso::WithVolume): a translucent one (opacity 0.35)
// at 35% and an opaque one at 65% of the colour TF's range, the opacity TF holding those values
// there, shaded (the headlight; Ka 0.3, Kd 0.6, Ks 0.2, power 20).
bool AddIsoSurfaces(Scene& s, std::string& e)
{
  if (s.Array.empty())
  {
    s.Array = "scalar";
  }
  if (!EnsureRecipeProperty(s, e))
  {
    return false;
  }
  vtkVolumeProperty* p = s.Property;
  vtkColorTransferFunction* ctf = p ? p->GetRGBTransferFunction(0) : nullptr;
  if (!ctf)
  {
    e = "scene " + s.Name + " has no colour transfer function for its isosurfaces";
    return false;
  }
  double r[2];
  ctf->GetRange(r);
  const double v1 = r[0] + 0.35 * (r[1] - r[0]), v2 = r[0] + 0.65 * (r[1] - r[0]);
  p->GetScalarOpacity(0)->AddPoint(v1, 0.35);
  p->GetScalarOpacity(0)->AddPoint(v2, 1.0);
  p->GetIsoSurfaceValues()->SetNumberOfContours(0);
  p->GetIsoSurfaceValues()->SetValue(0, v1);
  p->GetIsoSurfaceValues()->SetValue(1, v2);
  p->ShadeOn();
  p->SetAmbient(0.3);
  p->SetDiffuse(0.6);
  p->SetSpecular(0.2);
  p->SetSpecularPower(20.0);
  s.IsoSurfaceMode = tv::iso::WithVolume;
  return true;
}
} // namespace

bool BuildBluntFinIso(Scene& s, std::string& e)
{
  return BuildBluntFin(s, e) && AddIsoSurfaces(s, e);
}

bool BuildTorusIso(Scene& s, std::string& e)
{
  return BuildTorus(s, e) && AddIsoSurfaces(s, e);
}
} // namespace tv
