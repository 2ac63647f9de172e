#ifndef TRIVIEW_CROWD_FADE_H
#define TRIVIEW_CROWD_FADE_H
/* The crossfade on the crowd's compute passes (CROSSFADE 1): a character in the band about
 * the geometry bound is in both lists, and each pixel is drawn by its impostor or by its
 * geometry as common/crossfade.h picks, so the two never meet in one pixel. */
#include "common/crossfade.h"

/* A character's impostor share of TV_FADE_LEVELS while it crossfades, else 0. */
inline uint crowd_fade_share(uchar tier_byte) {
  return TRIVIEW_TIER_OF(tier_byte) == CROWD_TIER_CROSSFADE ? (uint)TRIVIEW_FADE_SHARE(tier_byte) : 0u;
}

/* The lanes (rows `rows` of column px) where crossfading character `id`, whose impostor has
 * `share`, draws its impostor: -1, else 0. */
inline int8 crowd_fade_impostor_lanes(__constant CrowdFrame* f, uint id, uint share, int px, float8 rows) {
  float row[8];
  int far[8];
  vstore8(rows, 0, row);
  for (int k = 0; k < 8; ++k)
    far[k] = tv_fade_far((uint)px, (uint)row[k], id, (uint)f->frame_index, share) ? -1 : 0;
  return vload8(0, far);
}

#endif
