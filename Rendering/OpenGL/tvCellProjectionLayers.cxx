// SPDX-License-Identifier: BSD-3-Clause
#include "tvCellProjectionLayers.h"

#include "tvShaderDefines.h"

#include "tvCellProjectionLayersFS.h"
#include "tvFragmentListFS.h"
#include "tvScreenTriangleVS.h"

#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkShaderProgram.h"
#include "vtk_glew.h"

#include <algorithm>
#include <array>
#include <limits>
#include <sstream>
#include <vector>

namespace
{
// The list shaders' GLSL: 4.30 (shader storage blocks with bindings, atomics on them).
std::string WithListVersion(std::string s, const std::string& defines)
{
  vtkShaderProgram::Substitute(s, "//TV::FragmentList", tvFragmentListFS, false);
  vtkShaderProgram::Substitute(s, "//VTK::System::Dec", "#version 430 core\n" + defines, false);
  return s;
}

size_t GLMaxBlockBytes()
{
  GLint64 v = 0;
  glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &v);
  return v > 0 ? static_cast<size_t>(v) : 0;
}
}

tvCellProjectionLayers::tvCellProjectionLayers() = default;
tvCellProjectionLayers::~tvCellProjectionLayers() = default;

bool tvCellProjectionLayers::IsSupported(vtkOpenGLRenderWindow* window, std::string& why)
{
  if (!window)
  {
    why = "not an OpenGL render window";
    return false;
  }
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major < 4 || (major == 4 && minor < 3))
  {
    std::ostringstream s;
    s << "OpenGL " << major << "." << minor
      << " lacks shader storage buffers (4.3), which the per-pixel layers need";
    why = s.str();
    return false;
  }
  GLint frag = 0;
  glGetIntegerv(GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS, &frag);
  if (frag < 3)
  {
    why = "the fragment stage has fewer than 3 shader storage blocks";
    return false;
  }
  return true;
}

std::string tvCellProjectionLayers::ListSource(const std::string& composedFS)
{
  return WithListVersion(composedFS, "#define TV_FRAGMENT_LIST\n");
}

size_t tvCellProjectionLayers::GetBytes() const
{
  return this->Capacity * FragmentBytes + this->HeadsPixels * 4 + (this->StatsBuffer ? 16 : 0);
}

bool tvCellProjectionLayers::EnsureBuffers(const int size[2], size_t capacity, std::string& error)
{
  const size_t pixels = static_cast<size_t>(size[0]) * static_cast<size_t>(size[1]);
  auto allocate = [](unsigned int& name, size_t bytes)
  {
    if (!name)
    {
      glGenBuffers(1, &name);
    }
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, name);
    glBufferData(
      GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(bytes), nullptr, GL_DYNAMIC_COPY);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  };
  while (glGetError() != GL_NO_ERROR)
  {
  }
  if (pixels != this->HeadsPixels || !this->Heads)
  {
    allocate(this->Heads, pixels * 4);
    this->HeadsPixels = pixels;
  }
  if (capacity != this->Capacity || !this->Pool)
  {
    allocate(this->Pool, std::max<size_t>(capacity, 1) * FragmentBytes);
    this->Capacity = capacity;
  }
  if (!this->StatsBuffer)
  {
    allocate(this->StatsBuffer, 16);
  }
  if (glGetError() != GL_NO_ERROR)
  {
    std::ostringstream s;
    s << "allocating the fragment pool of " << capacity << " fragments ("
      << (capacity * FragmentBytes >> 20) << " MiB) failed";
    error = s.str();
    this->Capacity = 0;
    return false;
  }
  return true;
}

void tvCellProjectionLayers::BeginBand(const int band[4])
{
  std::copy(band, band + 4, this->Band);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, this->Heads);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, this->Pool);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, this->StatsBuffer);
  const GLuint end = 0xffffffffu;
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Heads);
  glClearBufferData(GL_SHADER_STORAGE_BUFFER, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &end);
  const GLuint zero[4] = { 0, 0, 0, 0 };
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->StatsBuffer);
  glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof(zero), zero);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
}

void tvCellProjectionLayers::ReadStats(uint32_t out[4]) const
{
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->StatsBuffer);
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, 16, out);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
}

void tvCellProjectionLayers::SetListUniforms(vtkShaderProgram* program) const
{
  program->SetUniformi("tvPoolCapacity",
    static_cast<int>(std::min<size_t>(this->Capacity, std::numeric_limits<int>::max())));
  const int bx[2] = { this->Band[0], this->Band[1] }, by[2] = { this->Band[2], this->Band[3] };
  program->SetUniform2i("tvBandX", bx);
  program->SetUniform2i("tvBandY", by);
  program->SetUniformi("tvListWidth", this->Width);
}

bool tvCellProjectionLayers::Resolve(
  vtkOpenGLRenderWindow* window, const int size[2], std::string& error)
{
  if (this->ResolveBound != this->ResolveProgramBound)
  {
    this->ResolveFS = WithListVersion(tv::WithShaderDefines(tvCellProjectionLayersFS),
      "#define TV_MAX_FRAGMENTS " + std::to_string(this->ResolveBound) + "\n");
    this->ResolveProgramBound = this->ResolveBound;
  }
  vtkShaderProgram* program =
    window->GetShaderCache()->ReadyShaderProgram(tvScreenTriangleVS, this->ResolveFS.c_str(), "");
  if (!program)
  {
    error = "the overlapping layers' resolve shader program does not compile or link";
    return false;
  }
  vtkOpenGLState* state = window->GetState();
  // Three times the target (tvScreenTriangleVS), within the GL's bound.
  GLint most[2] = { 0, 0 };
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, most);
  state->vtkglViewport(0, 0, std::min(3 * size[0], std::max<int>(most[0], size[0])),
    std::min(3 * size[1], std::max<int>(most[1], size[1])));
  state->vtkglDisable(GL_BLEND);
  this->SetListUniforms(program);
  this->VAO->Bind();
  glDrawArrays(GL_TRIANGLES, 0, 3);
  this->VAO->Release();
  return true;
}

bool tvCellProjectionLayers::DrawBand(vtkOpenGLRenderWindow* window, const int size[2],
  const int band[4], const std::function<bool()>& project, bool& split, std::string& error)
{
  vtkOpenGLState* state = window->GetState();
  split = false;
  size_t most = this->MaxBytes / FragmentBytes;
  if (const size_t block = GLMaxBlockBytes())
  {
    most = std::min(most, block / FragmentBytes);
  }
  for (;;)
  {
    this->BeginBand(band);
    state->vtkglEnable(GL_SCISSOR_TEST);
    state->vtkglScissor(band[0], band[2], band[1] - band[0], band[3] - band[2]);
    if (!project())
    {
      return false;
    }
    uint32_t stats[4];
    this->ReadStats(stats);
    const size_t count = stats[0];
    if (count <= this->Capacity)
    {
      this->Last.Fragments += count;
      break;
    }
    if (this->Capacity < most)
    {
      // Grow to what the band counted (and a quarter more) and draw it again.
      if (!this->EnsureBuffers(size, std::min(most, count + count / 4 + 1024), error))
      {
        return false;
      }
      ++this->Last.Grown;
      continue;
    }
    if (band[3] - band[2] > 1)
    {
      split = true; // the caller draws the band's two halves
      return true;
    }
    std::ostringstream s;
    s << "one row of the image has " << count << " fragments, more than the pool's "
      << this->Capacity << " (" << this->Capacity * FragmentBytes
      << " bytes: the mapper's FragmentPoolMaxBytes, or the GL's shader storage block size); "
      << "unsupported";
    error = s.str();
    return false;
  }
  // Resolve, again with a larger bound while a pixel held more than it.
  for (;;)
  {
    if (!this->Resolve(window, size, error))
    {
      return false;
    }
    uint32_t stats[4];
    this->ReadStats(stats);
    this->Last.MaxDepth = std::max(this->Last.MaxDepth, stats[1]);
    if (static_cast<int>(stats[1]) <= this->ResolveBound)
    {
      this->Last.Orphans += stats[2];
      return true;
    }
    if (static_cast<int>(stats[1]) > MaxFragmentsPerPixel)
    {
      std::ostringstream s;
      s << "a pixel has " << stats[1] << " fragments, more than the " << MaxFragmentsPerPixel
        << " the resolve pass holds; unsupported";
      error = s.str();
      return false;
    }
    while (this->ResolveBound < static_cast<int>(stats[1]))
    {
      this->ResolveBound *= 2;
    }
    const GLuint zero[3] = { 0, 0, 0 };
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->StatsBuffer);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 4, sizeof(zero), zero);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  }
}

bool tvCellProjectionLayers::Draw(vtkOpenGLRenderWindow* window, const int size[2],
  const std::function<bool()>& project, std::string& error)
{
  this->Last = Stats();
  this->Width = size[0];
  const size_t pixels = static_cast<size_t>(size[0]) * static_cast<size_t>(size[1]);
  const size_t first = this->InitialCapacity ? this->InitialCapacity : 8 * pixels;
  size_t most = this->MaxBytes / FragmentBytes;
  if (const size_t block = GLMaxBlockBytes())
  {
    most = std::min(most, block / FragmentBytes);
  }
  // Keep a pool grown by earlier frames, within the bound.
  const size_t capacity = std::min(most, std::max(first, this->Capacity));
  if (!this->EnsureBuffers(size, std::max<size_t>(capacity, 1), error))
  {
    return false;
  }
  std::vector<std::array<int, 4>> bands{ { 0, size[0], 0, size[1] } };
  bool ok = true;
  while (ok && !bands.empty())
  {
    const std::array<int, 4> b = bands.back();
    bands.pop_back();
    bool split = false;
    ok = this->DrawBand(window, size, b.data(), project, split, error);
    if (ok && split)
    {
      const int mid = (b[2] + b[3]) / 2;
      bands.push_back({ b[0], b[1], mid, b[3] });
      bands.push_back({ b[0], b[1], b[2], mid });
    }
    else if (ok)
    {
      ++this->Last.Bands;
    }
  }
  window->GetState()->vtkglDisable(GL_SCISSOR_TEST);
  for (GLuint i = 0; i < 3; ++i)
  {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, 0);
  }
  this->Last.Capacity = this->Capacity;
  this->Last.ResolveBound = this->ResolveBound;
  return ok;
}

void tvCellProjectionLayers::ReleaseGraphicsResources(vtkWindow* window)
{
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(window);
  this->VAO->ReleaseGraphicsResources();
  if (win && (this->Heads || this->Pool || this->StatsBuffer))
  {
    win->MakeCurrent();
    const GLuint names[3] = { this->Heads, this->Pool, this->StatsBuffer };
    glDeleteBuffers(3, names);
  }
  this->Heads = this->Pool = this->StatsBuffer = 0;
  this->HeadsPixels = this->Capacity = 0;
}
