// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLBlendModes.h"

#include "tvBlendModeFunctions.h"

#include "vtkShaderProgram.h"

std::string tv::BlendModeGLSL(int blendMode)
{
  return "#define TV_BLEND_MODE " + std::to_string(blendMode) + "\n" + tvBlendModeFunctions;
}

std::string tv::WithBlendMode(const std::string& source, int blendMode)
{
  std::string s = source;
  vtkShaderProgram::Substitute(s, "//TV::BlendModes", tv::BlendModeGLSL(blendMode), false);
  return s;
}

void tv::SetBlendUniforms(vtkShaderProgram* program, const blend::Params& params)
{
  const double width = params.ScalarRange[1] - params.ScalarRange[0];
  const float range[2] = { static_cast<float>(params.ScalarRange[0]),
    width > 0.0 ? static_cast<float>(1.0 / width) : 0.0f };
  if (program->IsUniformUsed("tvBlendRange"))
  {
    program->SetUniform2f("tvBlendRange", range);
  }
  if (program->IsUniformUsed("tvBlendUnit"))
  {
    program->SetUniformf("tvBlendUnit", static_cast<float>(params.UnitDistance));
  }
}
