//VTK::System::Dec
// TetraVolume CPU ray casting: the caster's float image (premultiplied RGBA) onto the
// renderer's viewport, blended "over" (ONE, ONE_MINUS_SRC_ALPHA). At the viewport's
// resolution texCoord is a texel centre, so the linear filter returns the texel itself; at a
// reduced resolution (ImageSampleDistance > 1) it interpolates the image.
uniform sampler2D tvColor;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  gl_FragData[0] = texture(tvColor, texCoord);
}
