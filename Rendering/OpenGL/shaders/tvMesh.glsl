// TetraVolume: the GPU mesh (layout of Rendering/OpenGL/tvGPULayout.h), bound by tvOpenGLMeshBuffers.
uniform samplerBuffer tvPoints;     // xyz relative to the mesh centre, point scalar
uniform isamplerBuffer tvTets;      // 4 point ids
uniform isamplerBuffer tvNeighbors; // tet across face f (opposite vertex f), -1 boundary
uniform samplerBuffer tvCellScalars;
uniform int tvUseCellScalars;

// Face f is opposite vertex f; its vertices, wound counter-clockwise seen from outside
// (vtkTetraMesh::FaceVertex).
const ivec3 tvFaceVertex[4] = ivec3[4](ivec3(1, 2, 3), ivec3(0, 3, 2), ivec3(0, 1, 3), ivec3(0, 2, 1));

ivec4 tvTetPoints(int tet)
{
  return texelFetch(tvTets, tet);
}

vec4 tvPoint(int id)
{
  return texelFetch(tvPoints, id);
}
