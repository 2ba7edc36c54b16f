// SPDX-License-Identifier: BSD-3-Clause
#include "tvOpenGLMeshBuffers.h"

#include "tvGPULayout.h"
#include "vtkTetraMesh.h"

#include "vtkOpenGLBufferObject.h"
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

bool tvOpenGLMeshBuffers::Update(vtkOpenGLRenderWindow* window, vtkTetraMesh* mesh,
  bool withNeighbors, std::string& error)
{
  if (!mesh || mesh->GetNumberOfTets() == 0)
  {
    error = "no mesh to upload";
    return false;
  }
  if (mesh == this->LastMesh && mesh->GetBuildTime() == this->LastMeshTime &&
    (this->HaveNeighbors || !withNeighbors) && this->TetTexture->GetHandle() != 0)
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
  for (auto* t : { this->PointTexture.Get(), this->TetTexture.Get(), this->NeighborTexture.Get(),
         this->CellScalarTexture.Get() })
  {
    t->SetContext(window);
  }
  bool ok = this->PointBuffer->Upload(reinterpret_cast<const float*>(points.data()), 4 * np,
              vtkOpenGLBufferObject::TextureBuffer) &&
    this->PointTexture->CreateTextureBuffer(np, 4, VTK_FLOAT, this->PointBuffer);
  // The tets and neighbours change with the topology only: a new scalar field or time step
  // on the same cells re-uploads the points (which carry the point scalars) and nothing else.
  const bool topology = mesh != this->LastMesh ||
    mesh->GetTopologyTime() != this->LastTopologyTime || this->TetTexture->GetHandle() == 0 ||
    (withNeighbors && !this->HaveNeighbors);
  if (ok && topology)
  {
    // Integer buffer textures: VTK cannot deduce an integer internal format by itself.
    for (auto* t : { this->TetTexture.Get(), this->NeighborTexture.Get() })
    {
      t->SetInternalFormat(GL_RGBA32I);
      t->SetFormat(GL_RGBA_INTEGER);
      t->SetDataType(GL_INT);
    }
    ok = this->TetBuffer->Upload(mesh->GetTets(), 4 * nt, vtkOpenGLBufferObject::TextureBuffer) &&
      this->TetTexture->CreateTextureBuffer(nt, 4, VTK_INT, this->TetBuffer);
    this->TopologyBytes = nt * 16;
    this->HaveNeighbors = false;
    if (ok && withNeighbors)
    {
      ok = this->NeighborBuffer->Upload(
             mesh->GetNeighbors(), 4 * nt, vtkOpenGLBufferObject::TextureBuffer) &&
        this->NeighborTexture->CreateTextureBuffer(nt, 4, VTK_INT, this->NeighborBuffer);
      this->TopologyBytes += nt * 16;
      this->HaveNeighbors = ok;
    }
  }
  this->Bytes = np * 16 + this->TopologyBytes;
  if (ok && this->CellScalars)
  {
    std::vector<float> cs(s, s + nt);
    ok = this->CellScalarBuffer->Upload(cs, vtkOpenGLBufferObject::TextureBuffer) &&
      this->CellScalarTexture->CreateTextureBuffer(nt, 1, VTK_FLOAT, this->CellScalarBuffer);
    this->Bytes += nt * 4;
  }
  if (!ok)
  {
    error = "uploading the mesh buffers failed";
    this->LastMesh = nullptr;
    return false;
  }
  this->LastMesh = mesh;
  this->LastMeshTime = mesh->GetBuildTime();
  this->LastTopologyTime = mesh->GetTopologyTime();
  return true;
}

void tvOpenGLMeshBuffers::Bind(vtkShaderProgram* program)
{
  this->PointTexture->Activate();
  this->TetTexture->Activate();
  program->SetUniformi("tvPoints", this->PointTexture->GetTextureUnit());
  program->SetUniformi("tvTets", this->TetTexture->GetTextureUnit());
  // A sampler that is not uploaded still points at a texture of its own type: two samplers
  // of different types on one unit make the draw fail (GL_INVALID_OPERATION).
  if (this->HaveNeighbors)
  {
    this->NeighborTexture->Activate();
    program->SetUniformi("tvNeighbors", this->NeighborTexture->GetTextureUnit());
  }
  else
  {
    program->SetUniformi("tvNeighbors", this->TetTexture->GetTextureUnit());
  }
  if (this->CellScalars)
  {
    this->CellScalarTexture->Activate();
    program->SetUniformi("tvCellScalars", this->CellScalarTexture->GetTextureUnit());
  }
  else
  {
    program->SetUniformi("tvCellScalars", this->PointTexture->GetTextureUnit());
  }
  program->SetUniformi("tvUseCellScalars", this->CellScalars ? 1 : 0);
}

void tvOpenGLMeshBuffers::Unbind()
{
  this->PointTexture->Deactivate();
  this->TetTexture->Deactivate();
  if (this->HaveNeighbors)
  {
    this->NeighborTexture->Deactivate();
  }
  if (this->CellScalars)
  {
    this->CellScalarTexture->Deactivate();
  }
}

void tvOpenGLMeshBuffers::ReleaseGraphicsResources(vtkWindow* window)
{
  for (auto* t : { this->PointTexture.Get(), this->TetTexture.Get(), this->NeighborTexture.Get(),
         this->CellScalarTexture.Get() })
  {
    t->ReleaseGraphicsResources(window);
  }
  for (auto* b : { this->PointBuffer.Get(), this->TetBuffer.Get(), this->NeighborBuffer.Get(),
         this->CellScalarBuffer.Get() })
  {
    b->ReleaseGraphicsResources();
  }
  this->LastMesh = nullptr;
  this->HaveNeighbors = false;
  this->Bytes = 0;
}
