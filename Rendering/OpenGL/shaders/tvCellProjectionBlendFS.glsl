//VTK::System::Dec
// TetraVolume cell projection, blend modes other than composite: each pixel's accumulator,
// as the projection pass left it (tvBlendFragment in tvCellProjectionFS.glsl: MAX of
// (s_max, -s_min, met) or ADD of (int tau n dt, L)), mapped to its premultiplied colour by
// tvBlendResolve (tvBlendModeFunctions.glsl, the mirror of tvBlendModes.h). A pixel whose
// ray met no volume stays transparent.
//TV::Integration
//TV::BlendModes
uniform sampler2D tvAccumulator;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  vec4 a = texelFetch(tvAccumulator, ivec2(texCoord * vec2(textureSize(tvAccumulator, 0))), 0);
#if TV_BLEND_MODE == TV_BLEND_MAXIMUM || TV_BLEND_MODE == TV_BLEND_MINIMUM
  vec4 acc = vec4(a.x, -a.y, 0.0, a.z > 0.0 ? 1.0 : 0.0);
#else
  vec4 acc = vec4(0.0, 0.0, a.x, a.y);
#endif
  gl_FragData[0] = tvBlendResolve(acc);
}
