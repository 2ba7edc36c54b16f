// SPDX-License-Identifier: BSD-3-Clause
// tv::CPURayCaster: the transfer function and single rays (the mesh: tvCPURayCasterMesh.cxx,
// frames: tvCPURayCasterRender.cxx, the walk: tvCPUWalk.{h,cxx} and tvWalk.h).
#include "tvCPURayCaster.h"

#include "tvCPUWalk.h"

namespace tv
{
CPURayCaster::CPURayCaster()
  : I(new Impl)
{
}

CPURayCaster::~CPURayCaster() = default;

void CPURayCaster::SetTransferFunction(const vtkTetraTransferFunction& tf)
{
  this->I->TF.Build(tf);
  this->I->BlendTF = &tf;
  this->I->SkipDirty = true;
}

void CPURayCaster::SetBlend(const tv::blend::Params& blend)
{
  this->I->Blend = blend;
}

void CPURayCaster::SetClipPlanes(const tv::clip::Planes& planes)
{
  this->I->Clip = planes;
}

bool CPURayCaster::TraceRay(const double origin[3], const double dir[3], double tmin, double tmax,
  std::vector<Segment>* segments, double rgba[4], int mode, bool emptySpaceSkipping)
{
  this->PrepareInside();
  Impl& I = *this->I;
  if (emptySpaceSkipping && I.SkipDirty)
  {
    I.BuildEmptySpace();
  }
  cpu::RayWalker w(I);
  w.Skip = emptySpaceSkipping && I.RaysSkip(); // as Render's rays (TraceSkipping)
  float c[4];
  const bool ok = w.Trace(origin, dir, tmin, tmax, mode, 2.0, segments, c);
  for (int k = 0; k < 4; ++k)
  {
    rgba[k] = c[k];
  }
  return ok;
}
} // namespace tv
