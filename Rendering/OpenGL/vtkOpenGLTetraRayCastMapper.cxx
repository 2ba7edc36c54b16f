// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOpenGLTetraRayCastMapper.h"

#include "tvBlendModes.h"
#include "tvOpenGLClipPlanes.h"
#include "tvBoundaryBVH.h"
#include "tvOpenGLMeshBuffers.h"
#include "tvOpenGLTransferFunction.h"
#include "tvRayCastPrograms.h"
#include "tvRayCastTargets.h"
#include "tvScopedVolumeGLState.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "tvOpenGLIntegrationTables.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <sstream>

struct vtkOpenGLTetraRayCastMapper::Internals
{
  tvOpenGLMeshBuffers Mesh;
  tvOpenGLTransferFunction TF;
  tvOpenGLIntegrationTables Tables;
  tvRayCastTargets Targets;
  tvRayCastPrograms Programs;
  vtkNew<vtkOpenGLBufferObject> BoundaryBuffer;
  vtkNew<vtkTextureObject> BoundaryTexture;
  vtkNew<vtkOpenGLBufferObject> BVHNodeBuffer; // the boundary faces' BVH (tvBoundaryBVH.h)
  vtkNew<vtkTextureObject> BVHNodeTexture;
  vtkNew<vtkOpenGLBufferObject> BVHItemBuffer;
  vtkNew<vtkTextureObject> BVHItemTexture;
  vtkNew<vtkOpenGLBufferObject> BVHCornerBuffer;
  vtkNew<vtkTextureObject> BVHCornerTexture;
  bool HaveBVH = false; // the mesh's tree fits the GPU layout
  tv::BVH HostTree;      // the same tree on the host (EstimateLayers)
  vtkMTimeType HostTreeTime = 0;
  size_t BVHBytes = 0;
  vtkNew<vtkOpenGLBufferObject> VisibleBuffer;
  vtkNew<vtkTextureObject> VisibleTexture;
  vtkNew<vtkOpenGLVertexArrayObject> EmptyVAO;
  vtkMTimeType BoundaryMeshTime = 0;
  vtkMTimeType VisibleMeshTime = 0;
  vtkMTimeType VisibleTFTime = 0;
  long long BoundaryFaces = 0;
  size_t BoundaryBytes = 0;
  size_t VisibleBytes = 0;
  unsigned int Query = 0;      // GL_ANY_SAMPLES_PASSED of the peel passes
  unsigned int CountQuery = 0; // GL_SAMPLES_PASSED of the counting pass

  // The BVH of the boundary faces for the walk's own re-entry (the reference's tree, laid out
  // by tv::FlattenBoundaryBVH); HaveBVH false when the mesh has too many boundary faces.
  bool UploadBVH(vtkOpenGLRenderWindow* win, vtkTetraMesh* mesh, std::string& error)
  {
    std::vector<double> boxes;
    tv::BoundaryFaceBoxes(mesh, boxes);
    double b[6];
    mesh->GetBounds(b);
    const double diag =
      std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
        (b[5] - b[4]) * (b[5] - b[4]));
    tv::BVH tree;
    tree.Build(boxes, 0.0);
    std::vector<tv::GPUBVHNode> nodes;
    std::vector<int32_t> items;
    std::vector<float> corners;
    // Padded well above float rounding of the shifted coordinates and of the slab test.
    this->HaveBVH = tv::FlattenBoundaryBVH(
      tree, mesh, this->Mesh.GetShift(), 1e-5 * (diag > 0 ? diag : 1.0), nodes, items, corners) &&
      static_cast<long long>(std::max(2 * nodes.size(), corners.size() / 4)) <=
        tvOpenGLMeshBuffers::GetMaxTextureBufferSize();
    if (!this->HaveBVH || nodes.empty())
    {
      nodes.assign(1, tv::GPUBVHNode{ { 1, 1, 1 }, -1, { 0, 0, 0 }, 0 }); // an empty box
      items.assign(1, 0);
      corners.assign(12, 0.0f);
    }
    this->BVHNodeTexture->SetContext(win);
    this->BVHNodeTexture->SetInternalFormat(GL_RGBA32F);
    this->BVHNodeTexture->SetFormat(GL_RGBA);
    this->BVHNodeTexture->SetDataType(GL_FLOAT);
    this->BVHCornerTexture->SetContext(win);
    this->BVHCornerTexture->SetInternalFormat(GL_RGBA32F);
    this->BVHCornerTexture->SetFormat(GL_RGBA);
    this->BVHCornerTexture->SetDataType(GL_FLOAT);
    this->BVHItemTexture->SetContext(win);
    this->BVHItemTexture->SetInternalFormat(GL_R32I);
    this->BVHItemTexture->SetFormat(GL_RED_INTEGER);
    this->BVHItemTexture->SetDataType(GL_INT);
    const unsigned int texels = static_cast<unsigned int>(2 * nodes.size());
    if (!this->BVHNodeBuffer->Upload(reinterpret_cast<const float*>(nodes.data()), 4 * texels,
          vtkOpenGLBufferObject::TextureBuffer) ||
      !this->BVHNodeTexture->CreateTextureBuffer(texels, 4, VTK_FLOAT, this->BVHNodeBuffer) ||
      !this->BVHItemBuffer->Upload(items, vtkOpenGLBufferObject::TextureBuffer) ||
      !this->BVHItemTexture->CreateTextureBuffer(
        static_cast<unsigned int>(items.size()), 1, VTK_INT, this->BVHItemBuffer) ||
      !this->BVHCornerBuffer->Upload(corners, vtkOpenGLBufferObject::TextureBuffer) ||
      !this->BVHCornerTexture->CreateTextureBuffer(
        static_cast<unsigned int>(corners.size() / 4), 4, VTK_FLOAT, this->BVHCornerBuffer))
    {
      error = "uploading the BVH of the boundary faces failed";
      return false;
    }
    this->BVHBytes = nodes.size() * sizeof(tv::GPUBVHNode) + items.size() * sizeof(int32_t) +
      corners.size() * sizeof(float);
    return true;
  }
};

vtkStandardNewMacro(vtkOpenGLTetraRayCastMapper);

vtkOpenGLTetraRayCastMapper::vtkOpenGLTetraRayCastMapper()
  : Impl(new Internals)
{
}

vtkOpenGLTetraRayCastMapper::~vtkOpenGLTetraRayCastMapper() = default;

bool vtkOpenGLTetraRayCastMapper::IsSupported(vtkRenderWindow* window, std::string* why)
{
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(window);
  if (!win)
  {
    if (why)
    {
      *why = "not an OpenGL render window";
    }
    return false;
  }
  win->MakeCurrent();
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major < 3 || (major == 3 && minor < 3))
  {
    if (why)
    {
      std::ostringstream s;
      s << "OpenGL " << major << "." << minor
        << " lacks what the ray caster needs (3.3: occlusion queries, float targets)";
      *why = s.str();
    }
    return false;
  }
  if (tvOpenGLMeshBuffers::GetMaxTextureBufferSize() <= 0)
  {
    if (why)
    {
      *why = "the GL reports no texture buffers";
    }
    return false;
  }
  return true;
}

bool vtkOpenGLTetraRayCastMapper::CheckLimits(vtkRenderer* ren, vtkVolume* vol, std::string* why)
{
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    if (why)
    {
      *why = "not an OpenGL render window";
    }
    return false;
  }
  if (!this->PrepareInput(vol))
  {
    if (why)
    {
      *why = this->LastError;
    }
    return false;
  }
  win->MakeCurrent();
  const long long limit = this->MaxTextureBufferSizeForTesting > 0
    ? this->MaxTextureBufferSizeForTesting
    : tvOpenGLMeshBuffers::GetMaxTextureBufferSize();
  const long long nt = this->Mesh->GetNumberOfTets();
  const long long np = this->Mesh->GetNumberOfPoints();
  const long long nb = static_cast<long long>(this->Mesh->GetBoundaryFaces().size());
  const long long floatExact = 1LL << 24; // tet ids travel through float targets
  if (nt > limit || np > limit || nb > limit || nt >= floatExact)
  {
    if (why)
    {
      std::ostringstream s;
      s << "mesh of " << nt << " tets, " << np << " points and " << nb
        << " boundary faces exceeds the buffer limit of " << std::min(limit, floatExact)
        << " texels";
      *why = s.str();
    }
    return false;
  }
  return true;
}

bool vtkOpenGLTetraRayCastMapper::SupportsBlendMode(int mode) const
{
  return tv::blend::IsSupported(mode);
}

double vtkOpenGLTetraRayCastMapper::GetGPUBytesPerTet() const
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  if (nt == 0)
  {
    return 0.0;
  }
  return static_cast<double>(
           this->Impl->Mesh.GetGPUBytes() + this->Impl->BoundaryBytes + this->Impl->BVHBytes +
           this->Impl->VisibleBytes) /
    static_cast<double>(nt);
}

namespace
{
/// Camera uniforms in the mesh's shifted frame.
struct RayFrame
{
  float NearO[3], NearDx[3], NearDy[3], FarO[3], FarDx[3], FarDy[3];
  float WorldToClip[16]; // column-major
};

RayFrame ComputeRayFrame(vtkRenderer* ren, const double shift[3])
{
  RayFrame f;
  double aspect = ren->GetTiledAspectRatio();
  vtkMatrix4x4* m = ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
  vtkNew<vtkMatrix4x4> shifted;
  shifted->DeepCopy(m);
  for (int r = 0; r < 4; ++r)
  {
    double add = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      add += m->GetElement(r, k) * shift[k];
    }
    shifted->SetElement(r, 3, m->GetElement(r, 3) + add);
  }
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      f.WorldToClip[c * 4 + r] = static_cast<float>(shifted->GetElement(r, c));
    }
  }
  vtkNew<vtkMatrix4x4> inv;
  vtkMatrix4x4::Invert(shifted, inv);
  auto unproject = [&](double x, double y, double z, double out[3]) {
    double in[4] = { x, y, z, 1.0 }, o[4];
    inv->MultiplyPoint(in, o);
    for (int k = 0; k < 3; ++k)
    {
      out[k] = o[k] / o[3];
    }
  };
  double p[3][3];
  for (int plane = 0; plane < 2; ++plane)
  {
    const double z = plane == 0 ? -1.0 : 1.0;
    unproject(0, 0, z, p[0]);
    unproject(1, 0, z, p[1]);
    unproject(0, 1, z, p[2]);
    float* O = plane == 0 ? f.NearO : f.FarO;
    float* Dx = plane == 0 ? f.NearDx : f.FarDx;
    float* Dy = plane == 0 ? f.NearDy : f.FarDy;
    for (int k = 0; k < 3; ++k)
    {
      O[k] = static_cast<float>(p[0][k]);
      Dx[k] = static_cast<float>(p[1][k] - p[0][k]);
      Dy[k] = static_cast<float>(p[2][k] - p[0][k]);
    }
  }
  return f;
}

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

void SetRayUniforms(vtkShaderProgram* prog, const RayFrame& f, int w, int h)
{
  prog->SetUniform3f("tvNearO", f.NearO);
  prog->SetUniform3f("tvNearDx", f.NearDx);
  prog->SetUniform3f("tvNearDy", f.NearDy);
  prog->SetUniform3f("tvFarO", f.FarO);
  prog->SetUniform3f("tvFarDx", f.FarDx);
  prog->SetUniform3f("tvFarDy", f.FarDy);
  const float size[2] = { static_cast<float>(w), static_cast<float>(h) };
  prog->SetUniform2f("tvTargetSize", size);
  prog->SetUniformMatrix4x4("tvWorldToClip", const_cast<float*>(f.WorldToClip));
}
}

int vtkOpenGLTetraRayCastMapper::EstimateLayers(vtkRenderer* ren, vtkVolume* vol, int samples)
{
  if (!ren || !ren->GetActiveCamera() || !this->PrepareInput(vol))
  {
    return 0;
  }
  Internals& I = *this->Impl;
  if (I.HostTreeTime != this->Mesh->GetTopologyTime())
  {
    std::vector<double> boxes;
    tv::BoundaryFaceBoxes(this->Mesh, boxes);
    I.HostTree.Build(boxes, 0.0);
    I.HostTreeTime = this->Mesh->GetTopologyTime();
  }
  const double zero[3] = { 0, 0, 0 };
  const RayFrame f = ComputeRayFrame(ren, zero);
  int most = 0;
  samples = std::max(1, samples);
  for (int j = 0; j < samples; ++j)
  {
    for (int i = 0; i < samples; ++i)
    {
      const double x = 2.0 * (i + 0.5) / samples - 1.0, y = 2.0 * (j + 0.5) / samples - 1.0;
      double O[3], D[3];
      for (int k = 0; k < 3; ++k)
      {
        O[k] = f.NearO[k] + x * f.NearDx[k] + y * f.NearDy[k];
        D[k] = f.FarO[k] + x * f.FarDx[k] + y * f.FarDy[k] - O[k];
      }
      most = std::max(most, tv::CountEntries(this->Mesh, I.HostTree, O, D));
    }
  }
  return most;
}

// One frame's window, targets and parameters, shared by the passes of Render.
struct vtkOpenGLTetraRayCastMapper::Pass
{
  vtkOpenGLRenderWindow* Window = nullptr;
  vtkOpenGLState* State = nullptr;
  RayFrame Frame;
  tv::blend::Params Blend;
  tv::clip::Planes Clip; // in the rays' frame, the mesh's shifted one
  bool Blending = false;
  bool Overlaps = false;
  bool InShader = false; // every layer's entry from the BVH, in the walk itself
  int MaxSteps = 0;
  long long LayerLimit = 1;
  int Width = 0, Height = 0;                                  // the targets
  int ViewportWidth = 0, ViewportHeight = 0, X0 = 0, Y0 = 0; // the renderer's tile
};

bool vtkOpenGLTetraRayCastMapper::UploadBoundary(vtkOpenGLRenderWindow* win, std::string& error)
{
  Internals& I = *this->Impl;
  if (I.BoundaryMeshTime == this->Mesh->GetTopologyTime() && I.BoundaryTexture->GetHandle() != 0)
  {
    return true;
  }
  const auto& faces = this->Mesh->GetBoundaryFaces();
  std::vector<int32_t> codes(faces.begin(), faces.end());
  if (codes.empty())
  {
    codes.push_back(0);
  }
  I.BoundaryTexture->SetContext(win);
  I.BoundaryTexture->SetInternalFormat(GL_R32I);
  I.BoundaryTexture->SetFormat(GL_RED_INTEGER);
  I.BoundaryTexture->SetDataType(GL_INT);
  if (!I.BoundaryBuffer->Upload(codes, vtkOpenGLBufferObject::TextureBuffer) ||
    !I.BoundaryTexture->CreateTextureBuffer(
      static_cast<unsigned int>(codes.size()), 1, VTK_INT, I.BoundaryBuffer))
  {
    error = "uploading the boundary faces failed";
    return false;
  }
  I.BoundaryFaces = static_cast<long long>(faces.size());
  I.BoundaryBytes = codes.size() * sizeof(int32_t);
  if (!I.UploadBVH(win, this->Mesh, error))
  {
    return false;
  }
  I.BoundaryMeshTime = this->Mesh->GetTopologyTime();
  return true;
}

bool vtkOpenGLTetraRayCastMapper::UploadVisibility(vtkOpenGLRenderWindow* win, std::string& error)
{
  Internals& I = *this->Impl;
  const bool visibilityChanged = this->UpdateVisibility();
  if (!visibilityChanged && I.VisibleTexture->GetHandle() != 0 &&
    I.VisibleMeshTime == this->Mesh->GetBuildTime())
  {
    return true;
  }
  I.VisibleTexture->SetContext(win);
  I.VisibleTexture->SetInternalFormat(GL_R8); // normalized: the shader reads 0 or 1/255
  I.VisibleTexture->SetFormat(GL_RED);
  I.VisibleTexture->SetDataType(GL_UNSIGNED_BYTE);
  if (!I.VisibleBuffer->Upload(this->Visible, vtkOpenGLBufferObject::TextureBuffer) ||
    !I.VisibleTexture->CreateTextureBuffer(static_cast<unsigned int>(this->Mesh->GetNumberOfTets()),
      1, VTK_UNSIGNED_CHAR, I.VisibleBuffer))
  {
    error = "uploading the visibility flags failed";
    return false;
  }
  I.VisibleBytes = this->Visible.size();
  I.VisibleMeshTime = this->Mesh->GetBuildTime();
  return true;
}

bool vtkOpenGLTetraRayCastMapper::UploadInputs(vtkOpenGLRenderWindow* win, std::string& error)
{
  Internals& I = *this->Impl;
  if (!I.Mesh.Update(win, this->Mesh, true, error) || !this->UploadBoundary(win, error) ||
    !this->UploadVisibility(win, error))
  {
    return false;
  }
  std::string tableError;
  if (!I.TF.Update(win, *this->TransferFunction) ||
    !I.Tables.Update(win, this->LastIntegrationMode, this->TransferFunction,
      this->GetTransferFunctionRange(),
      this->Mesh->GetLongestEdge() > 0 ? this->Mesh->GetLongestEdge() : 1.0, tableError))
  {
    error = "uploading the transfer function failed" +
      (tableError.empty() ? std::string() : ": " + tableError);
    return false;
  }
  return true;
}

bool vtkOpenGLTetraRayCastMapper::SetUpPass(
  vtkRenderer* ren, vtkVolume* vol, Pass& p, std::string& error)
{
  Internals& I = *this->Impl;
  ren->GetTiledSizeAndOrigin(&p.ViewportWidth, &p.ViewportHeight, &p.X0, &p.Y0);
  if (p.ViewportWidth <= 0 || p.ViewportHeight <= 0)
  {
    return false; // nothing to draw, no error
  }
  // While the camera moves (the interactor raises the desired update rate), optionally cast
  // half the rays in each direction; the still frame that follows is full size.
  this->LastReduced = this->InteractiveReduction &&
    p.Window->GetDesiredUpdateRate() > this->InteractiveUpdateRate;
  p.Width = this->LastReduced ? (p.ViewportWidth + 1) / 2 : p.ViewportWidth;
  p.Height = this->LastReduced ? (p.ViewportHeight + 1) / 2 : p.ViewportHeight;
  if (!I.Targets.Resize(p.Window, p.Width, p.Height))
  {
    error = "cannot allocate the float render targets";
    return false;
  }
  this->GetBlendParams(vol, p.Blend.Mode, p.Blend.UnitDistance, p.Blend.ScalarRange);
  p.Blending = p.Blend.Mode != tv::blend::Composite;
  const double* sh = I.Mesh.GetShift();
  const double shiftToWorld[16] = { 1, 0, 0, sh[0], 0, 1, 0, sh[1], 0, 0, 1, sh[2], 0, 0, 0, 1 };
  if (!this->GetClipPlanes(shiftToWorld, p.Clip))
  {
    return false; // GetClipPlanes reported why
  }
  if (!I.Programs.Ready(p.Window, &error, p.Blend.Mode))
  {
    return false;
  }
  p.Frame = ComputeRayFrame(ren, I.Mesh.GetShift());
  p.Overlaps = this->Mesh->HasOverlaps();
  p.MaxSteps = this->MaxStepsPerRay;
  if (p.MaxSteps <= 0)
  {
    const double c = std::cbrt(static_cast<double>(this->Mesh->GetNumberOfTets()));
    p.MaxSteps = static_cast<int>(std::min(4096.0 + 8.0 * c * c, 1.0e7));
  }
  // With the BVH, the walk finds every layer's entry itself: no entry or peel pass.
  p.InShader = this->BVHReentry && I.HaveBVH;
  // Every peel pass takes, per pixel, a boundary face strictly after the last one in the
  // order the peel uses, so a ray has at most as many layers as there are boundary faces;
  // passes beyond MaxLayers go on (with a warning) up to that and HardLayerLimit.
  p.LayerLimit = std::max<long long>(1, std::min<long long>(HardLayerLimit, I.BoundaryFaces + 1));
  return true;
}

void vtkOpenGLTetraRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    this->ReportError("vtkOpenGLTetraRayCastMapper needs an OpenGL render window.");
    return;
  }
  std::string error;
  if (!this->CheckLimits(ren, vol, &error))
  {
    if (this->LastError.empty())
    {
      this->ReportError("vtkOpenGLTetraRayCastMapper: " + error);
    }
    return;
  }
  Pass p;
  p.Window = win;
  p.State = win->GetState();
  if (!this->UploadInputs(win, error) || !this->SetUpPass(ren, vol, p, error))
  {
    if (!error.empty())
    {
      this->ReportError("vtkOpenGLTetraRayCastMapper: " + error);
    }
    return;
  }
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = p.State;
  tvScopedVolumeGLState saved(ostate);

  tvRayCastTargets& T = I.Targets;
  T.FBO->SaveCurrentBindingsAndBuffers();
  // The scene's depth (opaque geometry drawn before the volume), read from the current target.
  T.CopyOpaqueDepth(p.X0, p.Y0, p.ViewportWidth, p.ViewportHeight);

  ostate->vtkglViewport(0, 0, p.Width, p.Height);
  ostate->vtkglDisable(GL_SCISSOR_TEST);
  ostate->vtkglDisable(GL_BLEND);
  ostate->vtkglDisable(GL_CULL_FACE);
  ostate->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glEnable(GL_DEPTH_CLAMP);

  // Clear the first layer's inputs.
  T.BindWalk(0);
  ostate->vtkglClearColor(0, 0, 0, 0);
  ostate->vtkglClear(GL_COLOR_BUFFER_BIT);

  if (I.Query == 0)
  {
    glGenQueries(1, &I.Query);
    glGenQueries(1, &I.CountQuery);
  }
  int in = this->WalkLayers(p);
  if (p.Blending)
  {
    in = this->ResolveBlend(p, in);
  }
  if (p.InShader)
  {
    this->MeasureLayers(p, in);
  }
  this->WarnAboutLayers(p);
  this->StepBoundHits = this->CountPixels(p, in, -1);
  if (this->StepBoundHits > 0)
  {
    vtkWarningMacro(<< this->StepBoundHits << " rays hit the walk's step bound (" << p.MaxSteps
                    << ") or found no exit face.");
  }
  this->LastWindow = win;
  this->LastColor = in;
  this->ReadBackResults(p, in);
  glDisable(GL_DEPTH_CLAMP);
  T.FBO->RestorePreviousBindingsAndBuffers();
  this->BlendOntoWindow(p, in);
}

bool vtkOpenGLTetraRayCastMapper::DrawBoundaryFaces(const Pass& p, bool peel, int stateIn)
{
  Internals& I = *this->Impl;
  tvRayCastTargets& T = I.Targets;
  vtkOpenGLState* ostate = p.State;
  T.BindEntry();
  ostate->vtkglClearColor(0, -1, 0, 0);
  ostate->vtkglClearDepth(1.0);
  ostate->vtkglDepthMask(GL_TRUE);
  ostate->vtkglClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  ostate->vtkglEnable(GL_DEPTH_TEST);
  ostate->vtkglDepthFunc(GL_LESS);
  vtkShaderProgram* prog = I.Programs.Entry;
  p.Window->GetShaderCache()->ReadyShaderProgram(prog);
  I.Mesh.Bind(prog);
  I.Programs.SetSpareSamplers(prog, this->Mesh->HasPointScalars());
  I.BoundaryTexture->Activate();
  prog->SetUniformi("tvBoundaryFaces", I.BoundaryTexture->GetTextureUnit());
  T.State[stateIn]->Activate();
  prog->SetUniformi("tvStateIn", T.State[stateIn]->GetTextureUnit());
  prog->SetUniformi("tvPeel", peel ? 1 : 0);
  prog->SetUniformi("tvOverlaps", p.Overlaps ? 1 : 0);
  SetRayUniforms(prog, p.Frame, p.Width, p.Height);
  I.EmptyVAO->Bind();
  if (peel)
  {
    glBeginQuery(GL_ANY_SAMPLES_PASSED, I.Query);
  }
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * I.BoundaryFaces));
  GLuint any = 1;
  if (peel)
  {
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    glGetQueryObjectuiv(I.Query, GL_QUERY_RESULT, &any);
  }
  I.EmptyVAO->Release();
  T.State[stateIn]->Deactivate();
  I.BoundaryTexture->Deactivate();
  I.Mesh.Unbind();
  ostate->vtkglDisable(GL_DEPTH_TEST);
  return any != 0;
}

void vtkOpenGLTetraRayCastMapper::WalkLayer(const Pass& p, int in, int out)
{
  Internals& I = *this->Impl;
  tvRayCastTargets& T = I.Targets;
  T.BindWalk(out);
  vtkShaderProgram* prog = I.Programs.Walk->Program;
  p.Window->GetShaderCache()->ReadyShaderProgram(prog);
  I.Mesh.Bind(prog);
  I.TF.Bind(prog, this->LastIntegrationMode);
  I.Programs.SetSpareSamplers(prog, this->Mesh->HasPointScalars());
  I.Tables.Bind(prog);
  vtkTextureObject* inputs[9] = { T.Entry, T.Color[in], T.State[in], T.Stats[in], T.OpaqueDepth,
    I.VisibleTexture, I.BVHNodeTexture, I.BVHItemTexture, I.BVHCornerTexture };
  const char* names[9] = { "tvEntry", "tvColorIn", "tvStateIn", "tvStatsIn", "tvOpaqueDepth",
    "tvVisible", "tvBVHNodes", "tvBVHItems", "tvBVHCorners" };
  for (int k = 0; k < 9; ++k)
  {
    inputs[k]->Activate();
    prog->SetUniformi(names[k], inputs[k]->GetTextureUnit());
  }
  prog->SetUniformi("tvInShaderEntry", p.InShader ? 1 : 0);
  prog->SetUniformi("tvLayerLimit", static_cast<int>(p.LayerLimit));
  prog->SetUniformi("tvUseVisible", this->EmptySpaceSkipping ? 1 : 0);
  prog->SetUniformi("tvMaxSteps", p.MaxSteps);
  prog->SetUniformi("tvOverlaps", p.Overlaps ? 1 : 0);
  prog->SetUniformf("tvTermination", static_cast<float>(this->EarlyTerminationAlpha));
  if (p.Blending)
  {
    SetBlendUniforms(prog, p.Blend);
    prog->SetUniformf("tvTermination", 3.0e38f); // the target holds an accumulator
  }
  const float depthScale[2] = { static_cast<float>(p.ViewportWidth) / p.Width,
    static_cast<float>(p.ViewportHeight) / p.Height };
  prog->SetUniform2f("tvDepthScale", depthScale);
  SetRayUniforms(prog, p.Frame, p.Width, p.Height);
  tvOpenGLClipPlanes::SetUniforms(prog, p.Clip);
  I.Programs.Walk->Render();
  for (auto* t : inputs)
  {
    t->Deactivate();
  }
  I.Tables.Unbind();
  I.TF.Unbind();
  I.Mesh.Unbind();
}

int vtkOpenGLTetraRayCastMapper::WalkLayers(const Pass& p)
{
  if (!p.InShader)
  {
    this->DrawBoundaryFaces(p, false, 0);
  }
  int in = 0;
  this->LastLayers = 0;
  this->LayerBoundHit = false;
  this->LayersTruncated = false;
  for (int layer = 0; layer < p.LayerLimit; ++layer)
  {
    const int out = 1 - in;
    this->WalkLayer(p, in, out);
    in = out;
    this->LastLayers = layer + 1;
    if (p.InShader)
    {
      break; // every layer walked
    }
    if (!this->DrawBoundaryFaces(p, true, in))
    {
      break;
    }
    if (layer + 1 >= this->MaxLayers)
    {
      this->LayerBoundHit = true; // going on past MaxLayers
    }
    if (layer + 1 == p.LayerLimit)
    {
      this->LayersTruncated = true;
    }
  }
  return in;
}

int vtkOpenGLTetraRayCastMapper::ResolveBlend(const Pass& p, int in)
{
  // The accumulators to colours, into the other targets.
  Internals& I = *this->Impl;
  tvRayCastTargets& T = I.Targets;
  const int out = 1 - in;
  T.BindWalk(out);
  vtkShaderProgram* prog = I.Programs.Resolve->Program;
  p.Window->GetShaderCache()->ReadyShaderProgram(prog);
  I.TF.Bind(prog, this->LastIntegrationMode);
  I.Programs.SetSpareSamplers(prog, this->Mesh->HasPointScalars());
  SetBlendUniforms(prog, p.Blend);
  vtkTextureObject* inputs[3] = { T.Color[in], T.State[in], T.Stats[in] };
  const char* names[3] = { "tvColorIn", "tvStateIn", "tvStatsIn" };
  for (int k = 0; k < 3; ++k)
  {
    inputs[k]->Activate();
    prog->SetUniformi(names[k], inputs[k]->GetTextureUnit());
  }
  I.Programs.Resolve->Render();
  for (auto* t : inputs)
  {
    t->Deactivate();
  }
  I.TF.Unbind();
  return out;
}

long long vtkOpenGLTetraRayCastMapper::CountPixels(const Pass& p, int in, int above)
{
  // Pixels of the last state the counting pass keeps: those whose walk hit the step bound
  // (above < 0), or whose ray walked more than `above` layers (the one-pass walk).
  Internals& I = *this->Impl;
  tvRayCastTargets& T = I.Targets;
  T.BindCount();
  vtkShaderProgram* prog = I.Programs.Count->Program;
  p.Window->GetShaderCache()->ReadyShaderProgram(prog);
  T.State[in]->Activate();
  prog->SetUniformi("tvStateIn", T.State[in]->GetTextureUnit());
  prog->SetUniformi("tvLayersAbove", above);
  glBeginQuery(GL_SAMPLES_PASSED, I.CountQuery);
  I.Programs.Count->Render();
  glEndQuery(GL_SAMPLES_PASSED);
  GLuint samples = 0;
  glGetQueryObjectuiv(I.CountQuery, GL_QUERY_RESULT, &samples);
  T.State[in]->Deactivate();
  return static_cast<long long>(samples);
}

void vtkOpenGLTetraRayCastMapper::MeasureLayers(const Pass& p, int in)
{
  // The most layers of any ray: doubling, then bisection, on counts of pixels above k.
  const long long layerLimit = p.LayerLimit;
  int lo = 0, hi = 1; // max(1, layers) lies in (lo, hi] once CountPixels(hi) == 0
  while (hi <= layerLimit && this->CountPixels(p, in, hi) > 0)
  {
    lo = hi;
    hi *= 2;
  }
  hi = std::min<int>(hi, static_cast<int>(layerLimit) + 1);
  while (hi - lo > 1)
  {
    const int mid = lo + (hi - lo) / 2;
    (this->CountPixels(p, in, mid) > 0 ? lo : hi) = mid;
  }
  this->LastLayers = std::max(1, hi);
  this->LayersTruncated = this->LastLayers > layerLimit;
  this->LastLayers = std::min<int>(this->LastLayers, static_cast<int>(layerLimit));
  this->LayerBoundHit = this->LastLayers > this->MaxLayers;
}

void vtkOpenGLTetraRayCastMapper::WarnAboutLayers(const Pass& p)
{
  if (!this->LayerBoundHit && !this->LayersTruncated)
  {
    return;
  }
  std::ostringstream msg;
  if (this->LayersTruncated)
  {
    msg << "rays cross more than " << p.LayerLimit << " boundary layers (the hard limit of "
        << HardLayerLimit << " passes, or the mesh's " << this->Impl->BoundaryFaces
        << " boundary faces): the image misses the layers behind them";
  }
  else if (p.InShader)
  {
    msg << "rays cross more boundary layers than MaxLayers (" << this->MaxLayers
        << "): the walk went on through " << this->LastLayers
        << " in all (one pass, each re-entry from the boundary faces' BVH)";
  }
  else
  {
    msg << "rays cross more boundary layers than MaxLayers (" << this->MaxLayers
        << "): peeling went on in further passes, " << this->LastLayers << " in all";
  }
  if (msg.str() != this->LastLayerWarning)
  {
    vtkWarningMacro(<< msg.str() << ".");
    this->LastLayerWarning = msg.str();
  }
}

void vtkOpenGLTetraRayCastMapper::ReadBackResults(const Pass& p, int in)
{
  tvRayCastTargets& T = this->Impl->Targets;
  const size_t pixels = static_cast<size_t>(p.Width) * p.Height;
  if (this->CaptureFloatImage)
  {
    this->CapturedImage.resize(pixels * 4);
    T.Read(T.Color[in], this->CapturedImage.data());
    this->CapturedSize[0] = p.Width;
    this->CapturedSize[1] = p.Height;
  }
  if (this->CollectStatistics)
  {
    std::vector<float> stats(pixels * 4);
    T.Read(T.Stats[in], stats.data());
    this->LastStatistics = Statistics();
    this->SegmentLengths.resize(pixels);
    for (size_t i = 0; i < this->SegmentLengths.size(); ++i)
    {
      this->LastStatistics.Steps += stats[4 * i];
      this->LastStatistics.IntegratedSteps += stats[4 * i + 1];
      this->LastStatistics.BackwardSteps += stats[4 * i + 3];
      this->LastStatistics.Rays += stats[4 * i] > 0.0f ? 1 : 0;
      this->SegmentLengths[i] = stats[4 * i + 2];
    }
  }
}

void vtkOpenGLTetraRayCastMapper::BlendOntoWindow(const Pass& p, int in)
{
  // Premultiplied "over" onto the window.
  Internals& I = *this->Impl;
  vtkOpenGLState* ostate = p.State;
  ostate->vtkglViewport(p.X0, p.Y0, p.ViewportWidth, p.ViewportHeight);
  ostate->vtkglEnable(GL_BLEND);
  ostate->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  ostate->vtkglDisable(GL_DEPTH_TEST);
  ostate->vtkglDepthMask(GL_FALSE);
  vtkShaderProgram* prog = I.Programs.Blend->Program;
  p.Window->GetShaderCache()->ReadyShaderProgram(prog);
  I.Targets.Color[in]->Activate();
  prog->SetUniformi("tvColor", I.Targets.Color[in]->GetTextureUnit());
  I.Programs.Blend->Render();
  I.Targets.Color[in]->Deactivate();
}

bool vtkOpenGLTetraRayCastMapper::ReadBackLastFloatImage()
{
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(this->LastWindow);
  tvRayCastTargets& T = this->Impl->Targets;
  if (!win || this->LastColor < 0 || T.Width <= 0)
  {
    return false;
  }
  win->MakeCurrent();
  T.FBO->SaveCurrentBindingsAndBuffers();
  this->CapturedImage.resize(static_cast<size_t>(T.Width) * T.Height * 4);
  T.Read(T.Color[this->LastColor], this->CapturedImage.data());
  this->CapturedSize[0] = T.Width;
  this->CapturedSize[1] = T.Height;
  T.FBO->RestorePreviousBindingsAndBuffers();
  return true;
}

void vtkOpenGLTetraRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  Internals& I = *this->Impl;
  this->LastColor = -1;
  this->LastWindow = nullptr;
  I.Mesh.ReleaseGraphicsResources(window);
  I.TF.ReleaseGraphicsResources(window);
  I.Tables.ReleaseGraphicsResources(window);
  I.Targets.ReleaseGraphicsResources(window);
  I.Programs.ReleaseGraphicsResources(window);
  I.BoundaryTexture->ReleaseGraphicsResources(window);
  I.BoundaryBuffer->ReleaseGraphicsResources();
  for (auto* t : { I.BVHNodeTexture.Get(), I.BVHItemTexture.Get(), I.BVHCornerTexture.Get() })
  {
    t->ReleaseGraphicsResources(window);
  }
  for (auto* b : { I.BVHNodeBuffer.Get(), I.BVHItemBuffer.Get(), I.BVHCornerBuffer.Get() })
  {
    b->ReleaseGraphicsResources();
  }
  I.VisibleTexture->ReleaseGraphicsResources(window);
  I.VisibleBuffer->ReleaseGraphicsResources();
  I.EmptyVAO->ReleaseGraphicsResources();
  if (I.Query != 0)
  {
    glDeleteQueries(1, &I.Query);
    glDeleteQueries(1, &I.CountQuery);
    I.Query = 0;
    I.CountQuery = 0;
  }
  I.BoundaryMeshTime = 0;
  I.VisibleMeshTime = 0;
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkOpenGLTetraRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaxStepsPerRay: " << this->MaxStepsPerRay << "\n";
  os << indent << "MaxLayers: " << this->MaxLayers << "\n";
  os << indent << "BVHReentry: " << this->BVHReentry << "\n";
  os << indent << "EarlyTerminationAlpha: " << this->EarlyTerminationAlpha << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "StepBoundHits: " << this->StepBoundHits << "\n";
  os << indent << "LastLayers: " << this->LastLayers << "\n";
  os << indent << "LayerBoundHit: " << this->LayerBoundHit << "\n";
  os << indent << "LayersTruncated: " << this->LayersTruncated << "\n";
}
