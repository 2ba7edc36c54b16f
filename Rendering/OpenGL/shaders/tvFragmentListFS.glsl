// TetraVolume cell projection of meshes whose tets overlap: the per-pixel fragment lists
// (shader storage buffers, GL 4.3), written by the projection pass (TV_FRAGMENT_LIST,
// tvAppendFragment) and read by the resolve pass (tvCellProjectionLayersFS.glsl). Every
// pixel's list is a linked list through tvPool from tvHeads[pixel] (0xffffffff: end). A
// fragment past the pool's capacity is counted but not stored; the mapper then grows the
// pool or draws the image in bands, and draws again.
const uint tvEndOfList = 0xffffffffu;
const uint tvBoundaryEntry = 1u; // entered through a boundary face (folded faces included)
const uint tvNearStart = 2u;     // entered before the near plane: the ray starts inside it
const uint tvCutExit = 4u;       // left at the far plane or the opaque scene, not by a face

struct tvFragment
{
  uint Next;    // the pixel's next fragment (tvEndOfList: none)
  int Tet;      // the tet
  int ExitTet;  // the tet across the face it leaves by (-1: boundary, or cut)
  uint Flags;   // tvBoundaryEntry, tvNearStart, tvCutExit
  float TIn;    // entry (0: the near plane), unclipped
  float TOut;   // exit, unclipped
  float Inside; // least barycentric coordinate at the near point (which tet holds it)
  float Pad;
  vec4 Color;   // premultiplied RGBA of the clipped segment
};

layout(std430, binding = 0) coherent buffer tvFragmentHeads
{
  uint tvHeads[];
};
layout(std430, binding = 1) buffer tvFragmentPool
{
  tvFragment tvPool[];
};
layout(std430, binding = 2) coherent buffer tvFragmentStats
{
  uint tvCount;    // fragments drawn (may exceed the capacity)
  uint tvMaxDepth; // the longest list the resolve pass met
  uint tvOrphans;  // fragments the resolve found in no layer (linked by distance instead)
  uint tvStatsPad;
};
uniform int tvPoolCapacity; // fragments the pool holds
uniform ivec2 tvBandX;      // the pixels drawn: [x0, x1) x [y0, y1)
uniform ivec2 tvBandY;
uniform int tvListWidth; // pixels per row of tvHeads

#ifdef TV_FRAGMENT_LIST
void tvAppendFragment(int tet, int entryFace, int exitFace, float tIn, float tOut, vec4 lambda,
  vec4 color)
{
  ivec2 px = ivec2(gl_FragCoord.xy);
  if (px.x < tvBandX.x || px.x >= tvBandX.y || px.y < tvBandY.x || px.y >= tvBandY.y)
  {
    return;
  }
  uint i = atomicAdd(tvCount, 1u);
  if (i >= uint(tvPoolCapacity))
  {
    return;
  }
  ivec4 nb = texelFetch(tvNeighbors, tet);
  uint flags = entryFace < 0 ? tvNearStart : (nb[entryFace] < 0 ? tvBoundaryEntry : 0u);
  flags |= exitFace < 0 ? tvCutExit : 0u;
  tvPool[i].Tet = tet;
  tvPool[i].ExitTet = exitFace < 0 ? -1 : nb[exitFace];
  tvPool[i].Flags = flags;
  tvPool[i].TIn = tIn;
  tvPool[i].TOut = tOut;
  tvPool[i].Inside = min(min(lambda.x, lambda.y), min(lambda.z, lambda.w));
  tvPool[i].Pad = 0.0;
  tvPool[i].Color = color;
  tvPool[i].Next = atomicExchange(tvHeads[px.y * tvListWidth + px.x], i);
}
#endif
