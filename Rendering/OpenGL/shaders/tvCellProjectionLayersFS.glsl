//VTK::System::Dec
// TetraVolume cell projection of meshes whose tets overlap, resolve pass: each pixel's
// fragment list (tvFragmentListFS.glsl) is rebuilt into the layers of the reference's walk
// (vtkTetraReferenceRenderer, tvWalk.h): a layer starts at a fragment entered through a
// boundary face (folded faces count as boundary) and goes on, face to face, to the fragment
// of the tet across each exit face. Layers are composited in the order the ray enters them
// ((entry, tet id) lexicographic), each front to back. A ray that starts inside the mesh
// starts, as the reference does, in the tet that holds the near point best (largest least
// barycentric coordinate); the other tets entered before the near plane, and their layers,
// are left out, as the reference leaves them. Where a link is missing (the ray through an
// edge or a vertex, or through a flat tet, which is not drawn) the layer goes on with the
// unlinked fragment that starts where it stopped; a fragment still in no layer then starts
// one of its own, and is counted (tvOrphans). At most TV_MAX_FRAGMENTS fragments a pixel:
// the longest list is recorded (tvMaxDepth), and the mapper resolves again with a larger
// bound when one was longer.
//TV::FragmentList
//VTK::Output::Dec

void main()
{
  ivec2 px = ivec2(gl_FragCoord.xy);
  uint node[TV_MAX_FRAGMENTS]; // the pixel's fragments, sorted by (TIn, Tet)
  float key[TV_MAX_FRAGMENTS]; // their TIn
  int tetOf[TV_MAX_FRAGMENTS]; // their Tet
  int used[TV_MAX_FRAGMENTS];  // 1: in a layer already
  int n = 0;
  // Gather, sorted by (TIn, Tet) (insertion: the lists are short).
  uint total = 0u;
  for (uint i = tvHeads[px.y * tvListWidth + px.x]; i != tvEndOfList; i = tvPool[i].Next)
  {
    ++total;
    if (n >= TV_MAX_FRAGMENTS)
    {
      continue;
    }
    float ki = tvPool[i].TIn;
    int ti = tvPool[i].Tet;
    int k = n;
    while (k > 0 && (key[k - 1] > ki || (key[k - 1] == ki && tetOf[k - 1] > ti)))
    {
      node[k] = node[k - 1];
      key[k] = key[k - 1];
      tetOf[k] = tetOf[k - 1];
      --k;
    }
    node[k] = i;
    key[k] = ki;
    tetOf[k] = ti;
    used[n] = 0;
    ++n;
  }
  if (total > 0u)
  {
    atomicMax(tvMaxDepth, total);
  }
  // The near start: the tet that holds the near point best.
  int near = -1;
  float inside = 0.0;
  for (int k = 0; k < n; ++k)
  {
    uint flags = tvPool[node[k]].Flags;
    float in_k = tvPool[node[k]].Inside;
    if ((flags & tvNearStart) != 0u && (near < 0 || in_k > inside))
    {
      near = k;
      inside = in_k;
    }
  }
  vec4 acc = vec4(0.0);
  uint orphans = 0u;
  for (int layers = 0; layers < n; ++layers)
  {
    // The next layer's start: the near start; then the other tets entered before the near
    // plane, whose layers the reference leaves out (not drawn); then the first unused
    // fragment in entry order (an orphan unless it was entered through the boundary).
    int cur = -1;
    bool draw = true;
    if (near >= 0 && used[near] == 0)
    {
      cur = near;
    }
    for (int k = 0; cur < 0 && k < n; ++k)
    {
      if (used[k] == 0 && (tvPool[node[k]].Flags & tvNearStart) != 0u)
      {
        cur = k;
        draw = false;
      }
    }
    for (int k = 0; cur < 0 && k < n; ++k)
    {
      if (used[k] == 0)
      {
        cur = k;
        orphans += (tvPool[node[k]].Flags & tvBoundaryEntry) == 0u ? 1u : 0u;
      }
    }
    if (cur < 0)
    {
      break;
    }
    // The layer, face to face.
    while (cur >= 0)
    {
      used[cur] = 1;
      tvFragment f = tvPool[node[cur]];
      if (draw)
      {
        acc += (1.0 - acc.a) * f.Color;
      }
      int next = -1;
      if (f.ExitTet >= 0)
      {
        // The exit's neighbour, searched after this fragment first.
        for (int j = 0; j < n && next < 0; ++j)
        {
          int k = cur + 1 + j;
          k = k < n ? k : k - n;
          if (tetOf[k] == f.ExitTet && used[k] == 0)
          {
            next = k;
          }
        }
        // None (an edge, a vertex or a flat tet in between): the unlinked fragment that
        // starts where this one stops.
        float bestD = 1e-5 * (abs(f.TOut) + 1.0);
        bool linked = next >= 0;
        for (int k = 0; !linked && k < n; ++k)
        {
          uint fk = tvPool[node[k]].Flags;
          float dk = abs(key[k] - f.TOut);
          if (used[k] == 0 && (fk & (tvBoundaryEntry | tvNearStart)) == 0u && dk <= bestD)
          {
            next = k;
            bestD = dk;
          }
        }
      }
      cur = next;
    }
  }
  if (orphans > 0u)
  {
    atomicAdd(tvOrphans, orphans);
  }
  gl_FragData[0] = acc;
}
