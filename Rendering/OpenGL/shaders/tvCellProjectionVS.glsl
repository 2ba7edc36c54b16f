//VTK::System::Dec
// TetraVolume cell projection (Weiler, Kraus, Merz, Ertl 2003, "Hardware-based
// view-independent cell projection"), vertex stage. No vertex attributes: gl_VertexID gives
// (order slot, face, corner); the tet comes from the visibility order (tvOrder), its points
// from the mesh buffers. Every vertex of a tet computes the same per-tet data (flat):
// the four barycentric planes lambda_i(p) = dot(n_i, p - p_0) + d_i in eye space (1 at
// vertex i, 0 on face i), relative to the tet's vertex 0 (vBase) so that the fragment stage
// evaluates them without the cancellation of terms as large as the tet's distance from the
// eye times 1 / its height, and the four vertex scalars, so the fragment stage finds where
// its ray enters and leaves the tet. The faces rays clearly enter through are not drawn (tvClearlyFront)
// and the fragment stage keeps the fragment of the face its ray leaves through (vFace), so
// that each pixel of a tet's projection gets one fragment, on the exit face.
// Each face is drawn dilated by tvDilation pixels (Hasselgren, Akenine-Moller, Ohlsson 2005,
// "Conservative rasterization", GPU Gems 2 ch. 42): the rasterizer snaps vertices to its
// subpixel grid, which can move a pixel centre within a subpixel step of an edge out of the
// face; the fragment stage then decides, from the four planes, whether the ray meets the tet.
//TV::Mesh
uniform isamplerBuffer tvOrder;
uniform mat4 tvMCVC; // shifted model coordinates -> eye
uniform mat4 tvVCDC; // eye -> clip
uniform int tvCategorical;         // 1: per-cell colour and attenuation (categorical data)
uniform samplerBuffer tvCellColors; // RGBA32F per tet: colour, attenuation
uniform vec2 tvViewportSize;
uniform int tvParallel;    // 1: parallel projection along tvRayDir
uniform vec3 tvRayDir;     // eye-space direction of projection (parallel)
uniform float tvDilation; // pixels each face's edges move out (0: none)
flat out vec4 vPlane0;
flat out vec4 vPlane1;
flat out vec4 vPlane2;
flat out vec4 vPlane3;
flat out vec3 vBase; // the tet's vertex 0 in eye space
flat out vec4 vScalars;
flat out vec4 vCellColor;
flat out int vFace; // the face drawn (face i lies in plane i)
flat out int vTet;  // the tet (the fragment list of overlapping meshes; its normals when shaded)

vec4 tvBarycentricPlane(vec3 a, vec3 b, vec3 c, vec3 opposite)
{
  vec3 n = cross(b - a, c - a);
  float d = -dot(n, a);
  float at = dot(n, opposite) + d; // nonzero for a non-degenerate tet
  float inv = at != 0.0 ? 1.0 / at : 0.0;
  return vec4(n * inv, d * inv);
}

// The same expression for every vertex, so that a point shared by two faces lands on the
// same clip position in both before the dilation.
vec4 tvClipPosition(vec3 q)
{
  return tvVCDC * (tvMCVC * vec4(q, 1.0));
}

// Whether every ray through face (a, b, c) (model coordinates; `opposite` the tet's fourth
// corner) enters the tet there, by a margin ten times the fragment stage's in-plane
// tolerance: such a face is never the exit face, so it is not drawn. The other faces are
// drawn whatever their winding (no face culling): the fragment stage alone decides which
// face a ray leaves through, also for a face seen nearly edge-on, whose winding on screen the
// rasterizer's snapping may flip. The same expression for the face's three corners.
bool tvClearlyFront(vec3 a, vec3 b, vec3 c, vec3 opposite)
{
  vec3 pa = (tvMCVC * vec4(a, 1.0)).xyz;
  vec3 pb = (tvMCVC * vec4(b, 1.0)).xyz;
  vec3 pc = (tvMCVC * vec4(c, 1.0)).xyz;
  vec3 n = cross(pb - pa, pc - pa);
  if (dot(n, (tvMCVC * vec4(opposite, 1.0)).xyz - pa) < 0.0)
  {
    n = -n; // towards the tet
  }
  float ln = length(n);
  if (!(ln > 0.0))
  {
    return false;
  }
  if (tvParallel != 0)
  {
    return dot(n, tvRayDir) > 1e-4 * ln;
  }
  float far = max(length(pa), max(length(pb), length(pc)));
  return dot(n, pa) > 1e-4 * ln * far; // the eye at the origin: rays along +p
}

// Clip position c of a face corner moved tvDilation pixels out of both its edges (to where
// the two moved edges meet, at most 64 tvDilation away at a sharp corner); `prev` and `next`
// are the face's other corners in drawing order, `s` its winding on screen (1: counter-
// clockwise), the same for its three corners. A face with a corner behind the eye is left
// as it is. The bound on the corner's move leaves the long edges of a needle-shaped
// face moved out by less near its tip, by tvDilation * 64 sin(angle / 2) there: with 8
// instead of 64, pixels of grid16 and bluntfin lost the segment of such an exit face.
vec4 tvDilated(vec4 c, vec4 prev, vec4 next, float s)
{
  if (tvDilation <= 0.0 || c.w <= 0.0 || prev.w <= 0.0 || next.w <= 0.0)
  {
    return c;
  }
  vec2 h = 0.5 * tvViewportSize;
  vec2 p = c.xy / c.w * h;
  vec2 e1 = p - prev.xy / prev.w * h;
  vec2 e2 = next.xy / next.w * h - p;
  float l1 = length(e1);
  float l2 = length(e2);
  if (!(l1 > 0.0 && l2 > 0.0))
  {
    return c;
  }
  vec2 n1 = s * vec2(e1.y, -e1.x) / l1; // outward normals
  vec2 n2 = s * vec2(e2.y, -e2.x) / l2;
  vec2 offset = tvDilation * (n1 + n2) / max(1.0 + dot(n1, n2), 2.0 / (64.0 * 64.0));
  return vec4(c.xy + offset / h * c.w, c.zw);
}

void main()
{
  int slot = gl_VertexID / 12;
  int r = gl_VertexID - 12 * slot;
  int face = r / 3;
  int corner = r - 3 * face;
  int tet = texelFetch(tvOrder, slot).r;
  ivec4 ids = tvTetPoints(tet);
  ivec3 fv = tvFaceVertex[face];
  vFace = face;
  if (tvClearlyFront(tvPoint(ids[fv[0]]).xyz, tvPoint(ids[fv[1]]).xyz, tvPoint(ids[fv[2]]).xyz,
        tvPoint(ids[face]).xyz))
  {
    // No ray leaves through this face: no fragments (a point, the same for its 3 corners).
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
    vPlane0 = vPlane1 = vPlane2 = vPlane3 = vScalars = vCellColor = vec4(0.0);
    vBase = vec3(0.0);
    vTet = 0;
    return;
  }
  vec4 f[3];
  f[0] = tvClipPosition(tvPoint(ids[fv[0]]).xyz);
  f[1] = tvClipPosition(tvPoint(ids[fv[1]]).xyz);
  f[2] = tvClipPosition(tvPoint(ids[fv[2]]).xyz);
  vec2 w0 = f[0].xy / f[0].w, w1 = f[1].xy / f[1].w, w2 = f[2].xy / f[2].w;
  vec2 u1 = w1 - w0, u2 = w2 - w0;
  float winding = u1.x * u2.y - u1.y * u2.x >= 0.0 ? 1.0 : -1.0;
  gl_Position = tvDilated(f[corner], f[(corner + 2) % 3], f[(corner + 1) % 3], winding);
  if (corner != 2)
  {
    // Not the provoking vertex (the last one of the triangle): its flat outputs are unused,
    // so only its position is computed.
    vPlane0 = vPlane1 = vPlane2 = vPlane3 = vScalars = vCellColor = vec4(0.0);
    vBase = vec3(0.0);
    vTet = 0;
    return;
  }
  vec4 q0 = tvPoint(ids.x);
  vec4 q1 = tvPoint(ids.y);
  vec4 q2 = tvPoint(ids.z);
  vec4 q3 = tvPoint(ids.w);
  // Eye-space corners relative to corner 0 (each corner transformed as every tet sharing it
  // does, so that neighbours agree on their shared faces).
  vBase = (tvMCVC * vec4(q0.xyz, 1.0)).xyz;
  vec3 p[4];
  p[0] = vec3(0.0);
  p[1] = (tvMCVC * vec4(q1.xyz, 1.0)).xyz - vBase;
  p[2] = (tvMCVC * vec4(q2.xyz, 1.0)).xyz - vBase;
  p[3] = (tvMCVC * vec4(q3.xyz, 1.0)).xyz - vBase;
  vPlane0 = tvBarycentricPlane(p[1], p[2], p[3], p[0]);
  vPlane1 = tvBarycentricPlane(p[0], p[3], p[2], p[1]);
  vPlane2 = tvBarycentricPlane(p[0], p[1], p[3], p[2]);
  vPlane3 = tvBarycentricPlane(p[0], p[2], p[1], p[3]);
  vScalars = tvUseCellScalars != 0 ? vec4(texelFetch(tvCellScalars, tet).r)
                                   : vec4(q0.w, q1.w, q2.w, q3.w);
  vCellColor = tvCategorical != 0 ? texelFetch(tvCellColors, tet) : vec4(0.0);
  vTet = tet;
}
