//VTK::System::Dec
// TetraVolume ray casting: keeps the pixels whose walk hit the step bound or got lost
// (state status >= 2); the mapper counts them with an occlusion query.
uniform sampler2D tvStateIn;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  if (texelFetch(tvStateIn, ivec2(texCoord * vec2(textureSize(tvStateIn, 0))), 0).y < 2.0)
  {
    discard;
  }
  gl_FragData[0] = vec4(0.0);
}
