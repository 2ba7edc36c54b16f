//VTK::System::Dec
// TetraVolume: a mapper's float image (premultiplied RGBA) onto the renderer's viewport,
// blended "over" (ONE, ONE_MINUS_SRC_ALPHA) by tvOpenGLImageComposite. texCoord
// (vtkOpenGLQuadHelper) lands on texel centres at the viewport's resolution; at a reduced
// resolution the texture's filter decides: nearest for the GPU mappers' targets (each pixel
// takes the texel it falls in), linear for the CPU ray caster's image (interpolated).
uniform sampler2D tvColor;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  gl_FragData[0] = texture(tvColor, texCoord);
}
