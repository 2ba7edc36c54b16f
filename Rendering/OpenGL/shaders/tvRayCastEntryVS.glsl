//VTK::System::Dec
// TetraVolume ray casting: boundary faces drawn without vertex buffers. Triangle i is the
// boundary face tvBoundaryFaces[i] = tet * 4 + face; its corners come from the mesh buffers.
//TV::Mesh
uniform isamplerBuffer tvBoundaryFaces;
uniform mat4 tvWorldToClip; // shifted mesh frame -> clip coordinates
flat out int vFaceCode;

void main()
{
  int faceIndex = gl_VertexID / 3;
  int corner = gl_VertexID - 3 * faceIndex;
  int code = texelFetch(tvBoundaryFaces, faceIndex).r;
  int tet = code / 4;
  int f = code - 4 * tet;
  ivec4 ids = tvTetPoints(tet);
  int local = tvFaceVertex[f][corner];
  vec3 x = tvPoint(ids[local]).xyz;
  vFaceCode = code;
  gl_Position = tvWorldToClip * vec4(x, 1.0);
}
