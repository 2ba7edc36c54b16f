// SPDX-License-Identifier: BSD-3-Clause
#include "tvRayCastPrograms.h"

#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkShaderProgram.h"
#include "vtk_glew.h"

#include "tvBlendModeFunctions.h"
#include "tvBlendModes.h"
#include "tvIntegration.h"
#include "tvIsoSurfaceFS.h"
#include "tvMesh.h"
#include "tvOpenGLClipPlanes.h"
#include "tvOpenGLIntegrationTables.h"
#include "tvOpenGLQuad.h"
#include "tvOpenGLShading.h"
#include "tvRayCastBVH.h"
#include "tvRayCastCommon.h"
#include "tvRayCastCountFS.h"
#include "tvRayCastDepthFS.h"
#include "tvRayCastEntryFS.h"
#include "tvRayCastEntryVS.h"
#include "tvRayCastResolveFS.h"
#include "tvRayCastWalkFS.h"
#include "tvShaderDefines.h"

tvRayCastPrograms::tvRayCastPrograms() = default;
tvRayCastPrograms::~tvRayCastPrograms() = default;

namespace
{
// The program's blend mode (one of the TV_BLEND_* of tvModes.h), then its functions.
std::string BlendModeGLSL(int blendMode)
{
  return "#define TV_BLEND_MODE " + std::to_string(blendMode) + "\n" + tvBlendModeFunctions;
}

std::string Compose(const char* main, int blendMode = 0, bool iso = false, bool shade = false)
{
  // The defines of tvModes.h and the shared mesh and integration GLSL, with the tables of the
  // PreIntegrated and PartialPreIntegrated modes (tvOpenGLIntegrationTables), then the
  // ray-casting helpers.
  std::string s = tvOpenGLIntegrationTables::ComposeShader(main);
  vtkShaderProgram::Substitute(s, "//TV::Mesh", tvMesh);
  vtkShaderProgram::Substitute(s, "//TV::RayCommon", tvRayCastCommon);
  vtkShaderProgram::Substitute(s, "//TV::BVH", tvRayCastBVH);
  vtkShaderProgram::Substitute(s, "//TV::BlendModes", BlendModeGLSL(blendMode));
  tvOpenGLShading::Compose(s, shade);
  vtkShaderProgram::Substitute(s, "//TV::IsoSurface", iso ? tvIsoSurfaceFS : "");
  tvOpenGLClipPlanes::Compose(s);
  return s;
}
}

std::string tvRayCastPrograms::WalkSource(int blendMode, bool iso, bool shade)
{
  return Compose(tvRayCastWalkFS, blendMode, iso, shade);
}

std::string tvRayCastPrograms::ResolveSource(int blendMode)
{
  return Compose(tvRayCastResolveFS, blendMode);
}

bool tvRayCastPrograms::Ready(
  vtkOpenGLRenderWindow* window, std::string& error, int blendMode, bool iso, bool shade)
{
  if (blendMode != this->BlendMode || iso != this->Iso || shade != this->Shade)
  {
    for (auto* q : { &this->Walk, &this->Resolve })
    {
      if (*q)
      {
        (*q)->ReleaseGraphicsResources(window);
        q->reset();
      }
    }
    this->BlendMode = blendMode;
    this->Iso = iso;
    this->Shade = shade;
  }
  if (this->SpareUnitBase < 0)
  {
    GLint units = 0;
    glGetIntegerv(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS, &units);
    this->SpareUnitBase = units - 4;
  }
  if (!this->Entry)
  {
    const std::string vs = Compose(tvRayCastEntryVS);
    const std::string fs = Compose(tvRayCastEntryFS);
    this->Entry = window->GetShaderCache()->ReadyShaderProgram(vs.c_str(), fs.c_str(), "");
    if (!this->Entry)
    {
      error = "the entry/peel shader program does not compile or link";
      return false;
    }
  }
  if (blendMode != tv::blend::Composite &&
    !tv::ReadyQuad(window, this->Resolve, ResolveSource(blendMode), "resolve", error))
  {
    return false;
  }
  if (iso &&
    !tv::ReadyQuad(
      window, this->Depth, tv::WithShaderDefines(tvRayCastDepthFS), "isosurface depth", error))
  {
    return false;
  }
  return tv::ReadyQuad(window, this->Walk, WalkSource(blendMode, iso, shade), "walk", error) &&
    tv::ReadyQuad(window, this->Count, tv::WithShaderDefines(tvRayCastCountFS), "count", error);
}

void tvRayCastPrograms::SetSpareSamplers(vtkShaderProgram* program, bool pointScalars)
{
  const char* names[3] = { "tvCellScalars", "tvPreIntTable", "tvPsiTable" };
  for (int k = 0; k < 3; ++k)
  {
    if (k == 0 && !pointScalars)
    {
      continue;
    }
    if (program->IsUniformUsed(names[k]))
    {
      program->SetUniformi(names[k], this->SpareUnitBase + k);
    }
  }
}

void tvRayCastPrograms::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Entry)
  {
    this->Entry->ReleaseGraphicsResources(window);
    this->Entry = nullptr;
  }
  for (auto* q : { &this->Walk, &this->Count, &this->Resolve, &this->Depth })
  {
    if (*q)
    {
      (*q)->ReleaseGraphicsResources(window);
      q->reset();
    }
  }
}
