// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvShaderDefines.h
 * @brief  the modes and limits of tvModes.h as #defines at the top of a TetraVolume shader
 *
 * Every program the GPU mappers build is composed through WithShaderDefines(), so that the
 * GLSL compares with TV_INTEGRATION_*, TV_ISO_*, TV_BLEND_*, TV_WALK_* and sizes its arrays
 * by TV_MAX_ISOSURFACES, all defined once in Rendering/Core/tvModes.h.
 */
#ifndef tvShaderDefines_h
#define tvShaderDefines_h

#include "vtkTetraVolumeOpenGLModule.h" // for export macro

#include <string>

namespace tv
{
/**
 * `source` with tv::GLSLDefines() (and `extra`, more #define lines) inserted after its
 * //VTK::System::Dec marker, which every TetraVolume main shader begins with; a source
 * without the marker (a snippet) gets them at its start.
 */
VTKTETRAVOLUMEOPENGL_EXPORT std::string WithShaderDefines(
  const std::string& source, const std::string& extra = std::string());
}

#endif
