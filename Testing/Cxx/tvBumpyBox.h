// SPDX-License-Identifier: BSD-3-Clause
// The bumpy box scene of the per-method tests of blend modes and clipping planes: a unit box of
// tets with a smooth scalar that crosses several transfer-function nodes, a TF with several
// opacity nodes, and one perspective view from outside.
#ifndef tvBumpyBox_h
#define tvBumpyBox_h

#include "tvReferenceTestUtils.h"
#include "vtkOpenGLTetraRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <cmath>

namespace tvtest
{
/// A transfer function with several opacity nodes (the integrals cross them).
inline vtkSmartPointer<vtkVolumeProperty> BumpyProperty()
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  ctf->AddRGBPoint(0.5, 0.9, 0.9, 0.1);
  ctf->AddRGBPoint(1.0, 1.0, 0.1, 0.1);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(0.0, 0.0);
  pwf->AddPoint(0.3, 0.6);
  pwf->AddPoint(0.45, 0.05);
  pwf->AddPoint(0.7, 0.9);
  pwf->AddPoint(1.0, 0.2);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(0.7);
  return p;
}

/// The unit box of n^3 cubes (6 tets each) with a smooth scalar of several TF crossings.
inline vtkSmartPointer<vtkUnstructuredGrid> BumpyBox(int n, double amplitude)
{
  return Box(Unit, n,
    [amplitude](const double* x)
    { return 0.5 + amplitude * std::sin(3.0 * x[0]) * std::cos(2.0 * x[1] + x[2]); });
}

/// The GPU ray caster on the grid in one blend mode and peel path (BVH re-entry or the entry
/// and peel passes), capturing its float image.
inline vtkSmartPointer<vtkOpenGLTetraRayCastMapper> BumpyRayCaster(
  vtkUnstructuredGrid* g, int mode, bool bvh)
{
  auto m = vtkSmartPointer<vtkOpenGLTetraRayCastMapper>::New();
  m->SetInputData(g);
  m->SetBlendMode(mode);
  m->SetBVHReentry(bvh);
  m->CaptureFloatImageOn();
  return m;
}

/// The view of the per-method tests: perspective, from outside the box.
inline void AimAtTheBox(vtkCamera* cam)
{
  cam->SetPosition(2.2, 1.6, 2.8);
  cam->SetFocalPoint(0.5, 0.5, 0.5);
  cam->SetViewUp(0, 1, 0);
  cam->SetClippingRange(0.5, 10.0);
}
} // namespace tvtest

#endif
