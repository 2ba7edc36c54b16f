//VTK::System::Dec
// TetraVolume ray casting with isosurfaces: the window depth of the opaque surface a ray
// ended at (state status TV_WALK_SURFACE, its depth in the state's last channel) into the
// window's depth buffer. Drawn after the colour blend with colour writes off and the depth
// test on (GL_LESS); the other pixels are discarded and keep their depth.
uniform sampler2D tvStateIn;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  vec4 st = texture(tvStateIn, texCoord);
  if (st.y != float(TV_WALK_SURFACE))
  {
    discard;
  }
  gl_FragDepth = st.w;
  gl_FragData[0] = vec4(0.0);
}
