// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLClipPlanes.h
 * @brief  the clipping planes in the GPU mappers' shaders (shaders/tvClipPlanesFS.glsl)
 *
 * Glsl() is the chunk a shader includes at its //TV::ClipPlanes marker (with
 * TV_MAX_CLIP_PLANES from tv::clip::MaxPlanes); SetUniforms gives a program the planes of
 * this frame, already in the frame of the program's rays (tv::clip::Transform).
 */
#ifndef tvOpenGLClipPlanes_h
#define tvOpenGLClipPlanes_h

#include "tvClipPlanes.h"

#include <string>

class vtkShaderProgram;

namespace tvOpenGLClipPlanes
{
/// The GLSL of shaders/tvClipPlanesFS.glsl with its #define.
std::string Glsl();

/// Substitute the chunk at "//TV::ClipPlanes" in `source` (no-op without the marker).
void Compose(std::string& source);

/// tvClipCount and tvClipPlanes of `program` (when it uses them).
void SetUniforms(vtkShaderProgram* program, const tv::clip::Planes& planes);
}

#endif
