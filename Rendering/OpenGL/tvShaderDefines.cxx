// SPDX-License-Identifier: BSD-3-Clause
#include "tvShaderDefines.h"

#include "tvModes.h"

std::string tv::WithShaderDefines(const std::string& source, const std::string& extra)
{
  const std::string marker = "//VTK::System::Dec\n";
  const std::string defines = tv::GLSLDefines() + extra;
  const size_t at = source.find(marker);
  if (at == std::string::npos)
  {
    return defines + source;
  }
  std::string s = source;
  s.insert(at + marker.size(), defines);
  return s;
}
