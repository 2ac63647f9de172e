/* Crowd pass 4: expansion by stream compaction. The tiers of detail selection become two
 * dense lists in one buffer of `capacity` entries, in ascending character order: impostors
 * from the front, geometry from the back (entry capacity - 1 - k is the k-th); a crossfading
 * character is in both, so the buffer then holds twice the crowd. A prefix sum over blocks of
 * CROWD_BLOCK characters gives each block its place: count per block, scan the counts,
 * scatter. Only the totals are ever read by the host: impostors, geometry, crossfading. */
#include "crowd/crowd_shared.h"

/* Whether a tier byte puts its character in the impostor list, and in the geometry list. */
inline uint in_impostors(uchar t) {
  return TRIVIEW_TIER_OF(t) == CROWD_TIER_IMPOSTOR || TRIVIEW_TIER_OF(t) == CROWD_TIER_CROSSFADE;
}
inline uint in_geometry(uchar t) {
  return TRIVIEW_TIER_OF(t) == CROWD_TIER_GEOMETRY || TRIVIEW_TIER_OF(t) == CROWD_TIER_CROSSFADE;
}

__kernel void crowd_block_counts(const int count, __global const uchar* tier, __global uint* block_counts) {
  const int b = get_global_id(0);
  const int first = b * CROWD_BLOCK, last = min(count, first + CROWD_BLOCK);
  if (first >= count) return;
  uint impostors = 0, geometry = 0, fading = 0;
  for (int i = first; i < last; ++i) {
    const uchar t = tier[i];
    impostors += in_impostors(t);
    geometry += in_geometry(t);
    fading += TRIVIEW_TIER_OF(t) == CROWD_TIER_CROSSFADE;
  }
  block_counts[3 * b] = impostors;
  block_counts[3 * b + 1] = geometry;
  block_counts[3 * b + 2] = fading;
}

/* Exclusive scan of the per-block counts in place, and the totals: a few thousand entries,
 * one work-item. */
__kernel void crowd_scan_blocks(const int blocks, __global uint* block_counts, __global uint* totals) {
  if (get_global_id(0) != 0) return;
  uint sums[3] = {0, 0, 0};
  for (int b = 0; b < blocks; ++b)
    for (int k = 0; k < 3; ++k) {
      const uint c = block_counts[3 * b + k];
      block_counts[3 * b + k] = sums[k];
      sums[k] += c;
    }
  for (int k = 0; k < 3; ++k) totals[k] = sums[k];
}

__kernel void crowd_expand(const int count, const int capacity, __global const uchar* tier,
                           __global const uint* block_offsets, __global int* list) {
  const int b = get_global_id(0);
  const int first = b * CROWD_BLOCK, last = min(count, first + CROWD_BLOCK);
  if (first >= count) return;
  uint impostor = block_offsets[3 * b], geometry = block_offsets[3 * b + 1];
  for (int i = first; i < last; ++i) {
    const uchar t = tier[i];
    if (in_impostors(t)) list[impostor++] = i;
    if (in_geometry(t)) list[capacity - 1 - (int)(geometry++)] = i;
  }
}
