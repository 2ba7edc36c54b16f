// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvCameraFrame.h
 * @brief  the camera of one frame in the mesh's own frame, for every mapper
 *
 * The mesh's frame: its points as a mapper stores them, minus `shift` (the GPU mappers keep
 * float coordinates relative to the mesh's centre, tvOpenGLMeshBuffers::GetShift; the CPU
 * ray caster uses none), placed in the world by the volume's matrix. From the renderer's
 * active camera at the renderer's tiled aspect ratio (as vtkOpenGLCamera draws the opaque
 * geometry), in row-major doubles:
 * - MeshToWorld = model * translate(shift), MeshToView = view * MeshToWorld;
 * - ViewToClip, the projection, and ClipToView, its inverse;
 * - MeshToClip = (projection * view) * MeshToWorld, and ClipToMesh, its inverse;
 * - the rays: the pixel at NDC (x, y) looks from Near(x, y) = NearO + x NearDx + y NearDy
 *   on the near plane to Far(x, y) on the far plane, in the mesh's frame;
 * - ViewDirection, the eye-space direction of the centre ray (of every ray in a parallel
 *   projection), and the camera's clipping range.
 * Cell projection draws with MeshToView and ViewToClip, the GPU ray caster casts the rays
 * and compares with the scene's depth through MeshToClip, the CPU ray caster unprojects with
 * ClipToMesh.
 */
#ifndef tvCameraFrame_h
#define tvCameraFrame_h

class vtkMatrix4x4;
class vtkRenderer;

struct tvCameraFrame
{
  double MeshToWorld[16];
  double MeshToView[16];
  double ViewToClip[16];
  double ClipToView[16];
  double MeshToClip[16];
  double ClipToMesh[16];
  double NearO[3], NearDx[3], NearDy[3];
  double FarO[3], FarDx[3], FarDy[3];
  double ViewDirection[3];
  double ClipRange[2];
  bool Parallel = false;

  /**
   * The frame of `ren`'s active camera for a mesh stored minus `shift` and placed by `model`
   * (nullptr: the identity). False when the renderer has no camera.
   */
  bool Compute(vtkRenderer* ren, vtkMatrix4x4* model, const double shift[3]);

  /// A row-major double matrix as the column-major floats of a GLSL mat4 uniform.
  static void ToGLSL(const double m[16], float out[16]);
  /// A vector as floats (a vec3 uniform).
  static void ToGLSL3(const double v[3], float out[3]);
};

#endif
