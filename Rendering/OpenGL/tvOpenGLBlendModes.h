// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLBlendModes.h
 * @brief  the blend modes' GLSL (shaders/tvBlendModeFunctions.glsl) for one mode, and its
 *         uniforms
 *
 * A program that maps a ray's accumulator to a colour, or adds a segment to it, is composed
 * with the mode's functions at its //TV::BlendModes marker (after //TV::Integration, whose TF
 * functions they call) and gets tvBlendRange and tvBlendUnit from the frame's
 * tv::blend::Params (tvBlendModes.h, the GL-free mirror of the GLSL).
 */
#ifndef tvOpenGLBlendModes_h
#define tvOpenGLBlendModes_h

#include "tvBlendModes.h"

#include <string>

class vtkShaderProgram;

namespace tv
{
/// "#define TV_BLEND_MODE <mode>" and tvBlendModeFunctions.glsl.
std::string BlendModeGLSL(int blendMode);

/// `source` with //TV::BlendModes replaced by BlendModeGLSL(blendMode).
std::string WithBlendMode(const std::string& source, int blendMode);

/// tvBlendRange (r0, 1 / (r1 - r0), 0 for an empty range) and tvBlendUnit, where used.
void SetBlendUniforms(vtkShaderProgram* program, const blend::Params& params);
}

#endif
