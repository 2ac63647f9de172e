/* Crowd pass 5, the tiles: the billboards not small, binned to screen tiles (crowd_bins.cl),
 * rasterized tile by tile, and every pixel shaded at once: a billboard's texel, a near
 * triangle's attributes (from its id), or ground or sky. The visibility buffer's fragments
 * (crowd_visibility.h) compete in the same (depth, id) order, without atomics. Build options:
 * crowd_options.h. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_billboard.h"
#include "crowd/crowd_lanes.h"
#include "crowd/crowd_visibility.h"
#include "crowd/crowd_tiling.h"
#include "crowd/crowd_billboard_views.h"
#include "crowd/crowd_fade.h"
#include "crowd/crowd_ground.h"
#include "crowd/crowd_shading.h"
#include "crowd/crowd_outputs.h"
#include "crowd/crowd_geometry_shading.h"

/* ---- rasterizing: the binned billboards and the visibility buffer's fragments ---- */

/* A binned billboard's plane crossing, in every lane. */
inline CrowdSpans binned_spans(const CrowdBinned* b) {
  return (CrowdSpans){(float8)(b->den0),    (float8)(b->den_x),   (float8)(b->den_y), (float8)(b->along0),
                      (float8)(b->along_x), (float8)(b->along_y), (float8)(b->k),     (float8)(b->u0),
                      (float8)(b->v1),      (float8)(b->v_scale), (int8)(b->origin)};
}

/* Where eight texels t are opaque (-1; 0 where t < 0). A column of pixels mostly sees one
 * column of its cell, whose bits share a word: then one load, not a gather. */
inline int8 opaque_texels(__global const uint* opaque, int8 t) {
  const int8 w = max(t, 0) >> 5;
  const uint8 bits = lanes_all(w == (int8)(w.s0)) ? (uint8)(opaque[w.s0]) : gather_uint8(opaque, w);
  return (t >= 0) & (((bits >> as_uint8(t & 31)) & 1u) != 0u);
}

#if CROWD_TEXEL_BITS
/* The texels and poses of the lanes `redo` of a column that small billboards won, from their
 * keys in the visibility buffer (small_billboard_key): the texel within the cell is there, the
 * cell in the view the billboard pass kept. No set-up, and no loop over the billboards. */
inline void resolve_small_billboards(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                     __global const uint* views, int8 redo, uint8 key, int8* texel,
                                     uint8* pose) {
  if (!lanes_any(redo)) return;
  const int8 id = as_int8(select((uint8)(0u), key >> CROWD_TEXEL_BITS, redo));
  const uint8 view = gather_uint8(views, 3 * id);
  const int8 origin = as_int8(VIEW_CELL(view)) * f->cell * f->cell; /* as crowd_cell_origin */
  *texel = select(*texel, origin + as_int8(key & ((1u << CROWD_TEXEL_BITS) - 1u)), redo);
  *pose = select(*pose, gather_uint8((__global const uint*)characters, 3 * id + 2), redo);
}
#else
/* A billboard's plane crossing kept from one column to the next (id CROWD_NO_HIT: none). */
typedef struct {
  uint id, pose;
  CrowdSpans spans;
} CrowdSpansCache;

/* The texels and poses of the lanes `redo` of a column at x (rows in lanes) that small
 * billboards won in the visibility buffer, which keeps no texel: each billboard's quad again,
 * once for all the lanes it won, and once for the columns it covers while no other small
 * billboard comes between. */
inline void resolve_small_billboards(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                     __global const uint* views, __global const float2* stack_v, int8 redo,
                                     uint8 id, float x, float8 rows, int8* texel, uint8* pose,
                                     CrowdSpansCache* cache) {
  while (lanes_any(redo)) {
    int lanes[8];
    uint ids[8];
    vstore8(redo, 0, lanes);
    vstore8(id, 0, ids);
    int r = 0;
    while (!lanes[r]) ++r;
    if (ids[r] != cache->id) {
      cache->spans = billboard_spans_of(f, characters, views, stack_v, ids[r], &cache->pose);
      cache->id = ids[r];
    }
    float8 t;
    const int8 mine = redo & (id == (uint8)(ids[r]));
    *texel = select(*texel, crowd_billboard_texels(f, &cache->spans, (float8)(x), rows, &t), mine);
    *pose = select(*pose, (uint8)(cache->pose), mine);
    redo &= ~mine;
  }
}
#endif

/* A binned billboard (its record and screen rectangle) walked over the columns of the block at
 * bx (rows `rows`) that it covers: a pixel's fragment replaces the best so far (depth, key,
 * texel and pose, per column in lanes) where it is opaque and nearer, or as near with a
 * smaller key. Whether any did. */
inline int walk_binned(__constant CrowdFrame* f, const CrowdBinned* record, int4 rect, int bx, float8 rows,
                       __global const uint* opaque, float8* best_z, uint8* best_key, int8* best_texel,
                       uint8* best_pose) {
  const uint key = record->id << CROWD_TEXEL_BITS, pose = record->pose; /* ordered as the buffer's keys */
  const CrowdSpans s = binned_spans(record);
  const int8 in_rows = (rows >= (float)rect.z) & (rows <= (float)rect.w);
  int won = 0;
  for (int px = max(rect.x, bx); px <= min(rect.y, bx + 7); ++px) {
    float8 z8;
    const int8 texel8 = crowd_billboard_texels(f, &s, (float8)((float)px), rows, &z8);
    int8 inside = in_rows & (texel8 >= 0) & (z8 >= f->near_plane) & (z8 <= f->far_plane);
#if CROSSFADE
    if (record->fade_share) inside &= crowd_fade_impostor_lanes(f, record->id, record->fade_share, px, rows);
#endif
    if (!lanes_any(inside)) continue;
    const int c = px - bx;
    const float8 z_best = best_z[c];
    const uint8 key_best = best_key[c];
    const int8 better = inside & opaque_texels(opaque, select((int8)(-1), texel8, inside)) &
                        ((z8 < z_best) | ((z8 == z_best) & ((uint8)(key) < key_best)));
    best_z[c] = select(z_best, z8, better);
    best_key[c] = select(key_best, (uint8)(key), better);
    best_texel[c] = select(best_texel[c], texel8, better);
    best_pose[c] = select(best_pose[c], (uint8)(pose), better);
    won |= lanes_any(better);
  }
  return won;
}

/* ---- shading ---- */

/* The tints of eight billboards (ids `id`), in lanes. */
inline CrowdTintLanes billboard_tints(__constant CrowdFrame* f, uint8 id) {
#if TINT
  return crowd_tint_lanes(f->seed, id);
#else
  return (CrowdTintLanes){1.0f, 1.0f, 1.0f};
#endif
}

/* The lit colours and world normals of a column's billboard pixels (the lanes `lit`, at least
 * one) from their atlas texels, every step in lanes. */
inline void shade_billboard_lanes(__constant CrowdFrame* f, __global const uint2* atlas, int8 lit, uint8 id,
                                  int8 texel, uint8 pose, float x, float8 rows, CrowdLanes3* color,
                                  CrowdLanes3* normal) {
  /* The texels' two words, gathered (lanes not lit read texel 0). */
  __global const uint* const words = (__global const uint*)atlas;
  const int8 w = 2 * select((int8)(0), texel, lit);
  const uint8 colors = gather_uint8(words, w), normals = gather_uint8(words, w + 1);
  /* Tint and heading in lanes, whichever billboards the column shows: no branch per run of
   * pixels, which mispredicted. */
  const CrowdTintLanes tint = billboard_tints(f, id);
  const CrowdHeadingLanes heading = crowd_heading_lanes(pose);
  CrowdLanes3 albedo = lanes_unpack_rgb8(colors);
  albedo.x *= tint.r, albedo.y *= tint.g, albedo.z *= tint.b;
  CrowdLanes3 m = lanes_unpack_rgb8(normals);
  m = lanes_normalize((CrowdLanes3){m.x * 2.0f - 1.0f, m.y * 2.0f - 1.0f, m.z * 2.0f - 1.0f});
  *normal = (CrowdLanes3){m.x * heading.c + m.z * heading.s, m.y,
                          -m.x * heading.s + m.z * heading.c}; /* as crowd_to_world */
  const CrowdLanes3 d = {f->ray0[0] + x * f->ray_dx[0] + rows * f->ray_dy[0],
                         f->ray0[1] + x * f->ray_dx[1] + rows * f->ray_dy[1],
                         f->ray0[2] + x * f->ray_dx[2] + rows * f->ray_dy[2]};
  *color = shade_surface_lanes(f, d, albedo, *normal);
}

/* With flat shading and nothing but colour out, the ground is one colour and the sky another:
 * the pixels nothing won (most of a frame) are then told apart in lanes. */
#define FLAT_BACKDROP (SHADING < 2 && !OUT_DEPTH && !OUT_NORMAL && !OUT_INSTANCE)

/* A pixel nothing nearer than the ground won: the ground at depth zg along its ray d, or sky. */
inline void write_backdrop(__constant CrowdFrame* f, int pixel, float3 d, float zg, CROWD_OUTPUTS) {
  write_pixel(f, pixel, d, zg < INFINITY, zg,
              (float3)(f->ground_color[0], f->ground_color[1], f->ground_color[2]),
              (float3)(0.0f, 1.0f, 0.0f), -1, CROWD_OUTPUT_ARGS);
}

/* A column's pixels at x from row y0 on: a lit billboard's colour, a near triangle's ahead of
 * the ground (when this pass shades them), else ground or sky (with a flat backdrop, the
 * colours `ground` and `sky`). Where the triangles' shade walk follows, the visibility
 * buffer's pixels it held (`held`) are cleared here unless a near triangle won them. */
inline void write_column(__constant CrowdFrame* f, int x, int y0, uint8 id, float8 z, float8 zg, int8 lit,
                         int8 geometry, int8 ahead, CrowdLanes3 color, CrowdLanes3 normal, float4 ground,
                         float4 sky, int8 held, int shade_geometry, __global uint* visibility,
                         CROWD_MESH_DECL, __global const int4* triangles, __global const float4* screen,
                         CROWD_OUTPUTS) {
  const int rows = min(8, f->height - y0);
#if FLAT_BACKDROP
  /* Colour alone out: every pixel's colour picked in lanes and the column written with no
   * branch per pixel (one mispredicted at each change of what the column shows: tiles 7.0 ->
   * 6.6 ms a frame at 64K characters), then near triangles' pixels and clears one by one. */
  const int8 on_ground = zg < INFINITY;
  float4 pixels[8];
  lanes_to_pixels(select(select((float8)(sky.x), (float8)(ground.x), on_ground), color.x, lit),
                  select(select((float8)(sky.y), (float8)(ground.y), on_ground), color.y, lit),
                  select(select((float8)(sky.z), (float8)(ground.z), on_ground), color.z, lit),
                  select(select((float8)(sky.w), (float8)(ground.w), on_ground), (float8)(1.0f), lit),
                  pixels);
  for (int r = 0; r < rows; ++r) out_color[(y0 + r) * f->width + x] = pixels[r];
  held &= ~geometry & (int8)(shade_geometry - 1); /* the pixels to clear here */
  geometry &= ahead & (int8)(-shade_geometry);    /* the near triangles' pixels to shade here */
  if (!lanes_any(geometry | held)) return;
  lit = (int8)(0);
#endif
  int lit_of[8], geometry_of[8], ahead_of[8], held_of[8];
  uint id_of[8];
  float z_of[8], zg_of[8], rgb[3][8], n[3][8];
  vstore8(lit, 0, lit_of), vstore8(geometry, 0, geometry_of), vstore8(ahead, 0, ahead_of),
      vstore8(id, 0, id_of);
  vstore8(held, 0, held_of);
  vstore8(z, 0, z_of), vstore8(zg, 0, zg_of);
  vstore8(color.x, 0, rgb[0]), vstore8(color.y, 0, rgb[1]), vstore8(color.z, 0, rgb[2]);
  vstore8(normal.x, 0, n[0]), vstore8(normal.y, 0, n[1]), vstore8(normal.z, 0, n[2]);
  for (int r = 0; r < rows; ++r) {
    const int y = y0 + r, pixel = y * f->width + x;
    if (held_of[r] && !shade_geometry && !geometry_of[r]) visibility_clear(visibility, pixel);
    if (lit_of[r]) {
      write_outputs(f, pixel, 1, z_of[r], (float3)(rgb[0][r], rgb[1][r], rgb[2][r]),
                    (float3)(n[0][r], n[1][r], n[2][r]), (int)id_of[r], CROWD_OUTPUT_ARGS);
    } else if (geometry_of[r] && ahead_of[r] && shade_geometry) {
      shade_geometry_pixel(f, (int)(id_of[r] & ~CROWD_GEOMETRY_BIT), z_of[r], x, y, CROWD_MESH_ARGS,
                           triangles, screen, CROWD_OUTPUT_ARGS);
    } else if (!FLAT_BACKDROP) {
      write_backdrop(f, pixel, crowd_pixel_ray(f, x, y), zg_of[r], CROWD_OUTPUT_ARGS);
    }
  }
}

/* A block of ground and sky with a flat backdrop (colours `ground` and `sky`), row by row;
 * zg: per column, the ground's depths. A block of one of them (most are) is written four
 * pixels a store (an empty frame's tiles 1.07 -> 0.91 ms). */
inline void write_flat_backdrop(__constant CrowdFrame* f, int bx, int by, const float8* zg, float4 ground,
                                float4 sky, __global float4* out_color) {
  int8 some_ground = (int8)(0), all_ground = (int8)(-1);
  for (int c = 0; c < 8; ++c) {
    const int8 on_ground = zg[c] < INFINITY;
    some_ground |= on_ground;
    all_ground &= on_ground;
  }
  if (bx + 8 <= f->width && (lanes_all(all_ground) || !lanes_any(some_ground))) {
    const float4 colour = lanes_all(all_ground) ? ground : sky;
    const float16 four = (float16)(colour, colour, colour, colour);
    for (int r = 0; r < 8 && by + r < f->height; ++r) {
      __global float* const row = (__global float*)(out_color + (by + r) * f->width + bx);
      vstore16(four, 0, row);
      vstore16(four, 1, row);
    }
    return;
  }
  const float* const zg_of = (const float*)zg;
  for (int r = 0; r < 8 && by + r < f->height; ++r) {
    __global float4* const row = out_color + (by + r) * f->width + bx;
    for (int c = 0; c < 8 && bx + c < f->width; ++c) row[c] = zg_of[8 * c + r] < INFINITY ? ground : sky;
  }
}

/* Pass 5's rasterization of the binned billboards and the shading of every pixel, a block of
 * 8 x 8 pixels per work-item: each walks the billboards of its tile's bin that cover its block
 * (each set up once, in `binned`, by the bin fill), column by column with the eight rows in
 * lanes, and keeps per pixel the fragment that wins: the smallest (depth, id), so the image
 * does not depend on the order of the bins. No atomics and no second walk: a pixel's winner
 * comes with its texel. The alpha test reads `opaque`, one bit per atlas texel (alpha at least
 * 0.5), not the 8-byte texels: 64 times less memory to miss in. In the tiles `tile_marks`
 * names, the visibility buffer's fragments (small billboards, near triangles) compete too: a
 * small billboard's texel comes from its key (or, where keys hold no texel, is worked out
 * again for the pixel it won); a near triangle's pixel is shaded here from its id with
 * shade_geometry (every near character's projected vertices in `screen`), else by the
 * triangles' shade walk after this pass, which finds it still in the visibility buffer. The
 * block is then shaded column by column with the rows in lanes, as it was walked; with a flat
 * backdrop, a block nothing but ground and sky reached is written row by row. */
__kernel void crowd_tiles(__constant CrowdFrame* f, CROWD_MESH_DECL, __global const int4* triangles,
                          __global const float4* screen, __global const uint* views,
                          __global const uint* offsets, __global const CrowdBinned* binned,
                          __global const int* bins, __global const uint* bin_rects,
                          __global const float2* stack_v, __global const uint2* atlas,
                          __global const uint* opaque, __global uint* visibility,
                          __global const uint* tile_marks, const int shade_geometry, CROWD_OUTPUTS) {
  const int bx = 8 * get_global_id(0), by = 8 * get_global_id(1);
  if (bx >= f->width || by >= f->height) return;
  const int tile = (by / CROWD_TILE) * crowd_tiles_x(f) + bx / CROWD_TILE;
  const uint first = offsets[tile], last = offsets[tile + 1];
  const float8 rows = (float)by + (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
  float8 zg[8]; /* per column: the ground's depth, the rays' y components as crowd_pixel_ray works them out */
  for (int c = 0; c < 8; ++c)
    zg[c] = ground_depths(f, f->ray0[1] + (float)(bx + c) * f->ray_dx[1] + rows * f->ray_dy[1]);
  const float3 ground_color = (float3)(f->ground_color[0], f->ground_color[1], f->ground_color[2]);
  const float3 down = (float3)(0.0f, -1.0f, 0.0f),
               up = (float3)(0.0f, 1.0f, 0.0f); /* any ray to the ground */
  const float4 ground = (float4)(shade_surface(f, down, ground_color, up), 1.0f), sky = sky_color(f);
#if FLAT_BACKDROP
  if (!tile_marks[tile] && first == last) { /* a tile nothing reached (the sky, mostly) */
    write_flat_backdrop(f, bx, by, zg, ground, sky, out_color);
    return;
  }
#endif
  /* Per column of the block, its eight rows in lanes, the winning fragment: its depth, key
   * (as the visibility buffer keeps it: see CROWD_TEXEL_BITS), texel and character's pose
   * (for the shading, which then reads no character). */
  float8 best_z[8];
  uint8 best_key[8], best_pose[8];
  int8 best_texel[8];
  for (int c = 0; c < 8; ++c)
    best_z[c] = (float8)(INFINITY), best_key[c] = (uint8)(CROWD_NO_HIT), best_pose[c] = (uint8)(0u),
    best_texel[c] = (int8)(-1);
  /* Per column, the rows whose pixel held a fragment in the visibility buffer. When this
   * pass shades geometry it clears the buffer once read (for the next frame); else the
   * triangles' shade walk still needs the pixels near triangles won, and those are left. */
  int8 held[8];
  int held_any = 0, won_any = 0; /* whether the visibility buffer, or the walk, gave this block a fragment */
  for (int c = 0; c < 8; ++c) held[c] = (int8)(0);
  if (tile_marks[tile]) {
    /* Each column's eight entries gathered, the rows in lanes (rows past the frame's
     * foot read row 0 and are masked). */
    const int8 row_of = by + (int8)(0, 1, 2, 3, 4, 5, 6, 7);
    const int8 in_frame = row_of < f->height;
    const int8 first_word = 2 * (select((int8)(by), row_of, in_frame) * f->width + bx);
    for (int c = 0; c < 8 && bx + c < f->width; ++c) {
      const int8 w = first_word + 2 * c;
      const uint8 key = gather_uint8(visibility, w), z = gather_uint8(visibility, w + 1);
      held[c] = in_frame & (key != (uint8)(CROWD_NO_HIT));
      best_key[c] = select((uint8)(CROWD_NO_HIT), key, held[c]);
      best_z[c] = select((float8)(INFINITY), as_float8(z), held[c]);
      held_any |= lanes_any(held[c]);
    }
    if (shade_geometry)
      for (int r = 0; r < 8 && by + r < f->height; ++r)
        for (int c = 0; c < 8 && bx + c < f->width; ++c)
          visibility_clear(visibility, (by + r) * f->width + bx + c);
  }
  /* The bin's entries eight at a time: their rectangles tested against the block in lanes
   * (most miss it, and a branch per entry mispredicted), then the ones that meet it walked. */
  for (uint e0 = first; e0 < last; e0 += 8) {
    const uint16 words = vload16(0, bin_rects + 2 * e0); /* (x0 | x1 << 16, y0 | y1 << 16) each */
    const uint8 rx = words.even, ry = words.odd;
    const int8 meets = ((rx & 0xffffu) <= (uint)(bx + 7)) & ((rx >> 16) >= (uint)bx) &
                       ((ry & 0xffffu) <= (uint)(by + 7)) & ((ry >> 16) >= (uint)by) &
                       ((uint8)(e0) + (uint8)(0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u) < (uint8)(last));
    for (uint lanes = lanes_bits(meets); lanes; lanes &= lanes - 1u) {
      const uint e = e0 + 31u - clz(lanes & (0u - lanes)); /* the lowest lane left */
      const CrowdBinned record = binned[bins[e]];
      won_any |= walk_binned(f, &record, unpack_rect(bin_rects[2 * e], bin_rects[2 * e + 1]), bx, rows,
                             opaque, best_z, best_key, best_texel, best_pose);
    }
  }
  /* Every pixel of the block, column by column, its eight rows in lanes. */
#if FLAT_BACKDROP
  if (!won_any && !held_any) { /* nothing here but ground and sky after all */
    write_flat_backdrop(f, bx, by, zg, ground, sky, out_color);
    return;
  }
#endif
#if !CROWD_TEXEL_BITS
  CrowdSpansCache small;
  small.id = CROWD_NO_HIT;
#endif
  for (int c = 0; c < 8 && bx + c < f->width; ++c) {
    const int x = bx + c;
    const uint8 key = best_key[c];
    const int8 geometry = (key != (uint8)(CROWD_NO_HIT)) & ((key & CROWD_GEOMETRY_BIT) != 0u);
    const int8 billboard = (key != (uint8)(CROWD_NO_HIT)) & ~geometry;
#if CROWD_TEXEL_BITS
    resolve_small_billboards(f, characters, views, billboard & (best_texel[c] < 0), key, &best_texel[c],
                             &best_pose[c]);
    const uint8 id = select(key, key >> CROWD_TEXEL_BITS, billboard); /* the characters' ids */
#else
    resolve_small_billboards(f, characters, views, stack_v, billboard & (best_texel[c] < 0), key, (float)x,
                             rows, &best_texel[c], &best_pose[c], &small);
    const uint8 id = key;
#endif
    const int8 ahead = ~(zg[c] < best_z[c]); /* of the ground */
    const int8 lit_billboard = billboard & (best_texel[c] >= 0) & ahead;
    CrowdLanes3 color = {0.0f, 0.0f, 0.0f}, normal = color;
    if (lanes_any(lit_billboard))
      shade_billboard_lanes(f, atlas, lit_billboard, id, best_texel[c], best_pose[c], (float)x, rows, &color,
                            &normal);
    write_column(f, x, by, id, best_z[c], zg[c], lit_billboard, geometry, ahead, color, normal, ground, sky,
                 held[c], shade_geometry, visibility, CROWD_MESH_ARGS, triangles, screen, CROWD_OUTPUT_ARGS);
  }
}
