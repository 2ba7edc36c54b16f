// SPDX-License-Identifier: BSD-3-Clause
// Scene variants with isosurfaces (Scene::IsoSurfaceMode, the model of tvIsoSurface.h): the
// base scene's mesh, array and camera path, with a translucent (opacity 0.35) and an opaque
// (opacity 1) surface at 35% and 65% of the scalar range, the opacity nodes there shaping the
// volume too, drawn with the volume. Shade stays off (the bench's shaded variants are
// loxpost-shade and torus-shade); the shaded surfaces, with the volume lit around them
// (tvShading.h), are in ctest (TestIsoSurface*).
#include "tvSceneBuilders.h"

#include "tvModes.h"

#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

namespace tv
{
bool AddIsoSurfaces(Scene& s, std::string& e)
{
  vtkDataArray* a = s.Grid->GetPointData()->GetArray(s.Array.c_str());
  if (!a || s.CellScalars || !s.Property)
  {
    e = "scene " + s.Name + ": isosurfaces need the point array '" + s.Array + "'";
    return false;
  }
  double range[2];
  a->GetRange(range, 0);
  const double v1 = range[0] + 0.35 * (range[1] - range[0]);
  const double v2 = range[0] + 0.65 * (range[1] - range[0]);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->DeepCopy(s.Property->GetScalarOpacity(0));
  pwf->AddPoint(v1, 0.35);
  pwf->AddPoint(v2, 1.0);
  s.Property->SetScalarOpacity(pwf);
  s.Property->GetIsoSurfaceValues()->SetNumberOfContours(0);
  s.Property->GetIsoSurfaceValues()->SetValue(0, v1);
  s.Property->GetIsoSurfaceValues()->SetValue(1, v2);
  return true;
}

namespace
{
// The base scene, marked for AddIsoSurfaces (which MakeScene runs once the property exists).
bool WithIsoSurfaces(bool built, Scene& s)
{
  s.IsoSurfaceMode = tv::iso::WithVolume;
  return built;
}
}

bool BuildGrid16Iso(Scene& s, std::string& e)
{
  return WithIsoSurfaces(BuildGrid16(s, e), s);
}

bool BuildBluntFinIso(Scene& s, std::string& e)
{
  return WithIsoSurfaces(BuildBluntFin(s, e), s);
}

bool BuildTorusIso(Scene& s, std::string& e)
{
  return WithIsoSurfaces(BuildTorus(s, e), s);
}
} // namespace tv
