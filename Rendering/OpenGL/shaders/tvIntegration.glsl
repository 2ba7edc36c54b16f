// TetraVolume: integration of one ray segment (s_front, s_back, length) on the GPU.
// GLSL mirror of Rendering/Core/tvSegmentIntegration.h and vtkTetraTransferFunction:
// colour and attenuation are linear between transfer-function nodes; a segment is split at
// every node it crosses (Exact) and each piece integrated in closed form through psi
// (Moreland & Angel 2004): C = c_f (1 - psi) + c_b (psi - zeta), alpha = 1 - zeta.
// Results are premultiplied RGBA, composited front to back by the caller.
//
// Inputs (bound by tvOpenGLTransferFunction):
//   tvNodeScalar: R32F buffer texture, node scalars, increasing
//   tvNodeValue:  RGBA32F buffer texture, node colour (rgb) and attenuation (a)
//   tvNumNodes, tvClampLow, tvClampHigh
//   tvIntegrationMode: TV_INTEGRATION_* (tvModes.h)
//   tvPreIntTable (sampler3D), tvPreIntRange (smin, 1 / (smax - smin), 1 / Lmax)
//   tvPsiTable (sampler2D, psi(gamma_f, gamma_b), gamma = D / (1 + D))

uniform samplerBuffer tvNodeScalar;
uniform samplerBuffer tvNodeValue;
uniform int tvNumNodes;
uniform int tvClampLow;
uniform int tvClampHigh;
uniform int tvIntegrationMode;
uniform sampler3D tvPreIntTable;
uniform vec3 tvPreIntRange;
uniform sampler2D tvPsiTable;

// psi(Df, Db) = int_0^1 exp(-(Df u + (Db - Df) u^2 / 2)) du: composite 4-point Gauss-Legendre
// on pieces over which the optical depth grows by at most 2 (relative error ~1e-7).
float tvPsi(float Df, float Db)
{
  Df = max(Df, 0.0);
  Db = max(Db, 0.0);
  float q = Db - Df;
  if (max(Df, Db) < 0.1)
  {
    // Thin pieces (most of a fine mesh): exp(-phi) to 4th order, phi = a u + b u^2;
    // the remainder is below max(D)^5 / 720 < 1.4e-8.
    float a = Df, b = 0.5 * q;
    float a2 = a * a, b2 = b * b;
    float m1 = a / 2.0 + b / 3.0;
    float m2 = a2 / 3.0 + a * b / 2.0 + b2 / 5.0;
    float m3 = a2 * a / 4.0 + 3.0 * a2 * b / 5.0 + a * b2 / 2.0 + b2 * b / 7.0;
    float m4 = a2 * a2 / 5.0 + 2.0 * a2 * a * b / 3.0 + 6.0 * a2 * b2 / 7.0 + a * b2 * b / 2.0 +
      b2 * b2 / 9.0;
    return 1.0 - m1 + m2 / 2.0 - m3 / 6.0 + m4 / 24.0;
  }
  float qq = max(q, 0.0);
  const float x0 = 0.3399810436, x1 = 0.8611363116;
  const float w0 = 0.6521451549, w1 = 0.3478548451;
  float u = 0.0;
  float sum = 0.0;
  for (int k = 0; k < 24 && u < 1.0; ++k)
  {
    float phi0 = Df * u + 0.5 * q * u * u;
    if (phi0 > 30.0)
    {
      break;
    }
    float p = max(Df + q * u, 0.0);
    float h = min(4.0 / (p + sqrt(p * p + 8.0 * qq) + 1e-30), 1.0 - u);
    float half_h = 0.5 * h;
    float mid = u + half_h;
    float ua = mid - half_h * x1, ub = mid - half_h * x0;
    float uc = mid + half_h * x0, ud = mid + half_h * x1;
    float s = w1 * exp(-(Df * ua + 0.5 * q * ua * ua)) + w0 * exp(-(Df * ub + 0.5 * q * ub * ub)) +
      w0 * exp(-(Df * uc + 0.5 * q * uc * uc)) + w1 * exp(-(Df * ud + 0.5 * q * ud * ud));
    sum += half_h * s;
    u += h;
  }
  return sum;
}

vec4 tvPieceFromPsi(vec3 cf, vec3 cb, float Df, float Db, float psi)
{
  float zeta = exp(-0.5 * (max(Df, 0.0) + max(Db, 0.0)));
  return vec4(cf * (1.0 - psi) + cb * (psi - zeta), 1.0 - zeta);
}

vec4 tvLinearPiece(vec3 cf, vec3 cb, float tf, float tb, float L)
{
  if (!(L > 0.0))
  {
    return vec4(0.0);
  }
  float Df = max(tf, 0.0) * L;
  float Db = max(tb, 0.0) * L;
  return tvPieceFromPsi(cf, cb, Df, Db, tvPsi(Df, Db));
}

vec4 tvCompositeFrontToBack(vec4 acc, vec4 seg)
{
  return acc + (1.0 - acc.a) * seg;
}

// Last node index i with S[i] <= s; -1 before the first node.
int tvFindInterval(float s)
{
  int lo = 0, hi = tvNumNodes; // invariant: S[lo - 1] <= s < S[hi]
  for (int k = 0; k < 16 && lo < hi; ++k)
  {
    int mid = (lo + hi) / 2;
    if (texelFetch(tvNodeScalar, mid).r <= s)
    {
      lo = mid + 1;
    }
    else
    {
      hi = mid;
    }
  }
  return lo - 1;
}

// Colour (rgb) and attenuation (a) at s on interval i (linear there).
vec4 tvAt(int i, float s)
{
  if (i < 0)
  {
    vec4 v = texelFetch(tvNodeValue, 0);
    return tvClampLow != 0 ? v : vec4(v.rgb, 0.0);
  }
  if (i >= tvNumNodes - 1)
  {
    vec4 v = texelFetch(tvNodeValue, tvNumNodes - 1);
    bool onNode = s == texelFetch(tvNodeScalar, tvNumNodes - 1).r;
    return (tvClampHigh != 0 || onNode) ? v : vec4(v.rgb, 0.0);
  }
  float s0 = texelFetch(tvNodeScalar, i).r;
  float s1 = texelFetch(tvNodeScalar, i + 1).r;
  float w = s1 > s0 ? clamp((s - s0) / (s1 - s0), 0.0, 1.0) : 0.0;
  return mix(texelFetch(tvNodeValue, i), texelFetch(tvNodeValue, i + 1), w);
}

vec4 tvEvaluate(float s)
{
  return tvAt(tvFindInterval(s), s);
}

// Constant: colour and attenuation averaged over the segment's ends.
vec4 tvIntegrateConstant(float sf, float sb, float L)
{
  vec4 a = tvEvaluate(sf);
  vec4 b = tvEvaluate(sb);
  float tau = 0.5 * (max(a.a, 0.0) + max(b.a, 0.0));
  float alpha = L > 0.0 ? 1.0 - exp(-tau * L) : 0.0;
  return vec4(0.5 * (a.rgb + b.rgb) * alpha, alpha);
}

// PreIntegrated and PartialPreIntegrated read the tables that tvOpenGLIntegrationTables binds.
// Roettger et al. 2000: the (s_f, s_b, l) table, texel centres at the grid points.
vec4 tvPreIntLookup(float sf, float sb, float L)
{
  vec3 n = vec3(textureSize(tvPreIntTable, 0));
  vec3 x = clamp(vec3((sf - tvPreIntRange.x) * tvPreIntRange.y,
                   (sb - tvPreIntRange.x) * tvPreIntRange.y, L * tvPreIntRange.z),
    0.0, 1.0);
  return texture(tvPreIntTable, (x * (n - 1.0) + 0.5) / n);
}

// A segment longer than the table's length axis is cut into equal parts (equal parts of a
// linear segment are linear segments), composited front to back.
vec4 tvIntegratePreIntegrated(float sf, float sb, float L)
{
  if (!(L > 0.0))
  {
    return vec4(0.0);
  }
  int parts = int(ceil(L * tvPreIntRange.z));
  if (parts <= 1)
  {
    return tvPreIntLookup(sf, sb, L);
  }
  parts = min(parts, 16);
  vec4 acc = vec4(0.0);
  float ds = (sb - sf) / float(parts);
  for (int k = 0; k < parts; ++k)
  {
    acc = tvCompositeFrontToBack(
      acc, tvPreIntLookup(sf + ds * float(k), sf + ds * float(k + 1), L / float(parts)));
  }
  return acc;
}

// Moreland & Angel 2004: psi(gamma_f, gamma_b), gamma = D / (1 + D).
float tvPsiLookup(float Df, float Db)
{
  vec2 g = vec2(Df / (1.0 + Df), Db / (1.0 + Db));
  float n = float(textureSize(tvPsiTable, 0).x);
  return texture(tvPsiTable, (g * (n - 1.0) + 0.5) / n).r;
}

vec4 tvPartialPiece(vec3 cf, vec3 cb, float tf, float tb, float L)
{
  if (!(L > 0.0))
  {
    return vec4(0.0);
  }
  float Df = max(tf, 0.0) * L;
  float Db = max(tb, 0.0) * L;
  float zeta = exp(-0.5 * (Df + Db));
  float psi = clamp(tvPsiLookup(Df, Db), zeta, 1.0);
  return tvPieceFromPsi(cf, cb, Df, Db, psi);
}

// One piece between two nodes: closed-form psi (Exact) or psi from the table (Partial).
vec4 tvPiece(bool tablePsi, vec3 cf, vec3 cb, float tf, float tb, float L)
{
  if (tablePsi)
  {
    return tvPartialPiece(cf, cb, tf, tb, L);
  }
  return tvLinearPiece(cf, cb, tf, tb, L);
}

// Split at every node crossed, each piece by tvPiece. A segment crosses at most tvNumNodes
// nodes, so tvNumNodes + 1 pieces cover it; the loop is bounded by that (a transfer function
// resampled at 1024 points, as one in a non-RGB colour space is, crosses hundreds per segment).
vec4 tvIntegrateSplit(float sf, float sb, float L, bool tablePsi)
{
  vec4 acc = vec4(0.0);
  if (!(L > 0.0) || tvNumNodes <= 0)
  {
    return acc;
  }
  float ds = sb - sf;
  int i = tvFindInterval(sf);
  if (ds == 0.0)
  {
    vec4 v = tvAt(i, sf);
    return tvPiece(tablePsi, v.rgb, v.rgb, v.a, v.a, L);
  }
  float perScalar = L / abs(ds);
  int dir = ds > 0.0 ? 1 : -1;
  if (dir < 0 && i >= 0 && texelFetch(tvNodeScalar, i).r == sf)
  {
    i -= 1;
  }
  float s0 = sf;
  for (int k = 0; k <= tvNumNodes; ++k)
  {
    float edge;
    if (dir > 0)
    {
      edge = (i + 1 < tvNumNodes) ? min(texelFetch(tvNodeScalar, i + 1).r, sb) : sb;
    }
    else
    {
      edge = (i >= 0) ? max(texelFetch(tvNodeScalar, i).r, sb) : sb;
    }
    if (k == tvNumNodes)
    {
      edge = sb;
    }
    float pl = abs(edge - s0) * perScalar;
    if (pl > 0.0)
    {
      vec4 a = tvAt(i, s0);
      vec4 b = tvAt(i, edge);
      acc = tvCompositeFrontToBack(acc, tvPiece(tablePsi, a.rgb, b.rgb, a.a, b.a, pl));
    }
    if (edge == sb || acc.a > 0.9999)
    {
      break;
    }
    s0 = edge;
    i += dir;
  }
  return acc;
}

// Exact: the split with the closed-form psi; no table at all.
vec4 tvIntegrateExact(float sf, float sb, float L)
{
  return tvIntegrateSplit(sf, sb, L, false);
}

// Partial pre-integration (Moreland & Angel 2004): the same split, psi of each piece from the table.
vec4 tvIntegratePartial(float sf, float sb, float L)
{
  return tvIntegrateSplit(sf, sb, L, true);
}


vec4 tvIntegrate(float sf, float sb, float L)
{
  if (isnan(sf) || isnan(sb))
  {
    return vec4(0.0);
  }
  if (tvIntegrationMode == TV_INTEGRATION_PREINTEGRATED)
  {
    return tvIntegratePreIntegrated(sf, sb, L);
  }
  if (tvIntegrationMode == TV_INTEGRATION_PARTIAL_PREINTEGRATED)
  {
    return tvIntegratePartial(sf, sb, L);
  }
  if (tvIntegrationMode == TV_INTEGRATION_CONSTANT)
  {
    return tvIntegrateConstant(sf, sb, L);
  }
  return tvIntegrateExact(sf, sb, L);
}
