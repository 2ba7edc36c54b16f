// TetraVolume ray casting: a ray's boundary entries found in the walk itself (needs tvMesh.glsl
// and tvRayCastCommon.glsl), through the BVH of the boundary faces (Rendering/Core/tvBoundaryBVH.h:
// the reference's tree, laid out as 2 RGBA32F texels per node and the face codes in leaf order).
// One screen pass walks every layer of a ray, whatever the number of layers.
//
// Which face a ray crosses is decided watertight: the side of the ray of each face edge is
// computed once per edge, from its two points in increasing id order, and a zero side counts
// as positive (a fixed perturbation of the ray off that edge), so a ray through an edge shared
// by two boundary faces crosses exactly one of them. The crossing t and front/back are those
// of the entry pass (tvFaceCrossing on the face's sorted plane), so the walk starts the same.
uniform samplerBuffer tvBVHNodes;   // 2 texels per node: min, first child; max, leaf
uniform isamplerBuffer tvBVHItems;  // face codes tet * 4 + face, in leaf order
uniform samplerBuffer tvBVHCorners; // 3 texels per item: the corners in point id order
const int tvBVHStack = 48;

// The side of the ray of the directed line P -> Q (P the point of lower id).
float tvEdgeSide(vec3 P, vec3 Q)
{
  return dot(cross(P - tvRayOrigin, Q - tvRayOrigin), tvRayDir);
}

bool tvRayCrossesFace(tvFace F)
{
  bool ab = tvEdgeSide(F.A, F.B) >= 0.0;
  bool bc = tvEdgeSide(F.B, F.C) >= 0.0;
  bool ac = tvEdgeSide(F.A, F.C) >= 0.0; // the cycle runs C -> A: the opposite side
  return ab == bc && bc == !ac;
}

// Entry parameter of the ray into the box of node n within [tlo, thi]; < 0 when missed.
float tvBoxEnter(int n, vec3 inv, float tlo, float thi)
{
  vec3 lo = texelFetch(tvBVHNodes, 2 * n).xyz;
  vec3 hi = texelFetch(tvBVHNodes, 2 * n + 1).xyz;
  vec3 a = (lo - tvRayOrigin) * inv;
  vec3 b = (hi - tvRayOrigin) * inv;
  vec3 mn = min(a, b), mx = max(a, b);
  float tn = max(tlo, max(mn.x, max(mn.y, mn.z)));
  float tf = min(thi, min(mx.x, min(mx.y, mx.z)));
  return tn <= tf ? max(tn, 0.0) : -1.0;
}

// Boundary face `item` of the tree's leaves (its corners, plane normal and orientation).
tvFace tvBVHFace(int item)
{
  vec4 c0 = texelFetch(tvBVHCorners, 3 * item);
  tvFace F;
  F.A = c0.xyz;
  F.B = texelFetch(tvBVHCorners, 3 * item + 1).xyz;
  F.C = texelFetch(tvBVHCorners, 3 * item + 2).xyz;
  F.n = cross(F.B - F.A, F.C - F.A);
  F.outward = c0.w;
  return F;
}

// The query a traversal of the tree answers, kept in globals (GLSL has no callbacks):
// tvQuery 0-2 are tvFindEntry's modes, tvQueryCollect is tvCollectEntries. tvQueryBound
// shrinks as answers are found (the best t, or the 4th t of a full list): boxes entered and
// faces crossed past it are skipped.
const int tvQueryCollect = 3;
int tvQuery;
float tvQueryKey;
int tvQueryTetKey;
bool tvQueryAdvanced;
float tvQueryMax;
float tvQueryBound;
float tvQueryEps;
// tvFindEntry's answer so far (its t is tvQueryBound).
int tvBestTet;
int tvBestFace;
bool tvBestBack;
bool tvBestFound;

// The next boundary entries of a ray, a few at a time: tvCollectEntries keeps the 4 first
// front faces after a key (t, tet) in (t, tet, face) order, and tvNextEntry answers the next
// layer's entry from them, querying the tree again only when they are used up. A ray with
// many layers thus walks the tree about once per 4 layers.
vec4 tvListT;      // their t, ascending (3e38 past the end)
ivec4 tvListCode;  // their face codes tet * 4 + face
int tvListSize;
bool tvListComplete; // the tree holds no more than the list (fewer than 4 found)

bool tvBefore(float ta, int ca, float tb, int cb)
{
  return ta < tb || (ta == tb && ca < cb);
}

void tvBeginQuery(int query, float tKey, int tetKey, float tMax)
{
  tvQuery = query;
  tvQueryKey = tKey;
  tvQueryTetKey = tetKey;
  tvQueryMax = tMax;
  tvQueryBound = tMax;
  tvQueryEps = 1e-6 * max(1.0, abs(tKey));
}

// tvFindEntry's test of boundary face `item`, crossed at t (dn: its normal along the ray).
void tvOfferEntry(int item, float t, float dn)
{
  bool back = dn > 0.0;
  if (dn == 0.0 || (tvQuery != 0 && (back || t < tvQueryKey - tvQueryEps)))
  {
    return;
  }
  int fc = texelFetch(tvBVHItems, item).r;
  int tet = fc / 4;
  int f = fc - 4 * tet;
  float tKey = tvQueryKey;
  bool ok = tvQuery == 0 ||
    (tvQuery == 1 && (t > tKey || (tvQueryAdvanced && t >= tKey - tvQueryEps))) ||
    (tvQuery == 2 && (t > tKey || (t == tKey && tet > tvQueryTetKey)));
  bool better = t < tvQueryBound ||
    (tvBestFound && t == tvQueryBound && (tet < tvBestTet || (tet == tvBestTet && f < tvBestFace)));
  if (!ok || !better)
  {
    return;
  }
  tvQueryBound = t;
  tvBestTet = tet;
  tvBestFace = f;
  tvBestBack = back;
  tvBestFound = true;
}

// tvCollectEntries' test of boundary face `item`, crossed at t: insert it in the list.
void tvOfferListEntry(int item, float t, float dn)
{
  if (!(dn < 0.0) || !(t < tvQueryMax) || !(t >= tvQueryKey))
  {
    return;
  }
  int fc = texelFetch(tvBVHItems, item).r;
  int tet = fc / 4;
  if (!(t > tvQueryKey || tet > tvQueryTetKey) || !tvBefore(t, fc, tvListT.w, tvListCode.w))
  {
    return;
  }
  // Insert in order (constant indices only).
  tvListT.w = t;
  tvListCode.w = fc;
  if (tvBefore(tvListT.w, tvListCode.w, tvListT.z, tvListCode.z))
  {
    tvListT.zw = tvListT.wz;
    tvListCode.zw = tvListCode.wz;
    if (tvBefore(tvListT.z, tvListCode.z, tvListT.y, tvListCode.y))
    {
      tvListT.yz = tvListT.zy;
      tvListCode.yz = tvListCode.zy;
      if (tvBefore(tvListT.y, tvListCode.y, tvListT.x, tvListCode.x))
      {
        tvListT.xy = tvListT.yx;
        tvListCode.xy = tvListCode.yx;
      }
    }
  }
  tvListSize = min(tvListSize + 1, 4);
  if (tvListSize == 4)
  {
    tvQueryBound = tvListT.w;
  }
}

// Walk the tree from t >= tlo, nearest boxes first (the reference's tv::BVH::Ray), so that a
// query ends near its answer, and offer the query every boundary face the ray crosses at t
// in [0, tvQueryBound].
void tvTraverseBVH(float tlo)
{
  vec3 inv;
  for (int k = 0; k < 3; ++k)
  {
    float d = tvRayDir[k];
    inv[k] = 1.0 / (abs(d) > 1e-30 ? d : (d < 0.0 ? -1e-30 : 1e-30));
  }
  int stackNode[tvBVHStack];
  float stackT[tvBVHStack];
  float t0 = tvBoxEnter(0, inv, tlo, tvQueryBound);
  int top = 0;
  if (t0 >= 0.0)
  {
    stackNode[0] = 0;
    stackT[0] = t0;
    top = 1;
  }
  while (top > 0)
  {
    --top;
    if (stackT[top] > tvQueryBound)
    {
      continue;
    }
    int n = stackNode[top];
    vec4 w0 = texelFetch(tvBVHNodes, 2 * n);
    if (w0.w < 0.0)
    {
      int code = int(texelFetch(tvBVHNodes, 2 * n + 1).w + 0.5);
      int first = code / 4;
      int count = code - 4 * first + 1;
      for (int i = 0; i < count; ++i)
      {
        int item = first + i;
        tvFace F = tvBVHFace(item);
        float dn;
        float t = tvFaceCrossing(F, dn);
        if (isinf(t) || isnan(t) || !(t >= 0.0) || !(t <= tvQueryBound) || !tvRayCrossesFace(F))
        {
          continue;
        }
        if (tvQuery == tvQueryCollect)
        {
          tvOfferListEntry(item, t, dn);
        }
        else
        {
          tvOfferEntry(item, t, dn);
        }
      }
      continue;
    }
    int c = int(w0.w + 0.5);
    float ta = tvBoxEnter(c, inv, tlo, tvQueryBound);
    float tb = tvBoxEnter(c + 1, inv, tlo, tvQueryBound);
    if (top + 2 > tvBVHStack)
    {
      continue; // trees of depth < 46: cannot happen for GPUBVHMaxFaces
    }
    // The farther child first on the stack, so that the nearer one is visited first.
    bool aFirst = ta >= 0.0 && (tb < 0.0 || ta <= tb);
    if (ta >= 0.0 && tb >= 0.0)
    {
      stackNode[top] = aFirst ? c + 1 : c;
      stackT[top] = aFirst ? tb : ta;
      ++top;
    }
    if (ta >= 0.0 || tb >= 0.0)
    {
      stackNode[top] = aFirst ? c : c + 1;
      stackT[top] = aFirst ? ta : tb;
      ++top;
    }
  }
}

// The boundary entry of the ray that the mode asks for:
//  mode 0: the nearest crossing at t >= 0 of either orientation (the entry pass);
//  mode 1: the nearest front face with t > tKey, or t >= tKey - eps when `advanced` (the peel);
//  mode 2: the first front face strictly after (tKey, tetKey) in (t, tet) order (the peel in
//          entry order, overlapping tets).
// Only crossings with t < tMax. Ties: the smaller tet, then the smaller face.
bool tvFindEntry(int mode, float tKey, int tetKey, bool advanced, float tMax, out float tOut,
  out int tetOut, out int faceOut, out bool backOut)
{
  tvBeginQuery(mode, tKey, tetKey, tMax);
  tvQueryAdvanced = advanced;
  tvBestTet = 0x7fffffff;
  tvBestFace = 4;
  tvBestBack = false;
  tvBestFound = false;
  tvTraverseBVH(mode == 0 ? 0.0 : tKey - tvQueryEps);
  tOut = tvQueryBound;
  tetOut = tvBestTet;
  faceOut = tvBestFace;
  backOut = tvBestBack;
  return tvBestFound;
}

void tvCollectEntries(float tKey, int tetKey, float tMax)
{
  tvListT = vec4(3.0e38);
  tvListCode = ivec4(0x7fffffff);
  tvListSize = 0;
  tvBeginQuery(tvQueryCollect, tKey, tetKey, tMax);
  tvTraverseBVH(tKey - tvQueryEps);
  tvListComplete = tvListSize < 4;
}

// The first front face after (tKey, tetKey) in (t, tet) order with t < tMax, from the list
// (collected after an earlier, smaller key of the same ray) or a new collection.
bool tvNextEntry(float tKey, int tetKey, float tMax, out float tOut, out int tetOut,
  out int faceOut)
{
  for (int k = 0; k < 5; ++k)
  {
    // Drop the entries at or before the key.
    while (tvListSize > 0 && !(tvListT.x > tKey || (tvListT.x == tKey && tvListCode.x / 4 > tetKey)))
    {
      tvListT = vec4(tvListT.yzw, 3.0e38);
      tvListCode = ivec4(tvListCode.yzw, 0x7fffffff);
      --tvListSize;
    }
    if (tvListSize > 0)
    {
      tOut = tvListT.x;
      tetOut = tvListCode.x / 4;
      faceOut = tvListCode.x - 4 * tetOut;
      return tOut < tMax;
    }
    if (tvListComplete)
    {
      return false;
    }
    tvCollectEntries(tKey, tetKey, tMax);
  }
  return false;
}
