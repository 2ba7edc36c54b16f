// TetraVolume blend modes in GLSL: the mirror of Rendering/Core/tvBlendModes.h. The mode
// comes as TV_BLEND_MODE with the values TV_BLEND_* of tv::blend::Mode, defined (from that
// enum, tvModes.h) when the program is composed. Needs tvIntegration.glsl (the TF nodes, tvAt,
// tvFindInterval, tvEvaluate) with the node list bound.
// Per ray the accumulator is vec4(s_max, s_min, int tau n dt, length inside the volume);
// length 0: no volume met yet.
uniform vec2 tvBlendRange; // r0 and 1 / (r1 - r0) (0 for an empty range): n(s) = (s - r0) / (r1 - r0)
uniform float tvBlendUnit; // the scalar opacity unit distance

float tvBlendNorm(float s)
{
  return (s - tvBlendRange.x) * tvBlendRange.y;
}

// int_0^L tau(s(t)) n(s(t)) dt over a segment sf -> sb, split at the TF's nodes (tau and n are
// linear on each piece: their product's integral in closed form).
float tvBlendIntegral(float sf, float sb, float L)
{
  if (!(L > 0.0) || tvNumNodes <= 0)
  {
    return 0.0;
  }
  float ds = sb - sf;
  int i = tvFindInterval(sf);
  if (ds == 0.0)
  {
    return L * tvAt(i, sf).a * tvBlendNorm(sf);
  }
  float perScalar = L / abs(ds);
  int dir = ds > 0.0 ? 1 : -1;
  if (dir < 0 && i >= 0 && texelFetch(tvNodeScalar, i).r == sf)
  {
    i -= 1;
  }
  float sum = 0.0;
  float s0 = sf;
  for (int k = 0; k <= tvNumNodes; ++k) // at most tvNumNodes nodes crossed (tvIntegrateSplit)
  {
    float edge = sb;
    if (k < tvNumNodes && dir > 0 && i + 1 < tvNumNodes)
    {
      edge = min(texelFetch(tvNodeScalar, i + 1).r, sb);
    }
    else if (k < tvNumNodes && dir < 0 && i >= 0)
    {
      edge = max(texelFetch(tvNodeScalar, i).r, sb);
    }
    float pl = abs(edge - s0) * perScalar;
    if (pl > 0.0)
    {
      float f0 = tvAt(i, s0).a, f1 = tvAt(i, edge).a;
      float g0 = tvBlendNorm(s0), g1 = tvBlendNorm(edge);
      sum += pl * (f0 * (2.0 * g0 + g1) + f1 * (g0 + 2.0 * g1)) / 6.0;
    }
    if (edge == sb)
    {
      break;
    }
    s0 = edge;
    i += dir;
  }
  return sum;
}

// Add one segment of the ray to the accumulator (empty segments and NaN scalars skipped).
vec4 tvBlendAccumulate(vec4 acc, float sf, float sb, float L)
{
  if (!(L > 0.0) || isnan(sf) || isnan(sb))
  {
    return acc;
  }
  float hi = max(sf, sb), lo = min(sf, sb);
  acc.x = acc.w > 0.0 ? max(acc.x, hi) : hi;
  acc.y = acc.w > 0.0 ? min(acc.y, lo) : lo;
#if TV_BLEND_MODE == TV_BLEND_AVERAGE || TV_BLEND_MODE == TV_BLEND_ADDITIVE
  acc.z += tvBlendIntegral(sf, sb, L);
#endif
  acc.w += L;
  return acc;
}

// The pixel (premultiplied RGBA) of a ray's accumulator.
vec4 tvBlendResolve(vec4 acc)
{
  if (!(acc.w > 0.0))
  {
    return vec4(0.0);
  }
#if TV_BLEND_MODE == TV_BLEND_MAXIMUM || TV_BLEND_MODE == TV_BLEND_MINIMUM
  vec4 v = tvEvaluate(TV_BLEND_MODE == TV_BLEND_MAXIMUM ? acc.x : acc.y);
  float a = clamp(v.a * tvBlendUnit, 0.0, 1.0);
  return vec4(v.rgb * a, a);
#elif TV_BLEND_MODE == TV_BLEND_AVERAGE
  return vec4(vec3(clamp(tvBlendUnit * acc.z / acc.w, 0.0, 1.0)), 1.0);
#elif TV_BLEND_MODE == TV_BLEND_ADDITIVE
  return vec4(vec3(clamp(acc.z, 0.0, 1.0)), 1.0);
#else
  return acc;
#endif
}
