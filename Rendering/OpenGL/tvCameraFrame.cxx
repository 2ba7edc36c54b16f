// SPDX-License-Identifier: BSD-3-Clause
#include "tvCameraFrame.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkRenderer.h"

#include <cmath>
#include <cstring>

namespace
{
void Copy(vtkMatrix4x4* m, double out[16])
{
  std::memcpy(out, &m->Element[0][0], 16 * sizeof(double));
}

// The point of NDC (x, y, z) through `inverse` (clip to some frame), divided by w.
void Unproject(vtkMatrix4x4* inverse, double x, double y, double z, double out[3])
{
  double in[4] = { x, y, z, 1.0 }, o[4];
  inverse->MultiplyPoint(in, o);
  for (int k = 0; k < 3; ++k)
  {
    out[k] = o[k] / o[3];
  }
}
}

bool tvCameraFrame::Compute(vtkRenderer* ren, vtkMatrix4x4* model, const double shift[3])
{
  vtkCamera* cam = ren ? ren->GetActiveCamera() : nullptr;
  if (!cam)
  {
    return false;
  }
  const double aspect = ren->GetTiledAspectRatio();
  vtkNew<vtkMatrix4x4> translate, meshToWorld, meshToView, viewToClip, clipToView, meshToClip,
    clipToMesh;
  for (int k = 0; k < 3; ++k)
  {
    translate->SetElement(k, 3, shift[k]);
  }
  if (model)
  {
    vtkMatrix4x4::Multiply4x4(model, translate, meshToWorld);
  }
  else
  {
    meshToWorld->DeepCopy(translate);
  }
  vtkMatrix4x4::Multiply4x4(cam->GetModelViewTransformMatrix(), meshToWorld, meshToView);
  viewToClip->DeepCopy(cam->GetProjectionTransformMatrix(aspect, -1, 1));
  vtkMatrix4x4::Invert(viewToClip, clipToView);
  vtkMatrix4x4::Multiply4x4(
    cam->GetCompositeProjectionTransformMatrix(aspect, -1, 1), meshToWorld, meshToClip);
  vtkMatrix4x4::Invert(meshToClip, clipToMesh);
  Copy(meshToWorld, this->MeshToWorld);
  Copy(meshToView, this->MeshToView);
  Copy(viewToClip, this->ViewToClip);
  Copy(clipToView, this->ClipToView);
  Copy(meshToClip, this->MeshToClip);
  Copy(clipToMesh, this->ClipToMesh);

  for (int plane = 0; plane < 2; ++plane)
  {
    const double z = plane == 0 ? -1.0 : 1.0;
    double p[3][3];
    Unproject(clipToMesh, 0, 0, z, p[0]);
    Unproject(clipToMesh, 1, 0, z, p[1]);
    Unproject(clipToMesh, 0, 1, z, p[2]);
    double* O = plane == 0 ? this->NearO : this->FarO;
    double* Dx = plane == 0 ? this->NearDx : this->FarDx;
    double* Dy = plane == 0 ? this->NearDy : this->FarDy;
    for (int k = 0; k < 3; ++k)
    {
      O[k] = p[0][k];
      Dx[k] = p[1][k] - p[0][k];
      Dy[k] = p[2][k] - p[0][k];
    }
  }
  // The direction of projection in eye space: from the near to the far plane at the centre.
  double a[3], b[3], d[3];
  Unproject(clipToView, 0, 0, -1, a);
  Unproject(clipToView, 0, 0, 1, b);
  for (int k = 0; k < 3; ++k)
  {
    d[k] = b[k] - a[k];
  }
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int k = 0; k < 3; ++k)
  {
    this->ViewDirection[k] = n > 0 ? d[k] / n : (k == 2 ? -1.0 : 0.0);
  }
  cam->GetClippingRange(this->ClipRange);
  this->Parallel = cam->GetParallelProjection() != 0;
  return true;
}

void tvCameraFrame::ToGLSL(const double m[16], float out[16])
{
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out[c * 4 + r] = static_cast<float>(m[4 * r + c]);
    }
  }
}

void tvCameraFrame::ToGLSL3(const double v[3], float out[3])
{
  for (int k = 0; k < 3; ++k)
  {
    out[k] = static_cast<float>(v[k]);
  }
}
