// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLIntegrationTables.h"

#include "tvModes.h"
#include "tvShaderDefines.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPreIntegrationTable.h"
#include "vtkTetraTransferFunction.h"

#include "tvIntegration.h"
#include "tvMesh.h"

#include "vtkOpenGLRenderWindow.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <vector>

tvOpenGLIntegrationTables::tvOpenGLIntegrationTables() = default;
tvOpenGLIntegrationTables::~tvOpenGLIntegrationTables() = default;

namespace
{
void LinearClamp(vtkTextureObject* t)
{
  t->SetMinificationFilter(vtkTextureObject::Linear);
  t->SetMagnificationFilter(vtkTextureObject::Linear);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  t->SetWrapR(vtkTextureObject::ClampToEdge);
}
}

bool tvOpenGLIntegrationTables::Update(vtkOpenGLRenderWindow* window, int mode,
  vtkTetraTransferFunction* tf, const double scalarRange[2], double maxLength, std::string& error)
{
  this->Rebuilt = false;
  if (this->PsiTexture->GetHandle() == 0 || this->PsiTexture->GetContext() != window)
  {
    const int n = vtkPartialPreIntegrationTable::Resolution;
    this->PsiTexture->SetContext(window);
    LinearClamp(this->PsiTexture);
    this->PsiTexture->SetInternalFormat(GL_R32F);
    this->PsiTexture->SetFormat(GL_RED);
    if (!this->PsiTexture->Create2DFromRaw(
          n, n, 1, VTK_FLOAT, const_cast<float*>(vtkPartialPreIntegrationTable::GetSharedTable())))
    {
      error = "uploading the psi table failed";
      return false;
    }
    this->PsiBytes = static_cast<size_t>(n) * n * sizeof(float);
  }
  if (mode == tv::integration::PreIntegrated)
  {
    bool rebuilt = false;
    if (!this->PreInt->Update(tf, scalarRange, maxLength, &rebuilt))
    {
      error = "the pre-integration table cannot be built (see its error)";
      return false;
    }
    if (rebuilt || this->Placeholder || this->PreIntTexture->GetHandle() == 0 ||
      this->UploadedTableTime != this->PreInt->GetMTime())
    {
      const int ns = this->PreInt->GetNumberOfScalarSamples();
      const int nl = this->PreInt->GetNumberOfLengthSamples();
      GLint max3D = 0;
      glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
      if (ns > max3D || nl > max3D)
      {
        error = "pre-integration table " + std::to_string(ns) + "x" + std::to_string(nl) +
          " exceeds GL_MAX_3D_TEXTURE_SIZE " + std::to_string(max3D);
        return false;
      }
      this->PreIntTexture->SetContext(window);
      LinearClamp(this->PreIntTexture);
      this->PreIntTexture->SetInternalFormat(GL_RGBA32F);
      this->PreIntTexture->SetFormat(GL_RGBA);
      if (!this->PreIntTexture->Create3DFromRaw(
            ns, ns, nl, 4, VTK_FLOAT, const_cast<float*>(this->PreInt->GetTable().data())))
      {
        error = "uploading the pre-integration table failed";
        return false;
      }
      this->PreIntBytes = this->PreInt->GetTable().size() * sizeof(float);
      this->UploadedTableTime = this->PreInt->GetMTime();
      this->Placeholder = false;
      this->Rebuilt = rebuilt;
    }
  }
  else if (this->PreIntTexture->GetHandle() == 0 || this->PreIntTexture->GetContext() != window)
  {
    std::vector<float> zero(2 * 2 * 2 * 4, 0.0f);
    this->PreIntTexture->SetContext(window);
    LinearClamp(this->PreIntTexture);
    this->PreIntTexture->SetInternalFormat(GL_RGBA32F);
    this->PreIntTexture->SetFormat(GL_RGBA);
    if (!this->PreIntTexture->Create3DFromRaw(2, 2, 2, 4, VTK_FLOAT, zero.data()))
    {
      error = "creating the pre-integration placeholder failed";
      return false;
    }
    this->Placeholder = true;
    this->PreIntBytes = zero.size() * sizeof(float);
  }
  return true;
}

void tvOpenGLIntegrationTables::Bind(vtkShaderProgram* program)
{
  this->PreIntTexture->Activate();
  this->PsiTexture->Activate();
  program->SetUniformi("tvPreIntTable", this->PreIntTexture->GetTextureUnit());
  program->SetUniformi("tvPsiTable", this->PsiTexture->GetTextureUnit());
  const double* r = this->PreInt->GetScalarRange();
  const float range[3] = {
    static_cast<float>(r[0]), static_cast<float>(r[1] > r[0] ? 1.0 / (r[1] - r[0]) : 1.0),
    static_cast<float>(this->PreInt->GetMaxLength() > 0 ? 1.0 / this->PreInt->GetMaxLength() : 1.0)
  };
  program->SetUniform3f("tvPreIntRange", range);
}

void tvOpenGLIntegrationTables::Unbind()
{
  this->PreIntTexture->Deactivate();
  this->PsiTexture->Deactivate();
}

void tvOpenGLIntegrationTables::ReleaseGraphicsResources(vtkWindow* window)
{
  this->PreIntTexture->ReleaseGraphicsResources(window);
  this->PsiTexture->ReleaseGraphicsResources(window);
  this->UploadedTableTime = 0;
}

std::string tvOpenGLIntegrationTables::ComposeShader(const std::string& source)
{
  std::string s = tv::WithShaderDefines(source);
  vtkShaderProgram::Substitute(s, "//TV::Mesh", tvMesh, false);
  vtkShaderProgram::Substitute(s, "//TV::Integration", tvIntegration, false);
  return s;
}
