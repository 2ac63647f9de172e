#ifndef TRIVIEW_CROWD_VISIBILITY_H
#define TRIVIEW_CROWD_VISIBILITY_H
/* The visibility buffer's entries: near triangles and small billboards are rasterized into it,
 * per pixel a (depth, id) pair, the smallest winning, so the image never depends on the order
 * work-items run in. With 64-bit atomics (DEPTH_PASS 0) it is one atom_min of depth
 * bits << 32 | id (the pair's two 32-bit words, id first, as a little-endian ulong). Without
 * them those rasterizers run twice: DEPTH_PASS 1 takes the minimum depth, DEPTH_PASS 2 the
 * minimum id among fragments at exactly that depth: the same pair. The tile pass reads the
 * pairs and orders its own fragments the same way, without atomics. Included by
 * crowd_billboards.cl, crowd_geometry.cl and crowd_tiles.cl. */
#include "crowd/crowd_options.h"
#if DEPTH_PASS == 0
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable
#pragma OPENCL EXTENSION cl_khr_int64_extended_atomics : enable
#endif
#include "crowd/crowd_shared.h"

/* A billboard's entry in the visibility buffer, and the id its fragments are ordered by: its
 * id shifted up by CROWD_TEXEL_BITS, a small billboard's texel within its cell below. Where the
 * host finds ids and texels fit in 31 bits it sets the bits (2 log2 cell), and the tiles read a
 * small billboard's texel there instead of setting the billboard up again; 0 keeps plain ids.
 * Fragments still order by depth, then id (the texel of one billboard's pixel is one). */
#ifndef CROWD_TEXEL_BITS
#define CROWD_TEXEL_BITS 0
#endif

inline void visibility_write(__global uint* visibility, int pixel, float depth, uint id) {
  const uint d = as_uint(depth); /* depth > 0: its bits order as the floats do */
  /* A pixel's depth only ever falls, so a fragment behind the depth read here (however
   * stale) is behind the final one too: it skips the locked read-modify-write, most of an
   * occluded fragment's cost on a CPU. One 32-bit read, which cannot tear. */
  if (d > visibility[2 * pixel + 1]) return;
#if DEPTH_PASS == 0
  atom_min((volatile __global ulong*)visibility + pixel, ((ulong)d << 32) | (ulong)id);
#elif DEPTH_PASS == 1
  atomic_min(visibility + 2 * pixel + 1, d);
#else
  if (visibility[2 * pixel + 1] == d) atomic_min(visibility + 2 * pixel, id);
#endif
}

/* The pass that shades a pixel (the tile pass, or the triangles' shade walk) also
 * clears it for the next frame: its cache line is already at hand, where a separate clear
 * would stream the whole buffer once more. */
inline void visibility_clear(__global uint* visibility, int pixel) {
  vstore2((uint2)(CROWD_NO_HIT), pixel, visibility);
}

/* A small billboard's fragment as the visibility buffer keeps it: id `id`, the texel `t`
 * within its cell (see CROWD_TEXEL_BITS). */
inline uint small_billboard_key(uint id, int t) {
#if CROWD_TEXEL_BITS
  return id << CROWD_TEXEL_BITS | (uint)t;
#else
  return id;
#endif
}

#endif
