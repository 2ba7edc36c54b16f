// TetraVolume clipping planes (tvClipPlanes.h, docs/design.md section 10): plane k keeps the
// points x with dot(tvClipPlanes[k].xyz, x) + tvClipPlanes[k].w >= 0 (its normal points to
// the kept side, VTK's convention), in the frame of the pass's rays. The kept part of a ray is
// one interval (an intersection of half-spaces is convex). TV_MAX_CLIP_PLANES is defined
// from tv::clip::MaxPlanes when the shader is composed.
uniform int tvClipCount;
uniform vec4 tvClipPlanes[TV_MAX_CLIP_PLANES];

// Intersect [t0, t1] with the kept interval of the ray o + t d; false when nothing is kept.
bool tvClipRay(vec3 o, vec3 d, inout float t0, inout float t1)
{
  for (int k = 0; k < tvClipCount; ++k)
  {
    vec4 p = tvClipPlanes[k];
    float a = dot(p.xyz, o) + p.w;
    float b = dot(p.xyz, d);
    if (b > 0.0)
    {
      t0 = max(t0, -a / b);
    }
    else if (b < 0.0)
    {
      t1 = min(t1, -a / b);
    }
    else if (a < 0.0)
    {
      return false; // parallel to the plane, on its clipped side
    }
  }
  return t1 > t0;
}
