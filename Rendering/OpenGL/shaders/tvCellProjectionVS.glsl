//VTK::System::Dec
// TetraVolume cell projection (Weiler, Kraus, Merz, Ertl 2003, "Hardware-based
// view-independent cell projection"), vertex stage. No vertex attributes: gl_VertexID gives
// (order slot, face, corner); the tet comes from the visibility order (tvOrder), its points
// from the mesh buffers. Every vertex of a tet computes the same per-tet data (flat):
// the four barycentric planes lambda_i(p) = dot(n_i, p) + d_i in eye space (1 at vertex i,
// 0 on face i) and the four vertex scalars, so the fragment stage finds where its ray enters
// and leaves the tet. The mapper culls front faces: each pixel of a tet's projection gets
// one fragment, on the exit face.
//TV::Mesh
uniform isamplerBuffer tvOrder;
uniform mat4 tvMCVC; // shifted model coordinates -> eye
uniform mat4 tvVCDC; // eye -> clip
uniform int tvCategorical;         // 1: per-cell colour and attenuation (categorical data)
uniform samplerBuffer tvCellColors; // RGBA32F per tet: colour, attenuation
flat out vec4 vPlane0;
flat out vec4 vPlane1;
flat out vec4 vPlane2;
flat out vec4 vPlane3;
flat out vec4 vScalars;
flat out vec4 vCellColor;
flat out int vTet; // the tet (the fragment list of overlapping meshes; its normals when shaded)
out vec3 vEye; // eye-space position on the face: the fragment's exit point

vec4 tvBarycentricPlane(vec3 a, vec3 b, vec3 c, vec3 opposite)
{
  vec3 n = cross(b - a, c - a);
  float d = -dot(n, a);
  float at = dot(n, opposite) + d; // nonzero for a non-degenerate tet
  float inv = at != 0.0 ? 1.0 / at : 0.0;
  return vec4(n * inv, d * inv);
}

// The same expression for every vertex, so that a point shared by two faces lands on the
// same clip position in both (watertight rasterization).
vec4 tvClipPosition(vec3 q)
{
  vEye = (tvMCVC * vec4(q, 1.0)).xyz;
  return tvVCDC * vec4(vEye, 1.0);
}

void main()
{
  int slot = gl_VertexID / 12;
  int r = gl_VertexID - 12 * slot;
  int face = r / 3;
  int corner = r - 3 * face;
  int tet = texelFetch(tvOrder, slot).r;
  ivec4 ids = tvTetPoints(tet);
  int v = tvFaceVertex[face][corner];
  if (corner != 2)
  {
    // Not the provoking vertex (the last one of the triangle): its flat outputs are unused,
    // so only its position is computed.
    gl_Position = tvClipPosition(tvPoint(ids[v]).xyz);
    vPlane0 = vPlane1 = vPlane2 = vPlane3 = vScalars = vCellColor = vec4(0.0);
    vTet = 0;
    return;
  }
  vec4 q0 = tvPoint(ids.x);
  vec4 q1 = tvPoint(ids.y);
  vec4 q2 = tvPoint(ids.z);
  vec4 q3 = tvPoint(ids.w);
  vec3 p[4];
  p[0] = (tvMCVC * vec4(q0.xyz, 1.0)).xyz;
  p[1] = (tvMCVC * vec4(q1.xyz, 1.0)).xyz;
  p[2] = (tvMCVC * vec4(q2.xyz, 1.0)).xyz;
  p[3] = (tvMCVC * vec4(q3.xyz, 1.0)).xyz;
  vPlane0 = tvBarycentricPlane(p[1], p[2], p[3], p[0]);
  vPlane1 = tvBarycentricPlane(p[0], p[3], p[2], p[1]);
  vPlane2 = tvBarycentricPlane(p[0], p[1], p[3], p[2]);
  vPlane3 = tvBarycentricPlane(p[0], p[2], p[1], p[3]);
  vScalars = tvUseCellScalars != 0 ? vec4(texelFetch(tvCellScalars, tet).r)
                                   : vec4(q0.w, q1.w, q2.w, q3.w);
  vCellColor = tvCategorical != 0 ? texelFetch(tvCellColors, tet) : vec4(0.0);
  vTet = tet;
  gl_Position = tvClipPosition(tvPoint(ids[v]).xyz);
}
