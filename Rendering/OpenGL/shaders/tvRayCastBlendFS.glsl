//VTK::System::Dec
// TetraVolume ray casting: the float image (premultiplied RGBA) onto the window, blended
// "over" by the mapper (ONE, ONE_MINUS_SRC_ALPHA).
uniform sampler2D tvColor;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  gl_FragData[0] = texelFetch(tvColor, ivec2(texCoord * vec2(textureSize(tvColor, 0))), 0);
}
