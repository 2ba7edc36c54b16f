// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLClipPlanes.h"

#include "tvClipPlanes.h"
#include "vtkShaderProgram.h"

#include "tvClipPlanesFS.h"

namespace tvOpenGLClipPlanes
{
std::string Glsl()
{
  return "#define TV_MAX_CLIP_PLANES " + std::to_string(tv::clip::MaxPlanes) + "\n" +
    tvClipPlanesFS;
}

void Compose(std::string& source)
{
  vtkShaderProgram::Substitute(source, "//TV::ClipPlanes", Glsl(), false);
}

void SetUniforms(vtkShaderProgram* program, const tv::clip::Planes& planes)
{
  if (!program->IsUniformUsed("tvClipCount"))
  {
    return;
  }
  program->SetUniformi("tvClipCount", planes.Count);
  float p[tv::clip::MaxPlanes][4] = {};
  for (int k = 0; k < planes.Count; ++k)
  {
    for (int c = 0; c < 4; ++c)
    {
      p[k][c] = static_cast<float>(planes.P[k][c]);
    }
  }
  if (program->IsUniformUsed("tvClipPlanes"))
  {
    program->SetUniform4fv("tvClipPlanes", tv::clip::MaxPlanes, p);
  }
}
}
