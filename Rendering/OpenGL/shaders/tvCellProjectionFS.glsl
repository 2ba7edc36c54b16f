//VTK::System::Dec
// TetraVolume cell projection, fragment stage (one fragment per pixel of a tet's
// projection, on its exit face). The ray runs from the near plane (t = 0) through the pixel
// centre. Along it lambda_i(t) = A_i + B_i t; the entry is the largest root of the planes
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
flat in vec4 vScalars;
flat in vec4 vCellColor;
flat in int vTet;
in vec3 vEye;
uniform int tvCategorical;
//VTK::Output::Dec
#ifdef TV_FRAGMENT_LIST
// This fragment into its pixel's list: the tet, the faces it enters and leaves by, the
// unclipped segment, its least barycentric coordinate at the near point, its colour.
#define TV_APPEND(c) tvAppendFragment(vTet, entryFace, exitFace, tEntry, tExit, A, c)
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

void main()
{
  // The ray through the pixel centre: this fragment's point on the (exit) face, the eye
  // (perspective) or the direction of projection (parallel); t = 0 on the near plane.
  vec3 d = tvParallel != 0 ? tvRayDir : normalize(vEye);
  vec3 o = vEye + ((-tvClipRange.x - vEye.z) / d.z) * d;
  float tOut = (-tvClipRange.y - o.z) / d.z;
  float depth = texelFetch(tvDepth, ivec2(gl_FragCoord.xy), 0).r;
  if (depth < 1.0)
  {
    vec2 ndc = gl_FragCoord.xy / tvViewportSize * 2.0 - 1.0;
    tOut = min(tOut, (tvEyeZ(ndc, depth) - o.z) / d.z);
  }
  vec4 A = vec4(dot(vPlane0.xyz, o) + vPlane0.w, dot(vPlane1.xyz, o) + vPlane1.w,
    dot(vPlane2.xyz, o) + vPlane2.w, dot(vPlane3.xyz, o) + vPlane3.w);
  vec4 B = vec4(dot(vPlane0.xyz, d), dot(vPlane1.xyz, d), dot(vPlane2.xyz, d),
    dot(vPlane3.xyz, d));
  // A ray within 1e-5 rad of a face's plane (|B_i| <= 1e-5 |n_i|) does not bound the segment
  // through that face: its root is noise. The face decides afterwards, at the segment's
  // middle: outside it (lambda_i < -1e-5) the ray misses the tet. A ray in the face itself
  // (|lambda_i| <= 1e-5) runs along the boundary of the tet's projection, which is also
  // the boundary of its neighbour's: the rasterizer's tie rule (a pixel centre on an edge
  // belongs to one side) has already given the pixel to one of them, so it is kept.
  vec4 P[4] = vec4[4](vPlane0, vPlane1, vPlane2, vPlane3);
  float tIn = 0.0;
  int inPlane = 0;
  int entryFace = -1; // the face the ray enters by (-1: before the near plane)
  int exitFace = -1;  // the face it leaves by (-1: cut by the far plane or the scene)
  for (int i = 0; i < 4; ++i)
  {
    float tol = 1e-5 * length(P[i].xyz);
    float root = -A[i] / B[i];
    if (B[i] > tol)
    {
      if (root > tIn)
      {
        tIn = root;
        entryFace = i;
      }
    }
    else if (B[i] < -tol)
    {
      if (root < tOut)
      {
        tOut = root;
        exitFace = i;
      }
    }
    else
    {
      inPlane |= 1 << i;
    }
  }
  if (!(tOut > tIn))
  {
    discard;
  }
  if (inPlane != 0)
  {
    float tMid = 0.5 * (tIn + tOut);
    for (int i = 0; i < 4; ++i)
    {
      float l = A[i] + B[i] * tMid;
      if (((inPlane >> i) & 1) != 0 && l < -1e-5)
      {
        discard;
      }
    }
  }
  // Clipping planes (tvClipPlanesFS.glsl, in eye space): the segment is cut to the ray's kept
  // interval; the barycentric coordinates, hence the scalars, are linear along it.
#ifdef TV_FRAGMENT_LIST
  float tEntry = tIn, tExit = tOut; // the layer's links use the unclipped segment
  if (!tvClipRay(o, d, tIn, tOut))
  {
    TV_APPEND(vec4(0.0));
    gl_FragData[0] = vec4(0.0);
#ifdef TV_ISOSURFACES
    gl_FragData[1] = vec4(1.0);
#endif
    return;
  }
#else
  if (!tvClipRay(o, d, tIn, tOut))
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
    vec4 c = tvVCDC * vec4(o + (tIn + tHit) * d, 1.0);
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
