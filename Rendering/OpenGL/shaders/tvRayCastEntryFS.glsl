//VTK::System::Dec
// TetraVolume ray casting: where each pixel's ray starts (Weiler et al. 2003, step 1), and
// the depth peeling of boundary faces for non-convex meshes.
//
// Entry pass (tvPeel == 0): every boundary face is drawn, both orientations; the depth test
// keeps the nearest crossing with t >= 0. A front face (the ray enters the mesh) starts an
// ordinary walk; a back face nearest means the pixel's near-plane point is inside the mesh
// (camera inside, or the near plane cutting the mesh), and the walk first goes backwards
// from that face to the tet that holds t = 0.
// Peel pass (tvPeel == 1): only front faces, only for pixels whose last walk left the mesh
// (state status TV_WALK_LEFT_MESH), and only crossings strictly behind that exit; the nearest is kept.
// Peel in entry order (tvOverlaps == 1, a mesh whose tets may overlap): the front faces after
// the last layer's entry (t, tet) in lexicographic order, so that a layer that starts inside
// another one's span (overlapping tets, interpenetrating parts) is walked too. Depth is t
// itself there (exact in a 32F depth buffer; the draw order, ascending tet, breaks ties).
// Output: (t, tet, face + 4 if back face, 0); depth t / (1 + t) (monotone in t, t >= 0).
//TV::Mesh
//TV::RayCommon
uniform int tvPeel;
uniform int tvOverlaps;
uniform sampler2D tvStateIn;
flat in int vFaceCode;
//VTK::Output::Dec

void main()
{
  tvSetupRay(gl_FragCoord.xy);
  int tet = vFaceCode / 4;
  int f = vFaceCode - 4 * tet;
  ivec4 ids;
  vec4 p[4];
  tvLoadTet(tet, ids, p);
  tvFace F = tvMakeFace(ids, p, f);
  float dn;
  float t = tvFaceCrossing(F, dn);
  if (dn == 0.0 || !(t >= 0.0) || isinf(t))
  {
    discard;
  }
  bool back = dn > 0.0;
  if (tvPeel != 0)
  {
    // Strictly behind the exit; or at the exit itself when this layer's walk advanced (a
    // crack: a boundary face that coincides with another one, as between blocks that do
    // not share their points, or non-conforming splits). A layer that did not advance
    // needs a strictly later face, so peeling always terminates.
    vec4 st = texelFetch(tvStateIn, ivec2(gl_FragCoord.xy), 0);
    if (tvOverlaps != 0)
    {
      if (back || st.y != float(TV_WALK_LEFT_MESH) || !(t > st.w || (t == st.w && float(tet) > st.z)))
      {
        discard;
      }
    }
    else
    {
      float eps = 1e-6 * max(1.0, abs(st.x));
      bool advanced = st.x - st.w > eps;
      if (back || st.y != float(TV_WALK_LEFT_MESH) || !(t > st.x || (advanced && t >= st.x - eps)))
      {
        discard;
      }
    }
  }
  gl_FragData[0] = vec4(t, float(tet), float(f) + (back ? 4.0 : 0.0), 0.0);
  gl_FragDepth = tvOverlaps != 0 ? min(t, 1.0) : t / (1.0 + t);
}
