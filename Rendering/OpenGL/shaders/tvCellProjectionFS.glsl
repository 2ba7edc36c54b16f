//VTK::System::Dec
// TetraVolume cell projection, fragment stage (one fragment per pixel of a tet's
// projection, on its exit face: the vertex stage draws the back faces dilated, and a face's
// fragment is kept where its plane is the one the ray leaves through, so that neither the
// rasterizer's subpixel snapping nor its tie rule decides which rays meet the tet). The ray
// runs from the near plane (t = 0) through the pixel centre. Along it lambda_i(t) = A_i + B_i t; the entry is the largest root of the planes
// the ray enters (B_i > 0) and never before the near plane, the exit the smallest root of
// the planes it leaves, clipped at the far plane and at the opaque scene's depth. The
// scalars follow from the barycentric coordinates at both ends, and the segment
// (s_f, s_b, l) is integrated by the integration mode (tvIntegration.glsl). Output:
// premultiplied RGBA, composited back to front by blending (ONE, ONE_MINUS_SRC_ALPHA).
// Clipping planes cut [tIn, tOut] to the ray's kept interval (tvClipPlanesFS.glsl).
// Categorical cell data (tvCategorical) takes the cell's colour and attenuation instead.
// With isovalues (TV_ISOSURFACES, tvIsoSurfaceFS.glsl) the segment is split at the surfaces
// it crosses, and output 1 gets the window depth of the first opaque surface (1: none),
// blended with MIN so that the float target keeps the nearest per pixel.
// With the volume shaded (TV_SHADING, tvShadingFS.glsl, composite only) the segment's
// integral goes through the shading's affine map at the tet's normal (flat) or is split into
// pieces shaded at their midpoints' interpolated normals (smooth), in the mesh's frame
// (tvShadeRayToNormals takes the eye-space ray there), as the reference does.
// With a blend mode other than composite (TV_BLEND_MODE, tvBlendModeFunctions.glsl) the
// fragment outputs its segment's share of the pixel's accumulator instead (tvBlendFragment),
// combined in any order by the blend equation.
// With TV_FRAGMENT_LIST (meshes whose tets overlap, tvFragmentListFS.glsl) the fragment is
// appended to its pixel's list with its entry, its exit face's neighbour and its colour,
// instead of being blended; a clipped-away segment is kept there with no colour, so that
// the layer it belongs to stays linked.
//TV::Mesh
//TV::Integration
//TV::BlendModes
//TV::Shading
//TV::IsoSurface
//TV::ClipPlanes
//TV::FragmentList
uniform mat4 tvInvVCDC;    // clip -> eye
#ifdef TV_ISOSURFACES
uniform mat4 tvVCDC;       // eye -> clip (depth of an opaque surface)
#endif
uniform vec2 tvViewportSize;
uniform int tvParallel;    // 1: parallel projection along tvRayDir
uniform vec3 tvRayDir;     // eye-space direction of projection (parallel)
uniform vec2 tvClipRange;  // near, far (eye-space distances along -z)
uniform sampler2D tvDepth; // the opaque scene's depth (1 where nothing)
flat in vec4 vPlane0;
flat in vec4 vPlane1;
flat in vec4 vPlane2;
flat in vec4 vPlane3;
flat in vec3 vBase;
flat in vec4 vScalars;
flat in vec4 vCellColor;
flat in int vFace;
flat in int vTet;
uniform int tvCategorical;
//VTK::Output::Dec
#ifdef TV_FRAGMENT_LIST
// This fragment into its pixel's list: the tet, the faces it enters and leaves by, the
// unclipped segment in t from the near plane, its barycentric coordinates at the near point,
// its colour.
#define TV_APPEND(c) tvAppendFragment(vTet, entryFace, listExitFace, tcIn + tc, tcOut + tc, \
  A - B * tc, c)
#endif

#ifdef TV_BLEND_MODE
// One segment's share of the pixel's accumulator, combined in any order by the blend
// equation: MAX of (s_max, -s_min, 1 = volume met) for the extremes, ADD of
// (int tau n dt, L) for the integrals. tvCellProjectionBlendFS maps the result to colour
// (tvBlendResolve). A NaN scalar adds nothing (tvBlendAccumulate).
vec4 tvBlendFragment(float sf, float sb, float L)
{
  if (isnan(sf) || isnan(sb))
  {
    discard;
  }
#if TV_BLEND_MODE == TV_BLEND_MAXIMUM || TV_BLEND_MODE == TV_BLEND_MINIMUM
  return vec4(max(sf, sb), -min(sf, sb), 1.0, 0.0);
#else
  return vec4(tvBlendIntegral(sf, sb, L), L, 0.0, 0.0);
#endif
}
#endif

// Eye-space depth (z) of window depth `depth` at this pixel: two rows of clip -> eye.
float tvEyeZ(vec2 ndc, float depth)
{
  vec4 c = vec4(ndc, 2.0 * depth - 1.0, 1.0);
  return dot(vec4(tvInvVCDC[0][2], tvInvVCDC[1][2], tvInvVCDC[2][2], tvInvVCDC[3][2]), c) /
    dot(vec4(tvInvVCDC[0][3], tvInvVCDC[1][3], tvInvVCDC[2][3], tvInvVCDC[3][3]), c);
}

// Whether the tet keeps a ray that runs within 1e-5 rad of the plane of one of its faces
// (n: lambda's gradient there, pointing into the tet; l: lambda at the segment's middle,
// at distance t from the near plane). Farther than 2e-6 t from the plane (the float noise of
// the ray's position, a few ulps of t) the side decides; closer, the ray runs along the face
// shared with the neighbour, and exactly one of the two keeps it: the one whose n has a
// positive largest component (the neighbour's n points the other way). This is the tie rule
// that the rasterizer applied to a pixel centre on the shared edge of two projections.
bool tvInPlaneKeeps(vec3 n, float l, float t)
{
  float dist = l / length(n);
  float eps = 2e-6 * abs(t);
  if (abs(dist) > eps)
  {
    return dist > 0.0;
  }
  vec3 m = abs(n);
  float major = m.x >= m.y && m.x >= m.z ? n.x : (m.y >= m.z ? n.y : n.z);
  return major > 0.0;
}

void main()
{
  // The ray through the pixel centre, from the pixel alone (every face of every tet at this
  // pixel computes the same one): its point on the near plane, the eye (perspective) or the
  // direction of projection (parallel); t = 0 on the near plane.
  vec2 ndc = gl_FragCoord.xy / tvViewportSize * 2.0 - 1.0;
  vec4 nearPoint = tvInvVCDC * vec4(ndc, -1.0, 1.0);
  vec3 o = nearPoint.xyz / nearPoint.w;
  vec3 d = tvParallel != 0 ? tvRayDir : normalize(o);
  o += ((-tvClipRange.x - o.z) / d.z) * d;
  float tOut = (-tvClipRange.y - o.z) / d.z;
  float depth = texelFetch(tvDepth, ivec2(gl_FragCoord.xy), 0).r;
  if (depth < 1.0)
  {
    tOut = min(tOut, (tvEyeZ(ndc, depth) - o.z) / d.z);
  }
  // From here on the ray is parameterized from its point nearest the tet's corner 0:
  // o + t d = oc + u d with u = t - tc, and lambda_i(u) = A_i + B_i u, A_i from the small
  // offset r = oc - vBase (vPlane*.w: lambda_i at vBase); tIn and tOut are u values below.
  float tc = dot(vBase - o, d);
  vec3 oc = o + tc * d;
  vec3 r = oc - vBase;
  float tIn = -tc; // the near plane
  tOut -= tc;
  vec4 A = vec4(dot(vPlane0.xyz, r) + vPlane0.w, dot(vPlane1.xyz, r) + vPlane1.w,
    dot(vPlane2.xyz, r) + vPlane2.w, dot(vPlane3.xyz, r) + vPlane3.w);
  vec4 B = vec4(dot(vPlane0.xyz, d), dot(vPlane1.xyz, d), dot(vPlane2.xyz, d),
    dot(vPlane3.xyz, d));
  // A ray within 1e-5 rad of a face's plane (|B_i| <= 1e-5 |n_i|) does not bound the segment
  // through that face: its root is noise. The face decides afterwards (tvInPlaneKeeps).
  // The exit face is the plane of the smallest root among those the ray leaves (the lowest
  // index on a tie): only its fragment is kept, as the dilated faces overlap near their edges.
  vec4 P[4] = vec4[4](vPlane0, vPlane1, vPlane2, vPlane3);
  float tExit = 3.4e38;
  int exitFace = -1;
  int entryFace = -1; // the face the ray enters by (-1: before the near plane)
  int inPlane = 0;
  for (int i = 0; i < 4; ++i)
  {
    float tol = 1e-5 * length(P[i].xyz);
    if (B[i] > tol)
    {
      float root = -A[i] / B[i];
      if (root > tIn)
      {
        tIn = root;
        entryFace = i;
      }
    }
    else if (B[i] < -tol)
    {
      float root = -A[i] / B[i];
      if (root < tExit)
      {
        tExit = root;
        exitFace = i;
      }
    }
    else
    {
      inPlane |= 1 << i;
    }
  }
  // The face it leaves by for the list's links (-1: cut by the far plane or the scene).
  int listExitFace = tExit <= tOut ? exitFace : -1;
  tOut = min(tOut, tExit);
  if (exitFace != vFace || !(tOut > tIn))
  {
    discard;
  }
  if (inPlane != 0)
  {
    float uMid = 0.5 * (tIn + tOut);
    for (int i = 0; i < 4; ++i)
    {
      if (((inPlane >> i) & 1) != 0 && !tvInPlaneKeeps(P[i].xyz, A[i] + B[i] * uMid, tc + uMid))
      {
        discard;
      }
    }
  }
  // Clipping planes (tvClipPlanesFS.glsl, in eye space): the segment is cut to the ray's kept
  // interval; the barycentric coordinates, hence the scalars, are linear along it.
#ifdef TV_FRAGMENT_LIST
  float tcIn = tIn, tcOut = tOut; // the layer's links use the unclipped segment
  if (!tvClipRay(oc, d, tIn, tOut))
  {
    TV_APPEND(vec4(0.0));
    gl_FragData[0] = vec4(0.0);
#ifdef TV_ISOSURFACES
    gl_FragData[1] = vec4(1.0);
#endif
    return;
  }
#else
  if (!tvClipRay(oc, d, tIn, tOut))
  {
    discard;
  }
#endif
#ifndef TV_BLEND_MODE
  if (tvCategorical != 0)
  {
    // Categorical cell data: the cell's own colour and attenuation, constant over the
    // segment, integrated in closed form.
    float alpha = 1.0 - exp(-max(vCellColor.a, 0.0) * (tOut - tIn));
    vec4 color = vec4(vCellColor.rgb * alpha, alpha);
#ifdef TV_SHADING
    // A cell value has no gradient: the zero normal, which faces every light.
    vec3 A, S;
    tvShadeTerms(vec3(0.0), tvShadeRayToNormals * d, A, S);
    color = tvShadeApply(A, S, color);
#endif
#ifdef TV_FRAGMENT_LIST
    TV_APPEND(color);
    color = vec4(0.0);
#endif
    gl_FragData[0] = color;
#ifdef TV_ISOSURFACES
    gl_FragData[1] = vec4(1.0);
#endif
    return;
  }
#endif
  vec4 lIn = A + B * tIn;
  vec4 lOut = A + B * tOut;
  float sf = dot(lIn, vScalars) / max(dot(lIn, vec4(1.0)), 1e-30);
  float sb = dot(lOut, vScalars) / max(dot(lOut, vec4(1.0)), 1e-30);
#ifdef TV_SHADING
  // The normals at the segment's ends, from their barycentric coordinates.
  tvShadeBegin(vTet, tvTetPoints(vTet), lIn / max(dot(lIn, vec4(1.0)), 1e-30),
    lOut / max(dot(lOut, vec4(1.0)), 1e-30), d);
#endif
#if defined(TV_BLEND_MODE)
  gl_FragData[0] = tvBlendFragment(sf, sb, tOut - tIn);
#elif defined(TV_ISOSURFACES)
  // The headlight's cosine |g . d| / |g|, g = the linear field's gradient in eye space.
  vec3 g = vScalars.x * vPlane0.xyz + vScalars.y * vPlane1.xyz + vScalars.z * vPlane2.xyz +
    vScalars.w * vPlane3.xyz;
  float gn = length(g);
  float k = gn > 0.0 ? min(abs(dot(g, d)) / gn, 1.0) : 1.0;
  float tHit;
  vec4 color = tvIntegrateWithSurfaces(sf, sb, tOut - tIn, k, tHit);
  float hitDepth = 1.0;
  if (tHit >= 0.0)
  {
    vec4 c = tvVCDC * vec4(oc + (tIn + tHit) * d, 1.0);
    hitDepth = clamp(0.5 * c.z / c.w + 0.5, 0.0, 1.0);
  }
  gl_FragData[1] = vec4(hitDepth);
#elif defined(TV_SHADING)
  vec4 color = tvShadedVolume(sf, sb, sf, sb, tOut - tIn);
#else
  vec4 color = tvIntegrate(sf, sb, tOut - tIn);
#endif
#ifndef TV_BLEND_MODE
#ifdef TV_FRAGMENT_LIST
  TV_APPEND(color);
  color = vec4(0.0); // the resolve pass composites the lists
#endif
  gl_FragData[0] = color;
#endif
}
