// TetraVolume ray casting: what the entry, peel and walk passes share (needs tvMesh.glsl).
// A pixel's ray runs from its point on the near clipping plane (t = 0) to its point on the far
// clipping plane (t = 1), in the mesh's shifted frame: P(t) = tvRayOrigin + t * tvRayDir.
// Both points are affine in the pixel's NDC, so the CPU passes the near and far planes as an
// origin and two axis vectors each (computed in double from the camera).
uniform vec3 tvNearO;
uniform vec3 tvNearDx;
uniform vec3 tvNearDy;
uniform vec3 tvFarO;
uniform vec3 tvFarDx;
uniform vec3 tvFarDy;
uniform vec2 tvTargetSize;

vec3 tvRayOrigin;
vec3 tvRayDir;

void tvSetupRay(vec2 fragCoord)
{
  vec2 ndc = fragCoord / tvTargetSize * 2.0 - 1.0;
  tvRayOrigin = tvNearO + ndc.x * tvNearDx + ndc.y * tvNearDy;
  vec3 farPoint = tvFarO + ndc.x * tvFarDx + ndc.y * tvFarDy;
  tvRayDir = farPoint - tvRayOrigin;
}

// The plane of face f of a tet, computed the same way in both tets that share the face (so
// that both find the same crossing t, bit for bit): its three vertices are taken in
// increasing point id, n = (B - A) x (C - A), and the sign that makes n point out of this
// tet is returned separately. The barycentric weights of a point on the face are computed
// from the same sorted vertices, so the scalar at a crossing is also the same on both sides.
struct tvFace
{
  vec3 A, B, C;     // sorted by point id
  float sA, sB, sC; // their scalars
  vec3 n;           // (B - A) x (C - A), not normalized
  float outward;    // +1 when n points out of the tet, -1 otherwise
};

tvFace tvMakeFace(ivec4 ids, vec4 p[4], int f)
{
  ivec3 l = tvFaceVertex[f];
  int i0 = l.x, i1 = l.y, i2 = l.z;
  float sgn = 1.0;
  int tmp;
  if (ids[i0] > ids[i1]) { tmp = i0; i0 = i1; i1 = tmp; sgn = -sgn; }
  if (ids[i1] > ids[i2]) { tmp = i1; i1 = i2; i2 = tmp; sgn = -sgn; }
  if (ids[i0] > ids[i1]) { tmp = i0; i0 = i1; i1 = tmp; sgn = -sgn; }
  tvFace F;
  F.A = p[i0].xyz;
  F.B = p[i1].xyz;
  F.C = p[i2].xyz;
  F.sA = p[i0].w;
  F.sB = p[i1].w;
  F.sC = p[i2].w;
  F.n = cross(F.B - F.A, F.C - F.A);
  F.outward = sgn;
  return F;
}

// Outward rate dn = n_out . dir (> 0: the ray leaves the tet through the face) and the ray
// parameter of the crossing (meaningless when dn == 0).
float tvFaceCrossing(tvFace F, out float dn)
{
  float d = dot(F.n, tvRayDir);
  dn = F.outward * d;
  return dot(F.n, F.A - tvRayOrigin) / d;
}

// The scalar at point X of the face's plane (barycentric on the sorted vertices, clamped).
float tvFaceScalar(tvFace F, vec3 X)
{
  float nn = dot(F.n, F.n);
  if (!(nn > 0.0))
  {
    return (F.sA + F.sB + F.sC) / 3.0;
  }
  float wA = clamp(dot(cross(F.B - X, F.C - X), F.n) / nn, 0.0, 1.0);
  float wB = clamp(dot(cross(F.C - X, F.A - X), F.n) / nn, 0.0, 1.0);
  float wC = clamp(1.0 - wA - wB, 0.0, 1.0);
  float w = wA + wB + wC;
  return (wA * F.sA + wB * F.sB + wC * F.sC) / w;
}

// The 4 corners of a tet: xyz and the point scalar (or the cell scalar when cell scalars).
void tvLoadTet(int tet, out ivec4 ids, out vec4 p[4])
{
  ids = tvTetPoints(tet);
  float cs = tvUseCellScalars != 0 ? texelFetch(tvCellScalars, tet).r : 0.0;
  for (int k = 0; k < 4; ++k)
  {
    p[k] = tvPoint(ids[k]);
    if (tvUseCellScalars != 0)
    {
      p[k].w = cs;
    }
  }
}
