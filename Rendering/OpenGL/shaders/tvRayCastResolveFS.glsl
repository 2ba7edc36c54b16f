//VTK::System::Dec
// TetraVolume ray casting, blend modes other than composite: after the walk, the accumulator
// of each pixel (tvBlendModeFunctions.glsl) mapped to its premultiplied colour; the state and
// statistics are passed on.
//TV::Integration
//TV::BlendModes
uniform sampler2D tvColorIn;
uniform sampler2D tvStateIn;
uniform sampler2D tvStatsIn;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  ivec2 px = ivec2(texCoord * vec2(textureSize(tvColorIn, 0)));
  gl_FragData[0] = tvBlendResolve(texelFetch(tvColorIn, px, 0));
  gl_FragData[1] = texelFetch(tvStateIn, px, 0);
  gl_FragData[2] = texelFetch(tvStatsIn, px, 0);
}
