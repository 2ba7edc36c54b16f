// SPDX-License-Identifier: BSD-3-Clause
#include "tvRayCastPasses.h"

#include "tvBoundaryBVH.h"
#include "tvOpenGLClipPlanes.h"
#include "tvOpenGLIsoSurface.h"
#include "tvOpenGLQuad.h"
#include "tvScopedVolumeGLState.h"
#include "vtkTetraMesh.h"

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
#include <cmath>

tvRayCastPasses::tvRayCastPasses() = default;
tvRayCastPasses::~tvRayCastPasses() = default;

bool tvRayCastPasses::UploadBVH(
  vtkOpenGLRenderWindow* window, vtkTetraMesh* mesh, std::string& error)
{
  std::vector<double> boxes;
  tv::BoundaryFaceBoxes(mesh, boxes);
  double b[6];
  mesh->GetBounds(b);
  const double diag = std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  tv::BVH tree;
  tree.Build(boxes, 0.0);
  std::vector<tv::GPUBVHNode> nodes;
  std::vector<int32_t> items;
  std::vector<float> corners;
  // Padded well above float rounding of the shifted coordinates and of the slab test.
  this->HaveBVH = tv::FlattenBoundaryBVH(tree, mesh, this->Mesh.GetShift(),
                    1e-5 * (diag > 0 ? diag : 1.0), nodes, items, corners) &&
    static_cast<long long>(std::max(2 * nodes.size(), corners.size() / 4)) <=
      tvOpenGLMeshBuffers::GetMaxTextureBufferSize();
  if (!this->HaveBVH || nodes.empty())
  {
    nodes.assign(1, tv::GPUBVHNode{ { 1, 1, 1 }, -1, { 0, 0, 0 }, 0 }); // an empty box
    items.assign(1, 0);
    corners.assign(12, 0.0f);
  }
  return this->BVHNodes.Upload(window, reinterpret_cast<const float*>(nodes.data()),
           2 * nodes.size(), 4, "the BVH nodes of the boundary faces", error) &&
    this->BVHItems.Upload(window, items, 1, "the BVH items of the boundary faces", error) &&
    this->BVHCorners.Upload(window, corners, 4, "the BVH corners of the boundary faces", error);
}

bool tvRayCastPasses::UploadVisibility(
  vtkOpenGLRenderWindow* window, const std::vector<unsigned char>& visible, std::string& error)
{
  return this->Visible.Upload(
    window, visible.data(), visible.size(), "the visibility flags", error);
}

size_t tvRayCastPasses::GetGPUBytes() const
{
  return this->Mesh.GetGPUBytes() + this->BVHNodes.GetBytes() + this->BVHItems.GetBytes() +
    this->BVHCorners.GetBytes() + this->Visible.GetBytes() + this->Shading.GetBytes();
}

bool tvRayCastPasses::Prepare(const tvRayCastFrame& frame, std::string& error)
{
  if (!this->Targets.Resize(frame.Window, frame.Width, frame.Height))
  {
    error = "cannot allocate the float render targets (" + std::to_string(frame.Width) + " x " +
      std::to_string(frame.Height) + ")";
    return false;
  }
  return this->Programs.Ready(
    frame.Window, error, frame.Blend.Mode, frame.Surfaces(), frame.Shaded());
}

namespace
{
// The blend mode's uniforms (tvBlendModeFunctions.glsl) of a program that uses them.
void SetBlendUniforms(vtkShaderProgram* prog, const tv::blend::Params& b)
{
  const double width = b.ScalarRange[1] - b.ScalarRange[0];
  const float range[2] = { static_cast<float>(b.ScalarRange[0]),
    width > 0.0 ? static_cast<float>(1.0 / width) : 0.0f };
  if (prog->IsUniformUsed("tvBlendRange"))
  {
    prog->SetUniform2f("tvBlendRange", range);
  }
  if (prog->IsUniformUsed("tvBlendUnit"))
  {
    prog->SetUniformf("tvBlendUnit", static_cast<float>(b.UnitDistance));
  }
}

// Activate `n` textures and point the program's samplers `names` at them.
void BindTextures(
  vtkShaderProgram* prog, vtkTextureObject* const* textures, const char* const* names, int n)
{
  for (int k = 0; k < n; ++k)
  {
    textures[k]->Activate();
    prog->SetUniformi(names[k], textures[k]->GetTextureUnit());
  }
}

void UnbindTextures(vtkTextureObject* const* textures, int n)
{
  for (int k = 0; k < n; ++k)
  {
    textures[k]->Deactivate();
  }
}
}

void tvRayCastPasses::SetRayUniforms(vtkShaderProgram* prog, const tvRayCastFrame& frame)
{
  const tvCameraFrame& c = frame.Camera;
  float v[6][3], meshToClip[16];
  const double* vectors[6] = { c.NearO, c.NearDx, c.NearDy, c.FarO, c.FarDx, c.FarDy };
  const char* names[6] = { "tvNearO", "tvNearDx", "tvNearDy", "tvFarO", "tvFarDx", "tvFarDy" };
  for (int k = 0; k < 6; ++k)
  {
    tvCameraFrame::ToGLSL3(vectors[k], v[k]);
    prog->SetUniform3f(names[k], v[k]);
  }
  const float size[2] = { static_cast<float>(frame.Width), static_cast<float>(frame.Height) };
  prog->SetUniform2f("tvTargetSize", size);
  tvCameraFrame::ToGLSL(c.MeshToClip, meshToClip);
  prog->SetUniformMatrix4x4("tvWorldToClip", meshToClip);
}

bool tvRayCastPasses::Render(const tvRayCastFrame& frame, Result& result, std::string& error)
{
  vtkOpenGLRenderWindow* window = frame.Window;
  vtkOpenGLState* state = window->GetState();
  tvScopedVolumeGLState saved(state);
  // The scene's depth (opaque geometry drawn before the volume), at the viewport's size.
  if (!this->SceneDepth.Copy(window, frame.Origin, frame.Viewport, error))
  {
    return false;
  }
  state->PushFramebufferBindings();
  state->vtkglViewport(0, 0, frame.Width, frame.Height);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_BLEND);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glEnable(GL_DEPTH_CLAMP);

  // Clear the first layer's inputs.
  this->Targets.BindWalk(0);
  state->vtkglClearColor(0, 0, 0, 0);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  if (this->Query == 0)
  {
    glGenQueries(1, &this->Query);
    glGenQueries(1, &this->CountQuery);
  }
  result = Result();
  int in = this->WalkLayers(frame, result);
  if (frame.Blending())
  {
    in = this->ResolveBlend(frame, in);
  }
  if (frame.InShader)
  {
    this->MeasureLayers(frame, in, result);
  }
  result.StepBoundHits = this->CountPixels(frame, in, -1);
  this->LastColor = in;
  glDisable(GL_DEPTH_CLAMP);
  state->PopFramebufferBindings();
  if (!this->Composite.Blend(window, this->Targets.Color[in], frame.Origin, frame.Viewport, error))
  {
    return false;
  }
  if (frame.Surfaces())
  {
    // The opaque surfaces' depth (the walk's state, tvRayCastDepthFS) into the window.
    window->GetShaderCache()->ReadyShaderProgram(this->Programs.Depth->Program);
    tv::DrawDepthQuad(window, this->Programs.Depth.get(), this->Targets.State[in], "tvStateIn",
      frame.Origin, frame.Viewport);
  }
  return true;
}

bool tvRayCastPasses::DrawBoundaryFaces(const tvRayCastFrame& frame, bool peel, int stateIn)
{
  tvRayCastTargets& T = this->Targets;
  vtkOpenGLState* state = frame.Window->GetState();
  T.BindEntry();
  state->vtkglClearColor(0, -1, 0, 0);
  state->vtkglClearDepth(1.0);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthFunc(GL_LESS);
  vtkShaderProgram* prog = this->Programs.Entry;
  frame.Window->GetShaderCache()->ReadyShaderProgram(prog);
  this->Mesh.Bind(prog); // with tvBoundaryFaces
  this->Programs.SetSpareSamplers(prog, frame.PointScalars);
  T.State[stateIn]->Activate();
  prog->SetUniformi("tvStateIn", T.State[stateIn]->GetTextureUnit());
  prog->SetUniformi("tvPeel", peel ? 1 : 0);
  prog->SetUniformi("tvOverlaps", frame.Overlaps ? 1 : 0);
  this->SetRayUniforms(prog, frame);
  this->EmptyVAO->Bind();
  if (peel)
  {
    glBeginQuery(GL_ANY_SAMPLES_PASSED, this->Query);
  }
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * this->Mesh.GetNumberOfBoundaryFaces()));
  GLuint any = 1;
  if (peel)
  {
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    glGetQueryObjectuiv(this->Query, GL_QUERY_RESULT, &any);
  }
  this->EmptyVAO->Release();
  T.State[stateIn]->Deactivate();
  this->Mesh.Unbind();
  state->vtkglDisable(GL_DEPTH_TEST);
  return any != 0;
}

void tvRayCastPasses::WalkLayer(const tvRayCastFrame& frame, int in, int out)
{
  tvRayCastTargets& T = this->Targets;
  T.BindWalk(out);
  vtkShaderProgram* prog = this->Programs.Walk->Program;
  frame.Window->GetShaderCache()->ReadyShaderProgram(prog);
  this->Mesh.Bind(prog);
  this->TF.Bind(prog, frame.IntegrationMode);
  this->Programs.SetSpareSamplers(prog, frame.PointScalars);
  this->Tables.Bind(prog);
  vtkTextureObject* const inputs[9] = { T.Entry, T.Color[in], T.State[in], T.Stats[in],
    this->SceneDepth.GetTexture(), this->Visible.GetTexture(), this->BVHNodes.GetTexture(),
    this->BVHItems.GetTexture(), this->BVHCorners.GetTexture() };
  const char* const names[9] = { "tvEntry", "tvColorIn", "tvStateIn", "tvStatsIn", "tvOpaqueDepth",
    "tvVisible", "tvBVHNodes", "tvBVHItems", "tvBVHCorners" };
  BindTextures(prog, inputs, names, 9);
  prog->SetUniformi("tvInShaderEntry", frame.InShader ? 1 : 0);
  prog->SetUniformi("tvLayerLimit", static_cast<int>(frame.LayerLimit));
  prog->SetUniformi("tvUseVisible", frame.EmptySpaceSkipping ? 1 : 0);
  prog->SetUniformi("tvMaxSteps", frame.MaxSteps);
  prog->SetUniformi("tvOverlaps", frame.Overlaps ? 1 : 0);
  prog->SetUniformf("tvTermination", static_cast<float>(frame.Termination));
  if (frame.Blending())
  {
    SetBlendUniforms(prog, frame.Blend);
    prog->SetUniformf("tvTermination", 3.0e38f); // the target holds an accumulator
  }
  const float depthScale[2] = { static_cast<float>(frame.Viewport[0]) / frame.Width,
    static_cast<float>(frame.Viewport[1]) / frame.Height };
  prog->SetUniform2f("tvDepthScale", depthScale);
  this->SetRayUniforms(prog, frame);
  tvOpenGLClipPlanes::SetUniforms(prog, frame.Clip);
  if (frame.Surfaces())
  {
    tv::SetIsoSurfaceUniforms(prog, frame.Iso);
  }
  if (frame.Shaded())
  {
    const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }; // the rays are in the mesh's frame
    this->Shading.Bind(prog, frame.Shade, identity);
  }
  this->Programs.Walk->Render();
  this->Shading.Unbind();
  UnbindTextures(inputs, 9);
  this->Tables.Unbind();
  this->TF.Unbind();
  this->Mesh.Unbind();
}

int tvRayCastPasses::WalkLayers(const tvRayCastFrame& frame, Result& result)
{
  if (!frame.InShader)
  {
    this->DrawBoundaryFaces(frame, false, 0);
  }
  int in = 0;
  for (int layer = 0; layer < frame.LayerLimit; ++layer)
  {
    const int out = 1 - in;
    this->WalkLayer(frame, in, out);
    in = out;
    result.Layers = layer + 1;
    if (frame.InShader)
    {
      break; // every layer walked
    }
    if (!this->DrawBoundaryFaces(frame, true, in))
    {
      break;
    }
    if (layer + 1 >= frame.MaxLayers)
    {
      result.LayerBoundHit = true; // going on past MaxLayers
    }
    if (layer + 1 == frame.LayerLimit)
    {
      result.LayersTruncated = true;
    }
  }
  return in;
}

int tvRayCastPasses::ResolveBlend(const tvRayCastFrame& frame, int in)
{
  // The accumulators to colours, into the other targets.
  tvRayCastTargets& T = this->Targets;
  const int out = 1 - in;
  T.BindWalk(out);
  vtkShaderProgram* prog = this->Programs.Resolve->Program;
  frame.Window->GetShaderCache()->ReadyShaderProgram(prog);
  this->TF.Bind(prog, frame.IntegrationMode);
  this->Programs.SetSpareSamplers(prog, frame.PointScalars);
  SetBlendUniforms(prog, frame.Blend);
  vtkTextureObject* const inputs[3] = { T.Color[in], T.State[in], T.Stats[in] };
  const char* const names[3] = { "tvColorIn", "tvStateIn", "tvStatsIn" };
  BindTextures(prog, inputs, names, 3);
  this->Programs.Resolve->Render();
  UnbindTextures(inputs, 3);
  this->TF.Unbind();
  return out;
}

long long tvRayCastPasses::CountPixels(const tvRayCastFrame& frame, int in, int above)
{
  // Pixels of the last state the counting pass keeps: those whose walk hit the step bound
  // (above < 0), or whose ray walked more than `above` layers (the one-pass walk).
  tvRayCastTargets& T = this->Targets;
  T.BindCount();
  vtkShaderProgram* prog = this->Programs.Count->Program;
  frame.Window->GetShaderCache()->ReadyShaderProgram(prog);
  T.State[in]->Activate();
  prog->SetUniformi("tvStateIn", T.State[in]->GetTextureUnit());
  prog->SetUniformi("tvLayersAbove", above);
  glBeginQuery(GL_SAMPLES_PASSED, this->CountQuery);
  this->Programs.Count->Render();
  glEndQuery(GL_SAMPLES_PASSED);
  GLuint samples = 0;
  glGetQueryObjectuiv(this->CountQuery, GL_QUERY_RESULT, &samples);
  T.State[in]->Deactivate();
  return static_cast<long long>(samples);
}

void tvRayCastPasses::MeasureLayers(const tvRayCastFrame& frame, int in, Result& result)
{
  // The most layers of any ray: doubling, then bisection, on counts of pixels above k.
  const long long layerLimit = frame.LayerLimit;
  int lo = 0, hi = 1; // max(1, layers) lies in (lo, hi] once CountPixels(hi) == 0
  while (hi <= layerLimit && this->CountPixels(frame, in, hi) > 0)
  {
    lo = hi;
    hi *= 2;
  }
  hi = std::min<int>(hi, static_cast<int>(layerLimit) + 1);
  while (hi - lo > 1)
  {
    const int mid = lo + (hi - lo) / 2;
    (this->CountPixels(frame, in, mid) > 0 ? lo : hi) = mid;
  }
  result.Layers = std::max(1, hi);
  result.LayersTruncated = result.Layers > layerLimit;
  result.Layers = std::min<int>(result.Layers, static_cast<int>(layerLimit));
  result.LayerBoundHit = result.Layers > frame.MaxLayers;
}

bool tvRayCastPasses::Read(vtkOpenGLRenderWindow* window, Target target, std::vector<float>& values)
{
  if (this->LastColor < 0 || this->Targets.Width <= 0)
  {
    return false;
  }
  tvRayCastTargets& T = this->Targets;
  tvOpenGLImageComposite::Read(
    window, T.FBO, target == Color ? T.Color[this->LastColor] : T.Stats[this->LastColor], values);
  return true;
}

void tvRayCastPasses::ReleaseGraphicsResources(vtkWindow* window)
{
  this->LastColor = -1;
  this->Mesh.ReleaseGraphicsResources(window);
  this->TF.ReleaseGraphicsResources(window);
  this->Tables.ReleaseGraphicsResources(window);
  this->Shading.ReleaseGraphicsResources(window);
  this->Targets.ReleaseGraphicsResources(window);
  this->Programs.ReleaseGraphicsResources(window);
  this->SceneDepth.ReleaseGraphicsResources(window);
  this->Composite.ReleaseGraphicsResources(window);
  for (auto* b : { &this->BVHNodes, &this->BVHItems, &this->BVHCorners, &this->Visible })
  {
    b->ReleaseGraphicsResources(window);
  }
  this->EmptyVAO->ReleaseGraphicsResources();
  if (this->Query != 0)
  {
    glDeleteQueries(1, &this->Query);
    glDeleteQueries(1, &this->CountQuery);
    this->Query = 0;
    this->CountQuery = 0;
  }
}
