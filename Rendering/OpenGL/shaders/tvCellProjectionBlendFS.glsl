//VTK::System::Dec
// TetraVolume cell projection: the float image (premultiplied RGBA) onto the window,
// blended "over" by the mapper (ONE, ONE_MINUS_SRC_ALPHA). The quad covers the renderer's
// viewport; texCoord (vtkOpenGLQuadHelper) lands on texel centres.
uniform sampler2D tvColor;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  gl_FragData[0] = texture(tvColor, texCoord);
}
