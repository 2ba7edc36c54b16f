// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file tvScopedVolumeGLState.h
 * @brief The GL state a volume pass changes (viewport, blending, depth test, function and
 *        mask, colour mask, clear colour, culling, scissor), saved on construction and
 *        restored on destruction, so that the renderer's other props find it as they left
 *        it. One list for the cell-projection and the ray-cast passes.
 */
#ifndef tvScopedVolumeGLState_h
#define tvScopedVolumeGLState_h

#include "vtkOpenGLState.h"
#include "vtk_glew.h"

struct tvScopedVolumeGLState
{
  explicit tvScopedVolumeGLState(vtkOpenGLState* s)
    : Viewport(s)
    , BlendFunc(s)
    , DepthFunc(s)
    , DepthMask(s)
    , ColorMask(s)
    , ClearColor(s)
    , Blend(s, GL_BLEND)
    , DepthTest(s, GL_DEPTH_TEST)
    , Cull(s, GL_CULL_FACE)
    , Scissor(s, GL_SCISSOR_TEST)
  {
  }

  vtkOpenGLState::ScopedglViewport Viewport;
  vtkOpenGLState::ScopedglBlendFuncSeparate BlendFunc;
  vtkOpenGLState::ScopedglDepthFunc DepthFunc;
  vtkOpenGLState::ScopedglDepthMask DepthMask;
  vtkOpenGLState::ScopedglColorMask ColorMask;
  vtkOpenGLState::ScopedglClearColor ClearColor;
  vtkOpenGLState::ScopedglEnableDisable Blend;
  vtkOpenGLState::ScopedglEnableDisable DepthTest;
  vtkOpenGLState::ScopedglEnableDisable Cull;
  vtkOpenGLState::ScopedglEnableDisable Scissor;
};

#endif
