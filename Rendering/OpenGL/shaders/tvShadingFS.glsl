// TetraVolume volume shading (vtkVolumeProperty::ShadeOn, composite only), compiled into the
// cell projection's fragment shader and the ray caster's walk only when the property shades.
// GLSL mirror of Rendering/Core/tvShading.h (tv::shade::Terms, Apply, ShadeSegment), which the
// exact reference and the CPU ray caster use: the two must match. Blinn-Phong (Blinn 1977)
// with the scalar gradient as the normal (Levoy 1988), two-sided; the shaded emission of colour
// c is A c + S, so a segment of constant normal integrated premultiplied as (rgb, alpha) is
// (A rgb + S alpha, alpha), exact in every integration mode. Smooth normals: the segment in
// tvShadeSubdivisions equal pieces, each shaded at its midpoint's normal.
// Needs tvIntegrate and tvCompositeFrontToBack (tvIntegration.glsl); TV_MAX_LIGHTS is
// tv::shade::MaxLights, defined when the shader is composed (tvOpenGLShading).
#define TV_SHADING 1
uniform samplerBuffer tvNormals;  // RGBA32F: per tet (flat) or per point (smooth), mesh frame
uniform int tvShadeSmooth;        // 1: per-point normals interpolated (linear interpolation)
uniform int tvShadeSubdivisions;  // pieces of a segment with smooth normals
uniform vec4 tvShadeMaterial;     // Ka, Kd, Ks, specular power
uniform int tvShadeLightCount;    // 1 to TV_MAX_LIGHTS
uniform vec4 tvShadeLightDirection[TV_MAX_LIGHTS]; // towards the light (normals' frame); w 1: headlight
uniform vec3 tvShadeLightDiffuse[TV_MAX_LIGHTS];   // intensity * diffuse colour
uniform vec3 tvShadeLightSpecular[TV_MAX_LIGHTS];  // intensity * specular colour
uniform mat3 tvShadeRayToNormals; // a direction of the pass's rays into the normals' frame

// The current segment: its normals at the front and the back, and the ray's direction, in
// the normals' frame (set by tvShadeBegin; read by tvShadedVolume).
vec3 tvShadeN0;
vec3 tvShadeN1;
vec3 tvShadeDir;

// tv::shade::Terms: the affine map E = A c + S at normal n along ray direction d.
void tvShadeTerms(vec3 n, vec3 d, out vec3 A, out vec3 S)
{
  float dd = length(d);
  vec3 v = dd > 0.0 ? -d / dd : vec3(0.0, 0.0, 1.0);
  // Scaled by its largest component first, so that a tiny gradient does not underflow.
  float big = max(abs(n.x), max(abs(n.y), abs(n.z)));
  bool lit = big > 0.0 && !isinf(big) && !isnan(big);
  vec3 u = vec3(0.0);
  if (lit)
  {
    vec3 m = n / big;
    u = (dot(m, v) < 0.0 ? -1.0 : 1.0) * m / length(m); // two-sided: face the viewer
  }
  A = vec3(tvShadeMaterial.x);
  S = vec3(0.0);
  for (int i = 0; i < TV_MAX_LIGHTS; ++i)
  {
    if (i >= tvShadeLightCount)
    {
      break;
    }
    vec4 ld = tvShadeLightDirection[i];
    vec3 l = ld.w > 0.5 ? v : ld.xyz;
    vec3 h = l + v;
    float hh = length(h);
    float cd = lit ? max(dot(u, l), 0.0) : 1.0;
    float cs = lit ? (hh > 0.0 ? max(dot(u, h) / hh, 0.0) : 0.0) : 1.0;
    float spec = cs > 0.0 ? pow(min(cs, 1.0), tvShadeMaterial.w) : 0.0;
    A += tvShadeMaterial.y * cd * tvShadeLightDiffuse[i];
    S += tvShadeMaterial.z * spec * tvShadeLightSpecular[i];
  }
}

// tv::shade::Apply: a premultiplied piece of constant normal shaded.
vec4 tvShadeApply(vec3 A, vec3 S, vec4 piece)
{
  return vec4(A * piece.rgb + S * piece.a, piece.a);
}

// tv::shade::ShadeSegment: the volume from scalar s0 to s1 over length L, the normal running
// linearly from n0 to n1 (equal for flat normals: one piece, exact).
vec4 tvShadeSegment(vec3 n0, vec3 n1, vec3 d, float s0, float s1, float L)
{
  vec3 A, S;
  int n = tvShadeSmooth != 0 ? max(tvShadeSubdivisions, 1) : 1;
  if (n == 1)
  {
    tvShadeTerms(tvShadeSmooth != 0 ? 0.5 * (n0 + n1) : n0, d, A, S);
    return tvShadeApply(A, S, tvIntegrate(s0, s1, L));
  }
  vec4 acc = vec4(0.0);
  for (int k = 0; k < n; ++k)
  {
    float f0 = float(k) / float(n), f1 = float(k + 1) / float(n);
    float fm = 0.5 * (f0 + f1);
    tvShadeTerms(n0 + fm * (n1 - n0), d, A, S);
    vec4 piece = tvIntegrate(s0 + f0 * (s1 - s0), s0 + f1 * (s1 - s0), L / float(n));
    acc = tvCompositeFrontToBack(acc, tvShadeApply(A, S, piece));
  }
  return acc;
}

// The normals of `tet` (points `ids`) at barycentric coordinates w0 (front) and w1 (back):
// its gradient (flat), or its points' gradients interpolated (smooth).
void tvShadeBegin(int tet, ivec4 ids, vec4 w0, vec4 w1, vec3 rayDir)
{
  tvShadeDir = tvShadeRayToNormals * rayDir;
  if (tvShadeSmooth == 0)
  {
    tvShadeN0 = tvShadeN1 = texelFetch(tvNormals, tet).xyz;
    return;
  }
  vec3 g0 = texelFetch(tvNormals, ids.x).xyz, g1 = texelFetch(tvNormals, ids.y).xyz;
  vec3 g2 = texelFetch(tvNormals, ids.z).xyz, g3 = texelFetch(tvNormals, ids.w).xyz;
  tvShadeN0 = w0.x * g0 + w0.y * g1 + w0.z * g2 + w0.w * g3;
  tvShadeN1 = w1.x * g0 + w1.y * g1 + w1.z * g2 + w1.w * g3;
}

// The piece of the current segment (scalars sf -> sb) from scalar a to b, length l, shaded
// with the normals at the piece's ends (linear along the segment), as the reference's Volume.
vec4 tvShadedVolume(float sf, float sb, float a, float b, float l)
{
  float ds = sb - sf;
  float fa = ds != 0.0 ? (a - sf) / ds : 0.0;
  float fb = ds != 0.0 ? (b - sf) / ds : 1.0;
  vec3 na = tvShadeN0 + fa * (tvShadeN1 - tvShadeN0);
  vec3 nb = tvShadeN0 + fb * (tvShadeN1 - tvShadeN0);
  return tvShadeSegment(na, nb, tvShadeDir, a, b, l);
}
