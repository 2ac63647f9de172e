/* Crowd pass 5, the bins: the billboards not small (crowd_billboards.cl counted them per
 * tile) put into the bins of the tiles they touch, each set up once for the tile pass
 * (crowd_tiles.cl). Build options: crowd_options.h. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_tiling.h"
#include "crowd/crowd_billboard_views.h"
#include "crowd/crowd_fade.h"

/* Each tile's first entry in the bins and first record of the billboards whose first tile it
 * is (exclusive scans of the two counts: offsets[t] and offsets[tiles + 2 + t], the totals in
 * offsets[tiles] and offsets[tiles + 1]), and the counts back to 0 to count what is placed:
 * a thousand or so tiles, one work-item. */
__kernel void crowd_bin_offsets(const int tiles, __global uint* tile_counts, __global uint* offsets) {
  if (get_global_id(0) != 0) return;
  uint entries = 0, records = 0;
  for (int t = 0; t < tiles; ++t) {
    offsets[t] = entries;
    offsets[tiles + 2 + t] = records;
    entries += tile_counts[t];
    records += tile_counts[tiles + t];
    tile_counts[t] = 0;
    tile_counts[tiles + t] = 0;
  }
  offsets[tiles] = entries;
  offsets[tiles + 1] = records;
}

/* Every impostor not small set up once in a record of `binned` (among those of its first
 * tile), and the record's place put into the bin of each tile its rectangle touches, its
 * rectangle beside it in `bin_rects` (so that a block tests eight entries at once). The
 * order of the records and within a bin is the order the atomics ran in; nothing depends on
 * it (see crowd_tiles). */
__kernel void crowd_bin_fill(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                             __global const int* list, __global const uchar* tiers,
                             __global const uint* views, __global const float2* stack_v,
                             __global const uint* offsets, __global uint* placed,
                             __global CrowdBinned* binned, __global int* bins, __global uint2* bin_rects) {
  const int k = get_global_id(0);
  if (k >= f->impostor_count) return;
  const int id = list[k];
  const int4 rect = billboard_rect(views, id);
  if (rect.x > rect.y || small_billboard(rect)) return;
  const int tiles_x = crowd_tiles_x(f), tiles = crowd_tile_count(f);
  const int first = first_tile(rect, tiles_x);
  const int place = (int)(offsets[tiles + 2 + first] + atomic_inc(placed + tiles + first));
  const uint2 rect_words = (uint2)(views[3 * id + 1], views[3 * id + 2]);
  for (int ty = rect.z / CROWD_TILE; ty <= rect.w / CROWD_TILE; ++ty)
    for (int tx = rect.x / CROWD_TILE; tx <= rect.y / CROWD_TILE; ++tx) {
      const int t = ty * tiles_x + tx;
      const uint entry = offsets[t] + atomic_inc(placed + t);
      bins[entry] = place;
      bin_rects[entry] = rect_words;
    }
  uint pose;
  const CrowdSpans s = billboard_spans_of(f, characters, views, stack_v, (uint)id, &pose);
#if CROSSFADE
  const uint fade_share = crowd_fade_share(tiers[id]);
#else
  const uint fade_share = 0u;
#endif
  binned[place] = (CrowdBinned){(uint)id,    pose,         s.den0.s0,    s.den_x.s0, s.den_y.s0,
                                s.along0.s0, s.along_x.s0, s.along_y.s0, s.k.s0,     s.u0.s0,
                                s.v1.s0,     s.v_scale.s0, s.origin.s0,  fade_share, {0, 0}};
}
