//VTK::System::Dec
// TetraVolume: one triangle, corners (-1, -1), (1, -1), (-1, 1) in clip space, drawn with a
// viewport three times the target's size so that it covers the target with no edge through
// it and needs no clipping (no vertex attributes: gl_VertexID gives the corners). Every block
// of pixels a rasterizer shades together is then covered whole: llvmpipe mishandles the
// layers' resolve (tvCellProjectionLayersFS) in blocks that a triangle's edge cuts.
void main()
{
  vec2 p = vec2(float((gl_VertexID & 1) << 1), float(gl_VertexID & 2));
  gl_Position = vec4(p - 1.0, 0.0, 1.0);
}
