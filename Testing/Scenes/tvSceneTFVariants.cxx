// SPDX-License-Identifier: BSD-3-Clause
// Scene variants with many transfer-function segments: the seed's GPU-integration table
// measured a 10-segment and a 255-segment TF (the 255-segment one at about half the frame
// rate). Same mesh, array and camera path as the base scene; the TF has N linear segments
// (N + 1 nodes, evenly spaced over the data range), colours along a hue ramp and opacities
// that zig-zag between low and high, so that a ray crosses many nodes in one tet.
#include "tvSceneBuilders.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cmath>

namespace tv
{
namespace
{
bool WithSegments(Scene& s, int segments, std::string& error)
{
  vtkDataArray* a = s.Grid ? s.Grid->GetPointData()->GetArray(s.Array.c_str()) : nullptr;
  if (!a)
  {
    error = "TF variant: the scene has no point array " + s.Array;
    return false;
  }
  double r[2];
  a->GetRange(r, 0);
  if (!(r[1] > r[0]))
  {
    r[1] = r[0] + 1.0;
  }
  double b[6];
  s.Grid->GetBounds(b);
  const double radius = 0.5 *
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  for (int i = 0; i <= segments; ++i)
  {
    const double u = static_cast<double>(i) / segments;
    const double x = r[0] + u * (r[1] - r[0]);
    double rgb[3];
    vtkMath::HSVToRGB(0.7 * (1.0 - u), 0.8, 1.0, rgb, rgb + 1, rgb + 2);
    ctf->AddRGBPoint(x, rgb[0], rgb[1], rgb[2]);
    // Low below 15 % of the range (empty space), then alternating low / high nodes.
    const double high = 0.1 + 0.5 * u;
    pwf->AddPoint(x, u < 0.15 ? 0.0 : (i % 2 ? high : 0.3 * high));
  }
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(0.5 * radius);
  p->SetInterpolationTypeToLinear();
  p->ShadeOff();
  s.Property = p;
  return true;
}
}

bool BuildBluntFinTF10(Scene& s, std::string& e)
{
  return BuildBluntFin(s, e) && WithSegments(s, 10, e);
}
bool BuildBluntFinTF255(Scene& s, std::string& e)
{
  return BuildBluntFin(s, e) && WithSegments(s, 255, e);
}
bool BuildLoxPostTF10(Scene& s, std::string& e)
{
  return BuildLoxPost(s, e) && WithSegments(s, 10, e);
}
bool BuildLoxPostTF255(Scene& s, std::string& e)
{
  return BuildLoxPost(s, e) && WithSegments(s, 255, e);
}
}
