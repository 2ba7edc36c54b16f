// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvGPULayout.h
 * @brief  the GPU layout of the mesh, declared once (mirrored in shaders/tvMesh.glsl)
 */
#ifndef tvGPULayout_h
#define tvGPULayout_h

#include <cstdint>

namespace tv
{
/// One texel of tvPoints (RGBA32F): position relative to the mesh centre, point scalar.
struct GPUPoint
{
  float X, Y, Z, Scalar;
};
static_assert(sizeof(GPUPoint) == 16, "tvPoints texel is RGBA32F");

/// One texel of tvTets (RGBA32I): the 4 point ids of a tet.
struct GPUTet
{
  int32_t V[4];
};
static_assert(sizeof(GPUTet) == 16, "tvTets texel is RGBA32I");

/// One texel of tvNeighbors (RGBA32I): the tet across face f, -1 on the boundary.
struct GPUNeighbors
{
  int32_t N[4];
};
static_assert(sizeof(GPUNeighbors) == 16, "tvNeighbors texel is RGBA32I");

/// One texel of tvNormals (RGBA32F, only with Shade on, tvOpenGLShading): the scalar
/// gradient of a tet (flat normals) or of a point (smooth: the volume-weighted average of
/// its tets', tv::shade::VertexGradients), in the mesh's frame; W unused.
struct GPUNormal
{
  float X, Y, Z, W;
};
static_assert(sizeof(GPUNormal) == 16, "tvNormals texel is RGBA32F");
}

#endif
