// SPDX-License-Identifier: BSD-3-Clause
// Scene variants with a fixed blend mode (vtkVolumeMapper::BlendModes): the base scene's mesh,
// array, transfer function and camera path, drawn in maximum intensity (MIP).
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
} // namespace tv
