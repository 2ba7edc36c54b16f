// SPDX-License-Identifier: BSD-3-Clause
#include "tvCellProjectionResources.h"

#include "tvOpenGLBlendModes.h"
#include "tvOpenGLClipPlanes.h"
#include "tvOpenGLIsoSurface.h"
#include "tvOpenGLQuad.h"

#include "tvCellProjectionBlendFS.h"
#include "tvCellProjectionDepthFS.h"
#include "tvCellProjectionFS.h"
#include "tvCellProjectionVS.h"
#include "tvIsoSurfaceFS.h"
#include "tvShaderDefines.h"

#include "tvScopedVolumeGLState.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <limits>

tvCellProjectionResources::tvCellProjectionResources() = default;
tvCellProjectionResources::~tvCellProjectionResources() = default;

bool tvCellProjectionResources::UploadOrder(vtkOpenGLRenderWindow* window, std::string& error)
{
  return this->Order.empty() ||
    this->OrderTexels.Upload(window, this->Order, 1, "the visibility order", error);
}

bool tvCellProjectionResources::UploadCellColors(vtkOpenGLRenderWindow* window, std::string& error)
{
  if (!this->CellColorsDirty && this->CellColorTexels.IsReady())
  {
    return true;
  }
  // Not categorical: one texel, so that the sampler always has a texture of its type.
  const std::vector<float> placeholder(4, 0.0f);
  const std::vector<float>& data = this->CellColors.empty() ? placeholder : this->CellColors;
  if (!this->CellColorTexels.Upload(window, data, 4, "the categorical cell colours", error))
  {
    return false;
  }
  this->CellColorBytes = this->CellColors.size() * sizeof(float);
  this->CellColorsDirty = false;
  return true;
}

namespace
{
// How far (pixels) the projection pass moves each face's edges out: a 20th of a pixel, or
// two of the rasterizer's subpixel steps where they are coarser (GL_SUBPIXEL_BITS, at least 4
// by the GL specification); snapping a face's corners to that grid moves its edges by less
// than a step. Measured on llvmpipe (8 bits) against the reference: 1/128 pixel left pixels
// of grid16 and bluntfin without the segment of a needle-shaped exit face and 1/32 one pixel
// of torus-clip at 512x512 (3.4/255); with 1/25 to 1/16 one pixel of loxpost at 256x256 is
// about 1/255 darker (0.8/255 with 1/20; none with 1/32), which is not understood: a larger
// dilation draws a superset of the fragments, and the fragment stage keeps the same one.
float FaceDilation()
{
  GLint bits = 0;
  glGetIntegerv(GL_SUBPIXEL_BITS, &bits);
  bits = std::min(std::max(bits, 4), 16);
  return std::max(1.0f / 20.0f, 2.0f / static_cast<float>(1 << bits));
}

// A float colour target of `components` (1 or 4) with nearest sampling.
bool AllocateTarget(
  vtkOpenGLRenderWindow* window, vtkTextureObject* t, const int size[2], int components)
{
  t->SetContext(window);
  t->SetInternalFormat(components == 4 ? GL_RGBA32F : GL_R32F);
  t->SetFormat(components == 4 ? GL_RGBA : GL_RED);
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  return t->Allocate2D(size[0], size[1], components, VTK_FLOAT);
}
}

bool tvCellProjectionResources::EnsureTargets(
  vtkOpenGLRenderWindow* window, const int size[2], bool isoDepth, std::string& error)
{
  if (size[0] == this->TargetSize[0] && size[1] == this->TargetSize[1] &&
    this->Color->GetHandle() != 0 && this->Color->GetContext() == window &&
    (!isoDepth || this->IsoDepthAttached))
  {
    return true;
  }
  if (!AllocateTarget(window, this->Color, size, 4))
  {
    error = "allocating the float target failed";
    return false;
  }
  this->Framebuffer->SetContext(window);
  window->GetState()->PushFramebufferBindings();
  this->Framebuffer->Bind();
  this->Framebuffer->AddColorAttachment(0, this->Color);
  this->IsoDepthAttached = false;
  if (isoDepth)
  {
    if (!AllocateTarget(window, this->IsoDepth, size, 1))
    {
      window->GetState()->PopFramebufferBindings();
      error = "allocating the isosurface depth target failed";
      return false;
    }
    this->Framebuffer->AddColorAttachment(1, this->IsoDepth);
    this->IsoDepthAttached = true;
  }
  else
  {
    this->Framebuffer->RemoveColorAttachment(1);
  }
  this->Framebuffer->ActivateDrawBuffers(1);
  const bool complete = this->Framebuffer->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
  window->GetState()->PopFramebufferBindings();
  if (!complete)
  {
    error = "the RGBA32F framebuffer is incomplete";
    return false;
  }
  this->TargetSize[0] = size[0];
  this->TargetSize[1] = size[1];
  return true;
}

bool tvCellProjectionResources::EnsureAccumulator(
  vtkOpenGLRenderWindow* window, const int size[2], std::string& error)
{
  if (size[0] == this->AccumulatorSize[0] && size[1] == this->AccumulatorSize[1] &&
    this->Accumulator->GetHandle() != 0 && this->Accumulator->GetContext() == window)
  {
    return true;
  }
  if (!AllocateTarget(window, this->Accumulator, size, 4))
  {
    error = "allocating the blend mode's RGBA32F accumulator failed";
    return false;
  }
  this->BlendFramebuffer->SetContext(window);
  window->GetState()->PushFramebufferBindings();
  this->BlendFramebuffer->Bind();
  this->BlendFramebuffer->AddColorAttachment(0, this->Accumulator);
  this->BlendFramebuffer->ActivateDrawBuffers(1);
  const bool complete = this->BlendFramebuffer->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
  window->GetState()->PopFramebufferBindings();
  if (!complete)
  {
    error = "the blend mode's RGBA32F accumulator framebuffer is incomplete";
    return false;
  }
  this->AccumulatorSize[0] = size[0];
  this->AccumulatorSize[1] = size[1];
  return true;
}

const std::string& tvCellProjectionResources::FragmentSource(const Frame& frame)
{
  if (this->VS.empty())
  {
    this->VS = tvOpenGLIntegrationTables::ComposeShader(tvCellProjectionVS);
    std::string fs = tvOpenGLIntegrationTables::ComposeShader(tvCellProjectionFS);
    tvOpenGLClipPlanes::Compose(fs);
    for (int v = 0; v < 8; ++v)
    {
      std::string& s = this->FSComposite[v];
      s = fs;
      tvOpenGLShading::Compose(s, (v & 2) != 0);
      vtkShaderProgram::Substitute(s, "//TV::IsoSurface", (v & 1) ? tvIsoSurfaceFS : "", false);
      if (v & 4)
      {
        s = tvCellProjectionLayers::ListSource(s);
      }
      vtkShaderProgram::Substitute(s, "//TV::FragmentList", "", false);
    }
    this->FS = this->FSComposite[0];
  }
  const int mode = frame.Blend.Mode;
  if (mode == tv::blend::Composite)
  {
    return this->FSComposite[(frame.Iso.Active() ? 1 : 0) + (frame.Shade.Active ? 2 : 0) +
      (frame.Layers ? 4 : 0)];
  }
  std::string& fs = this->FSBlend[mode];
  if (fs.empty())
  {
    fs = tv::WithBlendMode(this->FS, mode);
  }
  return fs;
}

void tvCellProjectionResources::SetProjectionBlending(vtkOpenGLState* state, const Frame& frame)
{
  state->vtkglEnable(GL_BLEND);
  switch (frame.Blend.Mode)
  {
    case tv::blend::Composite:
      // Back to front, premultiplied "over".
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      break;
    case tv::blend::Maximum:
    case tv::blend::Minimum:
      // The extremes (s_max, -s_min, met): the largest of each, in any order.
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
      state->vtkglBlendEquation(GL_MAX);
      break;
    default:
      // The integrals (int tau n dt, L): their sums, in any order.
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
      state->vtkglBlendEquation(GL_FUNC_ADD);
      break;
  }
}

bool tvCellProjectionResources::Project(
  vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error)
{
  vtkOpenGLState* state = window->GetState();
  state->vtkglViewport(0, 0, frame.Size[0], frame.Size[1]);
  if (!frame.Layers)
  {
    state->vtkglDisable(GL_SCISSOR_TEST); // with layers: the band of rows being drawn
  }
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  const bool blending = frame.Blend.Mode != tv::blend::Composite;
  if (frame.Blend.Mode == tv::blend::Maximum || frame.Blend.Mode == tv::blend::Minimum)
  {
    // Below every scalar: a pixel no fragment reaches keeps "met" (z) at 0.
    const float lowest = std::numeric_limits<float>::lowest();
    const float init[4] = { lowest, lowest, 0.0f, 0.0f };
    glClearBufferfv(GL_COLOR, 0, init);
  }
  const bool iso = frame.Iso.Active();
  if (iso)
  {
    const float far[4] = { 1.0f, 1.0f, 1.0f, 1.0f };
    glClearBufferfv(GL_COLOR, 1, far);
  }
  if (this->Order.empty())
  {
    return true;
  }
  const std::string& fs = this->FragmentSource(frame);
  vtkShaderProgram* program =
    window->GetShaderCache()->ReadyShaderProgram(this->VS.c_str(), fs.c_str(), "");
  if (!program)
  {
    error = "the cell projection shaders did not compile or link";
    return false;
  }
  this->Mesh.Bind(program);
  this->TF.Bind(program, frame.Mode);
  this->Tables.Bind(program);
  this->OrderTexels.Bind(program, "tvOrder");
  vtkTextureObject* depth = this->SceneDepth.GetTexture();
  depth->Activate();
  this->CellColorTexels.Bind(program, "tvCellColors");
  program->SetUniformi("tvCategorical", this->CellColors.empty() ? 0 : 1);
  program->SetUniformi("tvDepth", depth->GetTextureUnit());
  const tvCameraFrame& cam = frame.Camera;
  float mcvc[16], vcdc[16], dcvc[16], rayDir[3];
  tvCameraFrame::ToGLSL(cam.MeshToView, mcvc);
  tvCameraFrame::ToGLSL(cam.ViewToClip, vcdc);
  tvCameraFrame::ToGLSL(cam.ClipToView, dcvc);
  tvCameraFrame::ToGLSL3(cam.ViewDirection, rayDir);
  program->SetUniformMatrix4x4("tvMCVC", mcvc);
  program->SetUniformMatrix4x4("tvVCDC", vcdc);
  program->SetUniformMatrix4x4("tvInvVCDC", dcvc);
  const float viewport[2] = { static_cast<float>(frame.Size[0]),
    static_cast<float>(frame.Size[1]) };
  program->SetUniform2f("tvViewportSize", viewport);
  program->SetUniformf("tvDilation", FaceDilation());
  program->SetUniformi("tvParallel", cam.Parallel ? 1 : 0);
  program->SetUniform3f("tvRayDir", rayDir);
  const float clipRange[2] = { static_cast<float>(cam.ClipRange[0]),
    static_cast<float>(cam.ClipRange[1]) };
  program->SetUniform2f("tvClipRange", clipRange);
  tvOpenGLClipPlanes::SetUniforms(program, frame.Clip);
  if (iso)
  {
    tv::SetIsoSurfaceUniforms(program, frame.Iso);
  }
  if (blending)
  {
    tv::SetBlendUniforms(program, frame.Blend);
  }
  if (frame.Layers)
  {
    this->Layers.SetListUniforms(program);
  }
  if (frame.Shade.Active && !blending)
  {
    this->Shading.Bind(program, frame.Shade, frame.EyeToMesh);
  }

  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  this->SetProjectionBlending(state, frame);
  if (iso)
  {
    // The surface depth target keeps the nearest value (order independent).
    glBlendEquationi(1, GL_MIN);
    glBlendFunci(1, GL_ONE, GL_ONE);
  }
  // No face culling: the vertex stage leaves out the faces rays clearly enter through, and the
  // fragment stage keeps one fragment per tet and pixel (tvCellProjectionVS.glsl).
  state->vtkglDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_CLAMP);
  glProvokingVertex(GL_LAST_VERTEX_CONVENTION); // the VS fills the flat outputs of corner 2 only
  this->VAO->Bind();
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(12 * this->Order.size()));
  this->VAO->Release();
  glDisable(GL_DEPTH_CLAMP);
  state->vtkglBlendEquation(GL_FUNC_ADD);
  if (iso)
  {
    // Back to the state vtkOpenGLState records for every draw buffer.
    glBlendEquationi(1, GL_FUNC_ADD);
    glBlendFuncSeparatei(1, GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  this->Shading.Unbind();
  this->CellColorTexels.Unbind();
  depth->Deactivate();
  this->OrderTexels.Unbind();
  this->Tables.Unbind();
  this->TF.Unbind();
  this->Mesh.Unbind();
  return true;
}

bool tvCellProjectionResources::WriteIsoDepth(
  vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error)
{
  if (!tv::ReadyQuad(window, this->DepthQuad, tv::WithShaderDefines(tvCellProjectionDepthFS),
        "isosurface depth", error))
  {
    return false;
  }
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglColorMask savedColorMask(state);
  vtkOpenGLState::ScopedglDepthFunc savedDepthFunc(state);
  tv::DrawDepthQuad(
    window, this->DepthQuad.get(), this->IsoDepth, "tvIsoDepth", frame.Origin, frame.Size);
  return true;
}

bool tvCellProjectionResources::ResolveBlend(
  vtkOpenGLRenderWindow* window, const Frame& frame, std::string& error)
{
  // The accumulator to colours, into the float target bound for drawing.
  const int mode = frame.Blend.Mode;
  if (this->BlendQuad && this->BlendQuadMode != mode)
  {
    this->BlendQuad->ReleaseGraphicsResources(window);
    this->BlendQuad.reset();
  }
  if (!tv::ReadyQuad(window, this->BlendQuad,
        tv::WithBlendMode(tvOpenGLIntegrationTables::ComposeShader(tvCellProjectionBlendFS), mode),
        "blend mode resolve", error))
  {
    return false;
  }
  this->BlendQuadMode = mode;
  vtkOpenGLState* state = window->GetState();
  state->vtkglViewport(0, 0, frame.Size[0], frame.Size[1]);
  state->vtkglDisable(GL_BLEND);
  vtkShaderProgram* program = this->BlendQuad->Program;
  this->TF.Bind(program, frame.Mode);
  this->Tables.Bind(program);
  tv::SetBlendUniforms(program, frame.Blend);
  this->Accumulator->Activate();
  program->SetUniformi("tvAccumulator", this->Accumulator->GetTextureUnit());
  this->BlendQuad->Render();
  this->Accumulator->Deactivate();
  this->Tables.Unbind();
  this->TF.Unbind();
  return true;
}

bool tvCellProjectionResources::Render(vtkOpenGLRenderWindow* window, const Frame& frame,
  std::vector<float>* capture, std::string& error)
{
  const bool blending = frame.Blend.Mode != tv::blend::Composite;
  if (!this->UploadOrder(window, error) || !this->UploadCellColors(window, error) ||
    !this->EnsureTargets(window, frame.Size, frame.Iso.Active(), error) ||
    (blending && !this->EnsureAccumulator(window, frame.Size, error)))
  {
    return false;
  }
  vtkOpenGLState* state = window->GetState();
  tvScopedVolumeGLState saved(state);

  if (!this->SceneDepth.Copy(window, frame.Origin, frame.Size, error))
  {
    return false;
  }

  state->PushFramebufferBindings();
  vtkOpenGLFramebufferObject* target = blending ? this->BlendFramebuffer : this->Framebuffer;
  target->Bind();
  target->ActivateDrawBuffers(frame.Iso.Active() ? 2 : 1);
  bool ok = frame.Layers
    ? this->Layers.Draw(
        window, frame.Size, [&]() { return this->Project(window, frame, error); }, error)
    : this->Project(window, frame, error);
  if (ok && blending)
  {
    this->Framebuffer->Bind();
    this->Framebuffer->ActivateDrawBuffers(1);
    ok = this->ResolveBlend(window, frame, error);
  }
  state->PopFramebufferBindings();
  if (!ok)
  {
    return false;
  }
  if (capture)
  {
    tvOpenGLImageComposite::Read(window, this->Framebuffer, this->Color, *capture);
  }
  return this->Composite.Blend(window, this->Color, frame.Origin, frame.Size, error) &&
    (!frame.Iso.Active() || this->Order.empty() || this->WriteIsoDepth(window, frame, error));
}

void tvCellProjectionResources::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Mesh.ReleaseGraphicsResources(window);
  this->TF.ReleaseGraphicsResources(window);
  this->Tables.ReleaseGraphicsResources(window);
  this->Shading.ReleaseGraphicsResources(window);
  this->OrderTexels.ReleaseGraphicsResources(window);
  this->CellColorTexels.ReleaseGraphicsResources(window);
  this->CellColorsDirty = true;
  this->Color->ReleaseGraphicsResources(window);
  this->SceneDepth.ReleaseGraphicsResources(window);
  this->Composite.ReleaseGraphicsResources(window);
  this->Framebuffer->ReleaseGraphicsResources(window);
  this->TargetSize[0] = this->TargetSize[1] = 0;
  this->IsoDepth->ReleaseGraphicsResources(window);
  this->IsoDepthAttached = false;
  this->Accumulator->ReleaseGraphicsResources(window);
  this->BlendFramebuffer->ReleaseGraphicsResources(window);
  this->AccumulatorSize[0] = this->AccumulatorSize[1] = 0;
  if (this->BlendQuad)
  {
    this->BlendQuad->ReleaseGraphicsResources(window);
    this->BlendQuad.reset();
  }
  if (this->DepthQuad)
  {
    this->DepthQuad->ReleaseGraphicsResources(window);
    this->DepthQuad.reset();
  }
  this->Layers.ReleaseGraphicsResources(window);
  this->VAO->ReleaseGraphicsResources();
}
