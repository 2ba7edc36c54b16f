//VTK::System::Dec
// TetraVolume cell projection: the depth of the nearest opaque isosurface (the float
// target's second attachment, 1 where none) into the window's depth buffer. Drawn after
// the colour blend with colour writes off and the depth test on (GL_LESS); pixels that
// hit no opaque surface are discarded and keep their depth.
uniform sampler2D tvIsoDepth;
in vec2 texCoord;
//VTK::Output::Dec

void main()
{
  float d = texture(tvIsoDepth, texCoord).r;
  if (d >= 1.0)
  {
    discard;
  }
  gl_FragDepth = d;
  gl_FragData[0] = vec4(0.0);
}
