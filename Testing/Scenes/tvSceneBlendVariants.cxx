// SPDX-License-Identifier: BSD-3-Clause
// Scene variants with a fixed blend mode (vtkVolumeMapper::BlendModes) or plane set: the base
// scene's mesh, array, transfer function and camera path, drawn in maximum intensity (MIP) or
// clipped (the isosurface variants are in tvSceneIsoVariants.cxx).
#include "tvSceneBuilders.h"

#include "tvBlendModes.h"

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
} // namespace tv
