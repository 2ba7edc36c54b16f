// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLShading.h"

#include "tvGPULayout.h"
#include "vtkTetraMesh.h"

#include "vtkOpenGLRenderWindow.h"
#include "vtkShaderProgram.h"

#include "tvShadingFS.h"

#include <vector>

std::string tvOpenGLShading::Glsl()
{
  return "#define TV_MAX_LIGHTS " + std::to_string(tv::shade::MaxLights) + "\n" + tvShadingFS;
}

void tvOpenGLShading::Compose(std::string& source, bool on)
{
  vtkShaderProgram::Substitute(source, "//TV::Shading", on ? Glsl() : std::string(), false);
}

bool tvOpenGLShading::Update(vtkOpenGLRenderWindow* window, const vtkTetraMesh* mesh,
  const tv::shade::Model& model, std::string& error)
{
  if (!model.Active || !mesh)
  {
    if (this->Normals.IsReady())
    {
      this->ReleaseGraphicsResources(window);
    }
    return true;
  }
  if (this->Mesh == mesh && this->MeshTime == mesh->GetBuildTime() &&
    this->Smooth == model.Smooth && this->Normals.IsReady())
  {
    return true;
  }
  std::vector<tv::GPUNormal> normals;
  if (model.Smooth)
  {
    std::vector<double> g;
    tv::shade::VertexGradients(*mesh, g);
    normals.resize(g.size() / 3);
    for (size_t p = 0; p < normals.size(); ++p)
    {
      normals[p] = { static_cast<float>(g[3 * p]), static_cast<float>(g[3 * p + 1]),
        static_cast<float>(g[3 * p + 2]), 0.0f };
    }
  }
  else
  {
    normals.resize(static_cast<size_t>(mesh->GetNumberOfTets()));
    for (size_t t = 0; t < normals.size(); ++t)
    {
      double g[3], g0;
      mesh->GetTetGradient(static_cast<vtkIdType>(t), g, g0);
      normals[t] = { static_cast<float>(g[0]), static_cast<float>(g[1]), static_cast<float>(g[2]),
        0.0f };
    }
  }
  if (normals.empty())
  {
    normals.assign(1, tv::GPUNormal{ 0, 0, 0, 0 }); // a texture of the sampler's type
  }
  if (!this->Normals.Upload(window, reinterpret_cast<const float*>(normals.data()), normals.size(),
        4,
        model.Smooth ? "the points' gradients (smooth shading)" : "the tets' gradients (shading)",
        error))
  {
    return false;
  }
  this->Mesh = mesh;
  this->MeshTime = mesh->GetBuildTime();
  this->Smooth = model.Smooth;
  return true;
}

void tvOpenGLShading::Bind(
  vtkShaderProgram* program, const tv::shade::Model& model, const double rayToNormals[9])
{
  if (!program->IsUniformUsed("tvNormals"))
  {
    return;
  }
  this->Normals.Bind(program, "tvNormals");
  this->Bound = true;
  float direction[tv::shade::MaxLights][4] = {};
  float diffuse[tv::shade::MaxLights][3] = {};
  float specular[tv::shade::MaxLights][3] = {};
  for (int i = 0; i < model.Count; ++i)
  {
    const tv::shade::Light& L = model.Lights[i];
    for (int k = 0; k < 3; ++k)
    {
      direction[i][k] = static_cast<float>(L.Direction[k]);
      diffuse[i][k] = static_cast<float>(L.Diffuse[k]);
      specular[i][k] = static_cast<float>(L.Specular[k]);
    }
    direction[i][3] = L.Headlight ? 1.0f : 0.0f;
  }
  const float material[4] = { static_cast<float>(model.Ambient), static_cast<float>(model.Diffuse),
    static_cast<float>(model.Specular), static_cast<float>(model.SpecularPower) };
  float m[9]; // GLSL mat3 uniforms are column-major
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      m[3 * c + r] = static_cast<float>(rayToNormals[3 * r + c]);
    }
  }
  program->SetUniformi("tvShadeSmooth", model.Smooth ? 1 : 0);
  program->SetUniformi("tvShadeSubdivisions", model.Subdivisions);
  program->SetUniform4f("tvShadeMaterial", material);
  program->SetUniformi("tvShadeLightCount", model.Count);
  program->SetUniform4fv("tvShadeLightDirection", tv::shade::MaxLights, direction);
  program->SetUniform3fv("tvShadeLightDiffuse", tv::shade::MaxLights, diffuse);
  program->SetUniform3fv("tvShadeLightSpecular", tv::shade::MaxLights, specular);
  program->SetUniformMatrix3x3("tvShadeRayToNormals", m);
}

void tvOpenGLShading::Unbind()
{
  if (this->Bound)
  {
    this->Normals.Unbind();
    this->Bound = false;
  }
}

void tvOpenGLShading::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Normals.ReleaseGraphicsResources(window);
  this->Mesh = nullptr;
  this->MeshTime = 0;
}
