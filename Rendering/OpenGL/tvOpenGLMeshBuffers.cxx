// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLMeshBuffers.h"

#include "tvGPULayout.h"
#include "vtkTetraMesh.h"

#include "vtkOpenGLRenderWindow.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <sstream>
#include <vector>

tvOpenGLMeshBuffers::tvOpenGLMeshBuffers() = default;
tvOpenGLMeshBuffers::~tvOpenGLMeshBuffers() = default;

long long tvOpenGLMeshBuffers::GetMaxTextureBufferSize()
{
  GLint size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &size);
  return static_cast<long long>(size);
}

bool tvOpenGLMeshBuffers::Update(
  vtkOpenGLRenderWindow* window, vtkTetraMesh* mesh, bool withNeighbors, std::string& error)
{
  if (!mesh || mesh->GetNumberOfTets() == 0)
  {
    error = "no mesh to upload";
    return false;
  }
  if (mesh == this->LastMesh && mesh->GetBuildTime() == this->LastMeshTime &&
    (this->HaveNeighbors || !withNeighbors) && this->Tets.IsReady())
  {
    return true;
  }
  const long long nt = mesh->GetNumberOfTets();
  const long long np = mesh->GetNumberOfPoints();
  const long long limit = GetMaxTextureBufferSize();
  if (nt > limit || np > limit)
  {
    std::ostringstream s;
    s << "mesh of " << nt << " tets and " << np << " points exceeds GL_MAX_TEXTURE_BUFFER_SIZE ("
      << limit << " texels)";
    error = s.str();
    return false;
  }
  double b[6];
  mesh->GetBounds(b);
  for (int k = 0; k < 3; ++k)
  {
    this->Shift[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
  }
  this->CellScalars = !mesh->HasPointScalars();
  std::vector<tv::GPUPoint> points(np);
  const double* p = mesh->GetPoints();
  const double* s = mesh->GetScalars();
  for (long long i = 0; i < np; ++i)
  {
    points[i] = { static_cast<float>(p[3 * i] - this->Shift[0]),
      static_cast<float>(p[3 * i + 1] - this->Shift[1]),
      static_cast<float>(p[3 * i + 2] - this->Shift[2]),
      this->CellScalars ? 0.0f : static_cast<float>(s[i]) };
  }
  bool ok = this->Points.Upload(window, reinterpret_cast<const float*>(points.data()),
    static_cast<size_t>(np), 4, "the mesh's points", error);
  // The tets and neighbours change with the topology only: a new scalar field or time step
  // on the same cells re-uploads the points (which carry the point scalars) and nothing else.
  const bool topology = mesh != this->LastMesh ||
    mesh->GetTopologyTime() != this->LastTopologyTime || !this->Tets.IsReady() ||
    (withNeighbors && !this->HaveNeighbors);
  if (ok && topology)
  {
    ok = this->UploadTopology(window, mesh, withNeighbors, error);
  }
  this->Bytes = this->Points.GetBytes() + this->TopologyBytes;
  if (ok && this->CellScalars)
  {
    const std::vector<float> cs(s, s + nt);
    ok = this->CellScalarTexels.Upload(window, cs, 1, "the cell scalars", error);
    this->Bytes += this->CellScalarTexels.GetBytes();
  }
  if (!ok)
  {
    this->LastMesh = nullptr;
    return false;
  }
  this->LastMesh = mesh;
  this->LastMeshTime = mesh->GetBuildTime();
  this->LastTopologyTime = mesh->GetTopologyTime();
  return true;
}

bool tvOpenGLMeshBuffers::UploadTopology(
  vtkOpenGLRenderWindow* window, vtkTetraMesh* mesh, bool withNeighbors, std::string& error)
{
  const size_t nt = static_cast<size_t>(mesh->GetNumberOfTets());
  this->HaveNeighbors = false;
  this->BoundaryFaceCount = 0;
  if (!this->Tets.Upload(window, mesh->GetTets(), nt, 4, "the tets", error))
  {
    return false;
  }
  this->TopologyBytes = this->Tets.GetBytes();
  if (!withNeighbors)
  {
    return true;
  }
  // The boundary faces as tet * 4 + face codes; one placeholder texel for a mesh without any.
  const auto& faces = mesh->GetBoundaryFaces();
  std::vector<int32_t> codes(faces.begin(), faces.end());
  if (codes.empty())
  {
    codes.push_back(0);
  }
  if (!this->Neighbors.Upload(window, mesh->GetNeighbors(), nt, 4, "the neighbours", error) ||
    !this->BoundaryFaces.Upload(window, codes, 1, "the boundary faces", error))
  {
    return false;
  }
  this->TopologyBytes += this->Neighbors.GetBytes() + this->BoundaryFaces.GetBytes();
  this->HaveNeighbors = true;
  this->BoundaryFaceCount = static_cast<long long>(faces.size());
  return true;
}

void tvOpenGLMeshBuffers::Bind(vtkShaderProgram* program)
{
  this->Points.Bind(program, "tvPoints");
  this->Tets.Bind(program, "tvTets");
  // A sampler that is not uploaded still points at a texture of its own type: two samplers
  // of different types on one unit make the draw fail (GL_INVALID_OPERATION).
  if (this->HaveNeighbors)
  {
    this->Neighbors.Bind(program, "tvNeighbors");
  }
  else
  {
    program->SetUniformi("tvNeighbors", this->Tets.GetTexture()->GetTextureUnit());
  }
  if (this->CellScalars)
  {
    this->CellScalarTexels.Bind(program, "tvCellScalars");
  }
  else
  {
    program->SetUniformi("tvCellScalars", this->Points.GetTexture()->GetTextureUnit());
  }
  program->SetUniformi("tvUseCellScalars", this->CellScalars ? 1 : 0);
  this->BindsBoundaryFaces = this->HaveNeighbors && program->IsUniformUsed("tvBoundaryFaces");
  if (this->BindsBoundaryFaces)
  {
    this->BoundaryFaces.Bind(program, "tvBoundaryFaces");
  }
}

void tvOpenGLMeshBuffers::Unbind()
{
  this->Points.Unbind();
  this->Tets.Unbind();
  if (this->HaveNeighbors)
  {
    this->Neighbors.Unbind();
  }
  if (this->CellScalars)
  {
    this->CellScalarTexels.Unbind();
  }
  if (this->BindsBoundaryFaces)
  {
    this->BoundaryFaces.Unbind();
    this->BindsBoundaryFaces = false;
  }
}

void tvOpenGLMeshBuffers::ReleaseGraphicsResources(vtkWindow* window)
{
  for (auto* b :
    { &this->Points, &this->Tets, &this->Neighbors, &this->CellScalarTexels, &this->BoundaryFaces })
  {
    b->ReleaseGraphicsResources(window);
  }
  this->LastMesh = nullptr;
  this->HaveNeighbors = false;
  this->BoundaryFaceCount = 0;
  this->Bytes = 0;
}
