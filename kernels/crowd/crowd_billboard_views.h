#ifndef TRIVIEW_CROWD_BILLBOARD_VIEWS_H
#define TRIVIEW_CROWD_BILLBOARD_VIEWS_H
/* A billboard's entry in `views`, as the billboard pass keeps it for the bins and the tiles:
 * its view word (atlas cell and stack) and its screen rectangle's two words; and its plane
 * crossing set up again from them. Included by crowd_billboards.cl, crowd_bins.cl and
 * crowd_tiles.cl. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_billboard.h"

/* A billboard's view as the passes keep it: its atlas cell in the low 24 bits (an atlas has at
 * most 2^24 cells, see check_atlas_parameters) and its stack in the high 8, so that no pass
 * divides to find the stack's rows (three integer divisions were a fifth of a small
 * billboard's set-up in the tiles). */
inline uint view_word(int cell, int stack) { return (uint)cell | (uint)stack << 24; }
#define VIEW_CELL(view) ((view)&0xffffffu)

/* The plane crossings of character id's quads at (x, z) with normals (nx, 0, nz) showing the
 * view `view` (view_word), in lanes. */
inline CrowdSpans cell_spans(__constant CrowdFrame* f, __global const float2* stack_v, uint id, uint view,
                             float8 x, float8 z, float8 nx, float8 nz) {
  const float2 v = stack_v[view >> 24]; /* the stack's rows */
  CrowdSpans s = crowd_billboard_spans(f, x, z, nx, nz, (float8)(v.x), (float8)(v.y),
                                       (int8)(crowd_cell_origin(f, (int)VIEW_CELL(view))));
#if CROWD_SCALE
  crowd_scale_spans(&s, crowd_scales_of(f, (uint8)(id)));
#endif
  return s;
}

/* A screen rectangle (x0, x1, y0, y1) from its two words, x0 | x1 << 16 and y0 | y1 << 16. */
inline int4 unpack_rect(uint x, uint y) { return (int4)(x & 0xffffu, x >> 16, y & 0xffffu, y >> 16); }

/* A billboard's screen rectangle as crowd_billboards keeps it. */
inline int4 billboard_rect(__global const uint* views, int id) {
  return unpack_rect(views[3 * id + 1], views[3 * id + 2]);
}

/* Billboard `id`'s plane crossing (one billboard in every lane, as every pass sees it), from
 * its character and the view its set-up kept; its pose in *pose. */
inline CrowdSpans billboard_spans_of(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                     __global const uint* views, __global const float2* stack_v, uint id,
                                     uint* pose) {
  const CrowdCharacter ch = characters[id];
  const float8 x = (float8)(ch.x), z = (float8)(ch.z);
  float8 nx, nz;
  crowd_billboard_normals(f, x, z, (uint8)(ch.pose), &nx, &nz);
  *pose = ch.pose;
  return cell_spans(f, stack_v, id, views[3 * id], x, z, nx, nz);
}

#endif
