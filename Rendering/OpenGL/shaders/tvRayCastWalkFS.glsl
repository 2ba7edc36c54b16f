//VTK::System::Dec
// TetraVolume ray casting: the walk (Weiler, Kraus, Merz, Ertl 2003, "Hardware-based ray
// casting for tetrahedral meshes", with the compact data of Espinha & Celes 2005: 4 point ids
// and 4 neighbours per tet, positions and scalars shared per point). One full-screen pass per
// boundary layer (depth peeling), or, with tvInShaderEntry, one pass for all layers: each
// ray finds its first entry and, after leaving the mesh, its next one in the BVH of the
// boundary faces (tvRayCastBVH.glsl, the same answers as the entry and peel passes):
//  1. Exit face = the smallest crossing t over the tet's faces that the ray leaves through
//     (outward rate > 0), never before the current t; the face planes are computed the same
//     way on both sides of a face (tvMakeFace), so a ray that leaves one tet enters the next
//     at the same t, and ties on edges and vertices go to a face the ray really leaves through.
//  2. The segment (s_front, s_back, length) is integrated with tvIntegrate and composited front
//     to back in float; tets the transfer function makes fully transparent cost one step.
//     With a blend mode other than composite (TV_BLEND_MODE), the colour target holds the
//     mode's accumulator instead (tvBlendModeFunctions.glsl), mapped by the resolve pass.
//  3. Step into the neighbour through that face (its entry face found by searching its
//     neighbours); stop at the boundary (status TV_WALK_LEFT_MESH: the peel pass looks for a
//     re-entry), at alpha >= tvTermination, at the far plane or an opaque surface
//     (TV_WALK_DONE), or at the step bound (TV_WALK_STEP_BOUND, counted by the mapper).
// A pixel whose entry is a back face starts inside the mesh: walk backwards from that face
// (through the faces the ray enters by) to the tet that holds the near-plane point, then on.
// Clipping planes (tvClipPlanesFS.glsl) end the ray at t_out, as the far plane does, and cut
// the segments before t_in (the walk goes through them).
// With the volume shaded (TV_SHADING, tvShadingFS.glsl, composite only) each segment's
// integral goes through the shading's affine map at the tet's normal (flat) or is split into
// pieces shaded at their midpoints' interpolated normals (smooth), as the reference does.
// With isovalues (TV_ISOSURFACES, tvIsoSurfaceFS.glsl, composite only) each segment is split
// at the surfaces it crosses, in tets the transfer function makes transparent too; an opaque
// surface ends the ray (status TV_WALK_SURFACE, t_exit at the surface, the state's last
// channel its window depth, which the depth pass writes into the window).
// Inputs: tvEntry (t, tet, face [+4 back]), tvColorIn, tvStateIn, tvStatsIn (previous layer),
// tvOpaqueDepth (the scene's depth). Outputs: colour, state (t_exit, status, entry tet, t_entry),
// statistics (steps, integrated steps, summed segment length, backward steps).
//TV::Mesh
//TV::Integration
//TV::Shading
//TV::IsoSurface
//TV::RayCommon
//TV::BVH
//TV::BlendModes
//TV::ClipPlanes
uniform sampler2D tvEntry;
uniform sampler2D tvColorIn;
uniform sampler2D tvStateIn;
uniform sampler2D tvStatsIn;
uniform sampler2D tvOpaqueDepth;
uniform samplerBuffer tvVisible; // R8 of 0 or 1 (read as 0 or 1/255): > 0 when the tet can contribute
uniform int tvUseVisible;
uniform int tvMaxSteps;
uniform int tvOverlaps; // tets may overlap: the peel goes in entry order (tvRayCastEntryFS)
uniform float tvTermination;
uniform int tvInShaderEntry; // 1: every layer's entry from the BVH in this one pass (tvRayCastBVH)
uniform int tvLayerLimit;    // with tvInShaderEntry: the most layers of one ray
const float tvTieEpsilon = 1e-6; // crossings closer than this (in t) are one crossing
uniform mat4 tvWorldToClip;
uniform vec2 tvDepthScale; // opaque-depth pixels per target pixel (2 when reduced)
in vec2 texCoord;
//VTK::Output::Dec

// Ray parameter of the opaque depth at this pixel (1 when nothing is there).
float tvOpaqueT(ivec2 px)
{
  float z = texelFetch(tvOpaqueDepth, px, 0).r;
  if (!(z < 1.0))
  {
    return 1.0;
  }
  float zn = 2.0 * z - 1.0;
  vec4 c0 = tvWorldToClip * vec4(tvRayOrigin, 1.0);
  vec4 c1 = tvWorldToClip * vec4(tvRayOrigin + tvRayDir, 1.0);
  float den = (c1.z - c0.z) - zn * (c1.w - c0.w);
  if (den == 0.0)
  {
    return 1.0;
  }
  return clamp((zn * c0.w - c0.z) / den, 0.0, 1.0);
}

// Barycentric coordinates of point X in the tet (from signed volumes; 1/4 each in a tet of
// no volume).
vec4 tvBarycentric(vec4 p[4], vec3 X)
{
  vec3 a = p[0].xyz, b = p[1].xyz, c = p[2].xyz, d = p[3].xyz;
  float v = dot(b - a, cross(c - a, d - a));
  if (!(abs(v) > 0.0))
  {
    return vec4(0.25);
  }
  float w0 = dot(b - X, cross(c - X, d - X)) / v;
  float w1 = dot(X - a, cross(c - a, d - a)) / v;
  float w2 = dot(b - a, cross(X - a, d - a)) / v;
  return vec4(w0, w1, w2, 1.0 - w0 - w1 - w2);
}

// Scalar at point X inside the tet.
float tvTetScalar(vec4 p[4], vec3 X)
{
  vec4 w = clamp(tvBarycentric(p, X), 0.0, 1.0);
  w /= max(w.x + w.y + w.z + w.w, 1e-30);
  return dot(w, vec4(p[0].w, p[1].w, p[2].w, p[3].w));
}

// |n|^2 below which a face of this tet counts as having no area (1e-7 of the longest edge^2,
// about the rounding of a float cross product).
float tvMinFaceN2(vec4 p[4])
{
  vec3 a = p[1].xyz - p[0].xyz, b = p[2].xyz - p[0].xyz, c = p[3].xyz - p[0].xyz;
  float e = max(dot(a, a), max(dot(b, b), dot(c, c)));
  return 1e-14 * e * e;
}

// True when the tet has (almost) no volume: |6 V| small against its longest edge cubed.
bool tvIsFlat(vec4 p[4])
{
  vec3 a = p[1].xyz - p[0].xyz, b = p[2].xyz - p[0].xyz, c = p[3].xyz - p[0].xyz;
  float e = max(dot(a, a), max(dot(b, b), dot(c, c)));
  float v = dot(a, cross(b, c));
  return v * v <= 1e-12 * e * e * e;
}

#ifdef TV_ISOSURFACES
// The headlight's cosine |g . d| / (|g| |d|) of the tet's linear field (g its gradient, up to
// the factor 1 / 6V, which cancels), 1 for a constant field (tvIsoSurface.h).
float tvIsoCosine(vec4 p[4])
{
  vec3 e1 = p[1].xyz - p[0].xyz, e2 = p[2].xyz - p[0].xyz, e3 = p[3].xyz - p[0].xyz;
  vec3 g = (p[1].w - p[0].w) * cross(e2, e3) + (p[2].w - p[0].w) * cross(e3, e1) +
    (p[3].w - p[0].w) * cross(e1, e2);
  float gd = length(g) * length(tvRayDir);
  return gd > 0.0 ? min(abs(dot(g, tvRayDir)) / gd, 1.0) : 1.0;
}

// Whether the segment crosses any isovalue (tvIsoCrosses).
bool tvIsoCrossesAny(float sf, float sb)
{
  for (int j = 0; j < TV_MAX_ISOSURFACES; ++j)
  {
    if (j < tvNumIso && tvIsoCrosses(sf, sb, tvIsoValues[j]))
    {
      return true;
    }
  }
  return false;
}
#endif

#ifdef TV_SHADING
// The normals of the segment [tFront, tBack] of the tet (tvShadeBegin, tvShadingFS.glsl): the
// barycentric coordinates of its ends for smooth normals.
void tvWalkShadeBegin(int tet, ivec4 ids, vec4 p[4], float tFront, float tBack)
{
  vec4 w0 = vec4(0.25), w1 = vec4(0.25);
  if (tvShadeSmooth != 0)
  {
    w0 = tvBarycentric(p, tvRayOrigin + tFront * tvRayDir);
    w1 = tvBarycentric(p, tvRayOrigin + tBack * tvRayDir);
  }
  tvShadeBegin(tet, ids, w0, w1, tvRayDir);
}
#endif

// Window depth of the point at ray parameter t.
float tvWindowDepth(float t)
{
  vec4 c = tvWorldToClip * vec4(tvRayOrigin + t * tvRayDir, 1.0);
  return clamp(0.5 * c.z / c.w + 0.5, 0.0, 1.0);
}

// Whether X (in or near the face's plane) projects into the face's triangle.
bool tvFaceHolds(tvFace F, vec3 X)
{
  float nn = dot(F.n, F.n);
  if (!(nn > 0.0))
  {
    return false;
  }
  float wA = dot(cross(F.B - X, F.C - X), F.n) / nn;
  float wB = dot(cross(F.C - X, F.A - X), F.n) / nn;
  float wC = 1.0 - wA - wB;
  const float eps = 1e-4;
  return wA >= -eps && wB >= -eps && wC >= -eps;
}

// How far along the ray the tet across face f reaches beyond X (its vertex off the face).
float tvNeighborReach(int next, ivec4 ids, int f, vec3 X)
{
  ivec3 l = tvFaceVertex[f];
  ivec4 nid = tvTetPoints(next);
  for (int k = 0; k < 4; ++k)
  {
    int q = nid[k];
    if (q != ids[l.x] && q != ids[l.y] && q != ids[l.z])
    {
      return dot(tvPoint(q).xyz - X, tvRayDir);
    }
  }
  return 0.0;
}

// The face of `tet` across which `from` lies (-1 if none).
int tvFaceTowards(ivec4 nb, int from)
{
  for (int k = 0; k < 4; ++k)
  {
    if (nb[k] == from)
    {
      return k;
    }
  }
  return -1;
}

// A pixel whose entry is a back face starts inside the mesh: backwards from that face to the
// tet holding t = 0. Leave each tet through the face the ray enters it by (largest crossing),
// until that crossing is at or before t = 0; false when the step bound comes first.
bool tvWalkBackwards(inout int tet, inout ivec4 ids, inout vec4 p[4], inout ivec4 nb,
  inout int entryFace, inout float tCur, inout float sCur, inout int backSteps)
{
  int cameFrom = entryFace;
  bool found = false;
  for (; backSteps < tvMaxSteps; ++backSteps)
  {
    float best = -1e30;
    int bestFace = -1;
    for (int f = 0; f < 4; ++f)
    {
      if (f == cameFrom)
      {
        continue;
      }
      float dn;
      float t = tvFaceCrossing(tvMakeFace(ids, p, f), dn);
      if (dn < 0.0 && t > best)
      {
        best = t;
        bestFace = f;
      }
    }
    if (bestFace < 0 || best <= 0.0)
    {
      tCur = 0.0;
      entryFace = -1;
      sCur = tvTetScalar(p, tvRayOrigin);
      found = true;
      break;
    }
    int next = nb[bestFace];
    if (next < 0)
    {
      // The ray enters the mesh at t > 0 after all: start there.
      tCur = best;
      entryFace = bestFace;
      tvFace F = tvMakeFace(ids, p, bestFace);
      sCur = tvFaceScalar(F, tvRayOrigin + best * tvRayDir);
      found = true;
      break;
    }
    ivec4 nnb = texelFetch(tvNeighbors, next);
    cameFrom = tvFaceTowards(nnb, tet);
    tet = next;
    nb = nnb;
    tvLoadTet(tet, ids, p);
  }
  return found;
}

// The nearest face other than the entry face that the ray crosses outwards (dn > 0), an
// interior face winning a tie; `inwards`: the nearest finite crossing the other way (dn < 0),
// for a flat tet. -1 when there is none.
int tvNearestExitFace(ivec4 ids, vec4 p[4], ivec4 nb, int entryFace, float minN2, bool inwards,
  out float best, out tvFace exitF)
{
  best = 1e30;
  int bestFace = -1;
  bool bestInterior = false;
  for (int f = 0; f < 4; ++f)
  {
    if (f == entryFace)
    {
      continue;
    }
    tvFace F = tvMakeFace(ids, p, f);
    float dn;
    float t = tvFaceCrossing(F, dn);
    bool crosses = inwards ? dn < 0.0 && !isinf(t) && !isnan(t) : dn > 0.0;
    if (!crosses || !(dot(F.n, F.n) > minN2))
    {
      continue;
    }
    bool interior = !inwards && nb[f] >= 0;
    float tie = inwards ? 0.0 : tvTieEpsilon * max(1.0, abs(best));
    bool better = bestFace < 0 || t < best - tie ||
      (t <= best + tie && ((interior && !bestInterior) || (interior == bestInterior && t < best)));
    if (better)
    {
      best = bestFace < 0 || t < best ? t : best;
      bestFace = f;
      bestInterior = interior;
      exitF = F;
    }
  }
  return bestFace;
}

// 1. The face the ray leaves the tet by (-1: none, the walk is lost), its crossing t (best)
// and the face itself (exitF).
// On an edge or a vertex several faces tie (up to rounding); an interior face wins the
// tie, so that a ray grazing a concave crease of the boundary stays in the mesh rather
// than leaving it and skipping, at the peel, the tets it re-enters at the same t.
// Faces of (almost) no area, like the sides of a sliver, have no direction in float:
// they are never crossed.
int tvExitFace(ivec4 ids, vec4 p[4], ivec4 nb, int entryFace, float tCur, float tEnd,
  out float best, out tvFace exitF)
{
  float minN2 = tvMinFaceN2(p);
  int bestFace = tvNearestExitFace(ids, p, nb, entryFace, minN2, false, best, exitF);
  if (bestFace < 0)
  {
    // A flat (zero-volume) tet: its orientation, hence the outward signs, mean nothing.
    // Leave through the nearest face the ray crosses the other way; with none, the walk
    // is lost (counted with the step-bound hits, so vtkTetraVolumeMapper falls back).
    bestFace = tvNearestExitFace(ids, p, nb, entryFace, minN2, true, best, exitF);
    if (bestFace < 0)
    {
      return -1; // lost: no face to leave through
    }
    best = clamp(best, tCur, max(tCur, tEnd));
  }
  if (bestFace >= 0 && best <= tCur + tvTieEpsilon * max(1.0, abs(tCur)) &&
    tvIsFlat(p))
  {
    // A flat tet is crossed at one t, and its faces' outward signs mean nothing: leave it
    // through the other face whose triangle holds the crossing point (the flat tet's
    // triangles overlap in its plane), towards the neighbour that reaches furthest along
    // the ray, so that a walk does not wander among the flat tets of a collapsed layer.
    vec3 X = tvRayOrigin + tCur * tvRayDir;
    float reach = 0.0;
    for (int f = 0; f < 4; ++f)
    {
      tvFace F = tvMakeFace(ids, p, f);
      if (f == entryFace || nb[f] < 0 || !(dot(F.n, F.n) > minN2) || !tvFaceHolds(F, X))
      {
        continue;
      }
      float r = tvNeighborReach(nb[f], ids, f, X);
      if (r > reach)
      {
        reach = r;
        bestFace = f;
        exitF = F;
        best = tCur;
      }
    }
  }
  return bestFace;
}

// 3. Into the neighbour `next` across the exit face: reuse the three shared corners; fetch
// only the one opposite the entry face.
void tvEnterNeighbor(int next, float sExit, inout int tet, inout ivec4 ids, inout vec4 p[4],
  inout ivec4 nb, inout int entryFace, inout float sCur)
{
  ivec4 nnb = texelFetch(tvNeighbors, next);
  int back = tvFaceTowards(nnb, tet);
  ivec4 nids = tvTetPoints(next);
  vec4 np[4];
  float cs = tvUseCellScalars != 0 ? texelFetch(tvCellScalars, next).r : 0.0;
  for (int j = 0; j < 4; ++j)
  {
    bool have = false;
    for (int i = 0; i < 4; ++i)
    {
      if (!have && ids[i] == nids[j])
      {
        np[j] = p[i];
        have = true;
      }
    }
    if (!have)
    {
      np[j] = tvPoint(nids[j]);
    }
    if (tvUseCellScalars != 0)
    {
      np[j].w = cs;
    }
  }
  ids = nids;
  p = np;
  nb = nnb;
  tet = next;
  entryFace = back;
  sCur = tvUseCellScalars != 0 ? cs : sExit;
}

// One layer: walk from (tet, tCur) until the ray leaves the mesh, reaches tEnd (the far plane
// or an opaque surface), becomes opaque or hits the step bound; the layer's colour in `layer`
// (with a blend mode, the accumulator `acc` instead); segments before tKeep (the clipping
// planes' t_in) are cut. Returns the status (TV_WALK_*).
float tvWalkLayer(inout int tet, inout ivec4 ids, inout vec4 p[4], inout ivec4 nb,
  inout int entryFace, inout float tCur, inout float sCur, inout vec4 acc, out vec4 layer,
  float tEnd, float tKeep, float rayLength, inout int steps, inout int integrated,
  inout float lengthSum)
{
  layer = vec4(0.0);
  float alphaIn = acc.a;
  float status = float(TV_WALK_STEP_BOUND);
  for (int layerSteps = 0; layerSteps < tvMaxSteps; ++layerSteps, ++steps)
  {
    float best;
    tvFace exitF;
    int bestFace = tvExitFace(ids, p, nb, entryFace, tCur, tEnd, best, exitF);
    if (bestFace < 0)
    {
      status = float(TV_WALK_LOST); // no face to leave through
      break;
    }
    float tExit = max(best, tCur);
    bool clipped = tExit >= tEnd;
    float tBack = min(tExit, tEnd);
    float sExit = tvUseCellScalars != 0 ? p[0].w : tvFaceScalar(exitF, tvRayOrigin + tExit * tvRayDir);
    float sBack = sExit;
    if (clipped && tExit > tCur)
    {
      sBack = mix(sCur, sExit, (tBack - tCur) / (tExit - tCur));
    }
    // 2. integrate (the part from tKeep on: the scalar is linear along the segment)
    float tFront = max(tCur, tKeep);
    float sFront = tFront > tCur && tBack > tCur
      ? mix(sCur, sBack, min((tFront - tCur) / (tBack - tCur), 1.0))
      : sCur;
    float L = max(tBack - tFront, 0.0) * rayLength;
    lengthSum += L;
#if TV_BLEND_MODE != TV_BLEND_COMPOSITE
    // Every tet counts (a transparent one may hold the maximum); acc is the accumulator.
    acc = tvBlendAccumulate(acc, sFront, sBack, L);
    ++integrated;
#else
    bool visible = tvUseVisible == 0 || texelFetch(tvVisible, tet).r > 0.0;
#ifdef TV_ISOSURFACES
    // A transparent tet may hold a surface; an opaque one ends the ray at the surface.
    if (visible || tvIsoCrossesAny(sFront, sBack))
    {
#ifdef TV_SHADING
      tvWalkShadeBegin(tet, ids, p, tFront, tBack);
#endif
      float tHit;
      layer = tvCompositeFrontToBack(
        layer, tvIntegrateWithSurfaces(sFront, sBack, L, tvIsoCosine(p), tHit));
      ++integrated;
      if (tHit >= 0.0)
      {
        status = float(TV_WALK_SURFACE);
        tCur = tFront + tHit / rayLength;
        ++steps;
        break;
      }
    }
#else
    if (visible)
    {
#ifdef TV_SHADING
      tvWalkShadeBegin(tet, ids, p, tFront, tBack);
      layer = tvCompositeFrontToBack(layer, tvShadedVolume(sFront, sBack, sFront, sBack, L));
#else
      layer = tvCompositeFrontToBack(layer, tvIntegrate(sFront, sBack, L));
#endif
      ++integrated;
    }
#endif
#endif
    if (clipped || 1.0 - (1.0 - alphaIn) * (1.0 - layer.a) >= tvTermination)
    {
      // At the far plane or opaque geometry, layers entered later may still start before
      // it when tets overlap: the peel goes on (TV_WALK_LEFT_MESH) for them.
      status = clipped && tvOverlaps != 0 && 1.0 - (1.0 - alphaIn) * (1.0 - layer.a) < tvTermination
        ? float(TV_WALK_LEFT_MESH) : float(TV_WALK_DONE);
      tCur = tBack;
      ++steps;
      break;
    }
    // 3. step to the neighbour
    int next = nb[bestFace];
    tCur = tExit;
    if (next < 0)
    {
      status = float(TV_WALK_LEFT_MESH);
      ++steps;
      break;
    }
    tvEnterNeighbor(next, sExit, tet, ids, p, nb, entryFace, sCur);
  }
  return status;
}

// Left the mesh (or, with overlaps, stopped at the far plane or an opaque surface): the
// next layer's entry from the BVH, as the peel pass would find it (false: none before tEnd).
// The peel's criteria as keys in (t, tet) order: with overlaps, after this layer's entry;
// otherwise strictly after the exit, or from just before it when the layer advanced.
bool tvFindNextLayer(float tCur, float tStart, int firstTet, float tEnd, out float tn,
  out int nt, out int nf)
{
  float eps = 1e-6 * max(1.0, abs(tCur));
  bool advanced = tCur - tStart > eps;
  float key = tvOverlaps != 0 ? tStart : (advanced ? tCur - eps : tCur);
  int keyTet = tvOverlaps != 0 ? firstTet : (advanced ? -1 : 0x7fffffff);
  return tvNextEntry(key, keyTet, tEnd, tn, nt, nf);
}

void main()
{
  ivec2 px = ivec2(texCoord * tvTargetSize); // the quad's pixel (as gl_FragCoord.xy)
  vec4 acc = texelFetch(tvColorIn, px, 0);
  vec4 state = texelFetch(tvStateIn, px, 0);
  vec4 stats = texelFetch(tvStatsIn, px, 0);
  vec4 entry = texelFetch(tvEntry, px, 0);
  // No entry in this layer: the pixel is finished (keeping a step-bound, lost or surface flag,
  // and a surface's depth).
  float prevStatus = state.y == float(TV_WALK_LEFT_MESH) ? float(TV_WALK_DONE) : state.y;
  gl_FragData[0] = acc;
  gl_FragData[1] =
    vec4(state.x, prevStatus, state.z, prevStatus == float(TV_WALK_SURFACE) ? state.w : 0.0);
  gl_FragData[2] = stats;
  tvSetupRay(gl_FragCoord.xy);
  bool inShader = tvInShaderEntry != 0;
  if (inShader)
  {
    // The first entry from the BVH (the entry pass's answer, without the pass).
    gl_FragData[1] = vec4(0.0);
    bool back;
    int et, ef;
    float t0;
    if (!tvFindEntry(0, 0.0, -1, false, 3.0e38, t0, et, ef, back))
    {
      return;
    }
    entry = vec4(t0, float(et), float(ef) + (back ? 4.0 : 0.0), 0.0);
  }
  if (entry.y < 0.0 || acc.a >= tvTermination)
  {
    return;
  }
  float tEnd = tvOpaqueT(ivec2((vec2(px) + 0.5) * tvDepthScale));
  // Clipping planes: the ray ends at t_out, its segments before tKeep = t_in are cut.
  float tKeep = -3.0e38;
  if (!tvClipRay(tvRayOrigin, tvRayDir, tKeep, tEnd))
  {
    return;
  }
  float rayLength = length(tvRayDir);
  float tCur = entry.x;
  int tet = int(entry.y + 0.5);
  int entryFace = int(entry.z + 0.5);
  bool inside = entryFace >= 4;
  entryFace -= inside ? 4 : 0;

  ivec4 ids;
  vec4 p[4];
  tvLoadTet(tet, ids, p);
  ivec4 nb = texelFetch(tvNeighbors, tet);
  float sCur = 0.0;
  float status = float(TV_WALK_STEP_BOUND);
  int steps = 0;
  int backSteps = 0;
  int integrated = 0;
  float lengthSum = 0.0;
  int layers = 1; // layers this pass walked (all of the ray's with tvInShaderEntry)

  if (inside)
  {
    if (!tvWalkBackwards(tet, ids, p, nb, entryFace, tCur, sCur, backSteps))
    {
      gl_FragData[1] = vec4(tCur, float(TV_WALK_STEP_BOUND), inShader ? 1.0 : state.z + 1.0, 0.0);
      gl_FragData[2] = stats + vec4(0.0, 0.0, 0.0, float(backSteps));
      return;
    }
  }
  else
  {
    sCur = tvFaceScalar(tvMakeFace(ids, p, entryFace), tvRayOrigin + tCur * tvRayDir);
  }

  tvListSize = 0;          // no entries collected yet
  tvListComplete = false;
  int firstTet = tet; // with tStart, the layer's key for the peel in entry order
  float tStart = tCur;
  for (;;)
  {
    firstTet = tet;
    tStart = tCur;
    if (tCur >= tEnd)
    {
      status = float(TV_WALK_DONE);
      break;
    }
    vec4 layer;
    status = tvWalkLayer(tet, ids, p, nb, entryFace, tCur, sCur, acc, layer, tEnd, tKeep,
      rayLength, steps, integrated, lengthSum);
    acc = tvCompositeFrontToBack(acc, layer);
    if (status != float(TV_WALK_LEFT_MESH) || !inShader)
    {
      break;
    }
    float tn;
    int nt, nf;
    bool more = tvFindNextLayer(tCur, tStart, firstTet, tEnd, tn, nt, nf);
    if (!more)
    {
      status = float(TV_WALK_DONE);
      break;
    }
    if (layers >= tvLayerLimit)
    {
      status = float(TV_WALK_DONE);
      layers = tvLayerLimit + 1; // cut: the mapper reports the truncated layers
      break;
    }
    ++layers;
    // Entry order (overlaps): a layer may start before the last one's exit.
    tCur = tvOverlaps != 0 ? tn : max(tn, tCur);
    tet = nt;
    entryFace = nf;
    tvLoadTet(tet, ids, p);
    nb = texelFetch(tvNeighbors, tet);
    sCur = tvFaceScalar(tvMakeFace(ids, p, entryFace), tvRayOrigin + tn * tvRayDir);
  }
  gl_FragData[0] = acc;
  gl_FragData[1] = inShader ? vec4(tCur, status, float(layers), 0.0)
                            : vec4(tCur, status, float(firstTet), tStart);
  if (status == float(TV_WALK_SURFACE))
  {
    gl_FragData[1].w = tvWindowDepth(tCur);
  }
  gl_FragData[2] = stats + vec4(float(steps), float(integrated), lengthSum, float(backSteps));
}
