// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvOpenGLBufferTexture.h
 * @brief  one buffer texture (a vtkOpenGLBufferObject seen through a vtkTextureObject), the
 *         upload every GPU table of the mappers goes through
 *
 * The mesh (tvOpenGLMeshBuffers), the transfer function's nodes (tvOpenGLTransferFunction),
 * the visibility order and categorical colours of cell projection, the ray caster's boundary
 * faces' BVH and visibility flags: each is an array of texels of 1 to 4 components, read in
 * GLSL by texelFetch on a samplerBuffer (float), isamplerBuffer (int32) or, for unsigned
 * bytes, a normalized samplerBuffer (GL_R8: the shader reads 0 or 1/255). VTK deduces float
 * internal formats by itself but not integer ones; Upload sets both explicitly. The buffer's
 * data is replaced on every Upload; the texture is re-made only when its texel count, type
 * or context changed.
 */
#ifndef tvOpenGLBufferTexture_h
#define tvOpenGLBufferTexture_h

#include "vtkNew.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

class vtkOpenGLBufferObject;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTextureObject;
class vtkWindow;

class tvOpenGLBufferTexture
{
public:
  tvOpenGLBufferTexture();
  ~tvOpenGLBufferTexture();

  ///@{
  /**
   * Upload `texels` texels of `components` (1 to 4) values each. False with `error` ("uploading
   * <what> failed") on a GL failure; `what` names the table in that message.
   */
  bool Upload(vtkOpenGLRenderWindow* window, const float* data, size_t texels, int components,
    const char* what, std::string& error);
  bool Upload(vtkOpenGLRenderWindow* window, const int32_t* data, size_t texels, int components,
    const char* what, std::string& error);
  bool Upload(vtkOpenGLRenderWindow* window, const unsigned char* data, size_t texels,
    const char* what, std::string& error); // one normalized byte per texel
  template <typename T>
  bool Upload(vtkOpenGLRenderWindow* window, const std::vector<T>& data, int components,
    const char* what, std::string& error)
  {
    return this->Upload(window, data.data(), data.size() / components, components, what, error);
  }
  ///@}

  /// Activate the texture and point the program's sampler `name` at its unit.
  void Bind(vtkShaderProgram* program, const char* name);
  void Unbind();

  /// Whether a texture exists (an upload succeeded since the last release).
  bool IsReady();
  /// Bytes of the last upload.
  size_t GetBytes() const { return this->Bytes; }
  /// The texture, for code that activates it itself.
  vtkTextureObject* GetTexture() { return this->Texture; }

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  tvOpenGLBufferTexture(const tvOpenGLBufferTexture&) = delete;
  void operator=(const tvOpenGLBufferTexture&) = delete;

  bool Finish(vtkOpenGLRenderWindow* window, const void* data, size_t texels, int components,
    int vtkType, size_t valueBytes, const char* what, std::string& error);

  vtkNew<vtkOpenGLBufferObject> Buffer;
  vtkNew<vtkTextureObject> Texture;
  size_t Texels = 0;
  int Components = 0;
  int Type = 0;
  size_t Bytes = 0;
};

#endif
