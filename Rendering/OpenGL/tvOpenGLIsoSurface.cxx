// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLIsoSurface.h"

#include "vtkShaderProgram.h"

void tv::SetIsoSurfaceUniforms(vtkShaderProgram* program, const tv::iso::Model& m)
{
  float values[tv::iso::MaxSurfaces] = {};
  float colors[tv::iso::MaxSurfaces][4] = {};
  for (int k = 0; k < m.Count; ++k)
  {
    values[k] = static_cast<float>(m.Values[k]);
    for (int c = 0; c < 4; ++c)
    {
      colors[k][c] = static_cast<float>(m.Colors[k][c]);
    }
  }
  const float light[4] = { static_cast<float>(m.Ambient), static_cast<float>(m.Diffuse),
    static_cast<float>(m.Specular), static_cast<float>(m.SpecularPower) };
  program->SetUniformi("tvNumIso", m.Count);
  program->SetUniform1fv("tvIsoValues", tv::iso::MaxSurfaces, values);
  program->SetUniform4fv("tvIsoColors", tv::iso::MaxSurfaces, colors);
  program->SetUniformi("tvIsoOnly", m.SurfacesOnly ? 1 : 0);
  program->SetUniformi("tvIsoShade", m.Shade ? 1 : 0);
  program->SetUniform4f("tvIsoLight", light);
}
