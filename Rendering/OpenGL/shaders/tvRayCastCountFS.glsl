//VTK::System::Dec
// TetraVolume ray casting: keeps the pixels whose walk hit the step bound or got lost
// (state status TV_WALK_STEP_BOUND or TV_WALK_LOST), or, with tvLayersAbove >= 0 (walks that
// found their layers in the BVH), the pixels whose ray walked more than tvLayersAbove layers;
// the mapper counts them with an occlusion query.
uniform sampler2D tvStateIn;
uniform int tvLayersAbove;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  vec4 st = texelFetch(tvStateIn, ivec2(texCoord * vec2(textureSize(tvStateIn, 0))), 0);
  bool broken = st.y == float(TV_WALK_STEP_BOUND) || st.y == float(TV_WALK_LOST);
  if (tvLayersAbove >= 0 ? !(st.z > float(tvLayersAbove)) : !broken)
  {
    discard;
  }
  gl_FragData[0] = vec4(0.0);
}
