// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLIsoSurface.h
 * @brief  the uniforms of shaders/tvIsoSurfaceFS.glsl from a tv::iso::Model (tvIsoSurface.h)
 *
 * Both GPU mappers compose their fragment shader with tvIsoSurfaceFS.glsl when the volume
 * property's isosurfaces are on (cell projection per fragment, the ray caster per walk
 * step) and set its uniforms here.
 */
#ifndef tvOpenGLIsoSurface_h
#define tvOpenGLIsoSurface_h

#include "tvIsoSurface.h"

class vtkShaderProgram;

namespace tv
{
/// tvNumIso, tvIsoValues, tvIsoColors, tvIsoOnly, tvIsoShade and tvIsoLight of `m`.
void SetIsoSurfaceUniforms(vtkShaderProgram* program, const tv::iso::Model& m);
}

#endif
