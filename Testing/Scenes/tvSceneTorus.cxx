// SPDX-License-Identifier: BSD-3-Clause
#include "tvSceneBuilders.h"

namespace tv
{
bool BuildTorus(Scene&, std::string& error)
{
  error = "torus scene: the TetGen tetrahedralizer is not built yet";
  return false;
}
}
