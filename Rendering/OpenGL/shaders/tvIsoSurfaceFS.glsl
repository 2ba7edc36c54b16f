// TetraVolume isosurfaces inside one ray segment (compiled, only when the isosurfaces are
// on, into the cell projection's fragment shader, per fragment, and into the ray caster's
// walk, per step).
// GLSL mirror of Rendering/Core/tvIsoSurface.h (tv::iso::ShadeSurface,
// tv::iso::IntegrateWithSurfaces), which the exact reference uses: the two must match.
// Needs tvIntegrate and tvCompositeFrontToBack (tvIntegration.glsl); TV_MAX_ISOSURFACES is
// tv::iso::MaxSurfaces (tvModes.h). With the volume shaded (TV_SHADING, tvShadingFS.glsl,
// included before this) the volume between the surfaces is lit as the reference lights it.
#define TV_ISOSURFACES 1
uniform int tvNumIso;                          // isovalues in use
uniform float tvIsoValues[TV_MAX_ISOSURFACES]; // increasing
uniform vec4 tvIsoColors[TV_MAX_ISOSURFACES];  // colour at the value (rgb), opacity (a)
uniform int tvIsoOnly;                         // 1: the surfaces without the volume
uniform int tvIsoShade;                        // 1: headlight shading
uniform vec4 tvIsoLight;                       // ambient, diffuse, specular, specular power

// Headlight, two-sided: rgb = clamp(c (Ka + Kd k) + Ks k^p, 0, 1), k = |n . d| / |n| |d|.
vec3 tvIsoShadeColor(vec3 c, float k)
{
  if (tvIsoShade == 0)
  {
    return c;
  }
  float spec = k > 0.0 ? pow(k, tvIsoLight.w) : 0.0;
  return clamp(c * (tvIsoLight.x + tvIsoLight.y * k) + vec3(tvIsoLight.z * spec), 0.0, 1.0);
}

// The piece of the segment (sf -> sb) from scalar a to b over length l: the volume, shaded
// with the normals the caller set (tvShadeBegin) when TV_SHADING is on.
vec4 tvIsoVolume(float sf, float sb, float a, float b, float l)
{
#ifdef TV_SHADING
  return tvShadedVolume(sf, sb, a, b, l);
#else
  return tvIntegrate(a, b, l);
#endif
}

bool tvIsoCrosses(float sf, float sb, float v)
{
  return (sf < v && sb >= v) || (sf > v && sb <= v);
}

// The segment (sf, sb, L) with the surfaces it crosses, front to back, premultiplied.
// tHit: distance from the front of the first opaque surface, -1 when none.
vec4 tvIntegrateWithSurfaces(float sf, float sb, float L, float k, out float tHit)
{
  tHit = -1.0;
  vec4 acc = vec4(0.0);
  if (isnan(sf) || isnan(sb))
  {
    return acc;
  }
  float ds = sb - sf;
  bool up = ds > 0.0;
  float s0 = sf, t0 = 0.0;
  for (int j = 0; j < TV_MAX_ISOSURFACES; ++j)
  {
    if (j >= tvNumIso)
    {
      break;
    }
    int i = up ? j : tvNumIso - 1 - j;
    float v = tvIsoValues[i];
    if (!tvIsoCrosses(sf, sb, v))
    {
      continue;
    }
    float t = min(max((v - sf) / ds * L, t0), L);
    if (tvIsoOnly == 0 && t > t0)
    {
      acc = tvCompositeFrontToBack(acc, tvIsoVolume(sf, sb, s0, v, t - t0));
    }
    vec4 c = tvIsoColors[i];
    acc = tvCompositeFrontToBack(acc, vec4(tvIsoShadeColor(c.rgb, k) * c.a, c.a));
    if (c.a >= 1.0)
    {
      tHit = t;
      return acc;
    }
    s0 = v;
    t0 = t;
  }
  if (tvIsoOnly == 0 && L > t0)
  {
    acc = tvCompositeFrontToBack(acc, tvIsoVolume(sf, sb, s0, sb, L - t0));
  }
  return acc;
}
