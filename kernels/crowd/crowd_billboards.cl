/* Crowd pass 5, the billboards: every impostor set up, its small billboards rasterized into
 * the visibility buffer (crowd_visibility.h), the larger ones counted for the tiles' bins
 * (crowd_bins.cl, crowd_tiles.cl). Build options: crowd_options.h. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_billboard.h"
#include "crowd/crowd_lanes.h"
#include "crowd/crowd_visibility.h"
#include "crowd/crowd_coverage.h"
#include "crowd/crowd_tiling.h"
#include "crowd/crowd_billboard_views.h"
#include "crowd/crowd_fade.h"

/* A billboard's points base + a qx + h up in camera space (right, up, forward) as linear forms
 * in (a, h): a corner then costs three multiply-adds and one division. */
typedef struct {
  float3 base, along, rise;
} CrowdQuadForms;

inline CrowdQuadForms quad_forms(__constant CrowdFrame* f, float x, float z, float nx, float nz) {
  const float3 right = (float3)(f->right[0], f->right[1], f->right[2]);
  const float3 up = (float3)(f->up[0], f->up[1], f->up[2]);
  const float3 forward = crowd_forward(f);
  const float3 rel = (float3)(x, 0.0f, z) - crowd_camera(f), qx = (float3)(nz, 0.0f, -nx);
  CrowdQuadForms q;
  q.base = (float3)(dot(rel, right), dot(rel, up), dot(rel, forward));
  q.along = (float3)(dot(qx, right), dot(qx, up), dot(qx, forward));
  q.rise = (float3)(right.y, up.y, forward.y);
  return q;
}

/* The screen rectangle of the points p[0 .. n - 1] in front of the near plane. */
inline int4 points_rect(__constant CrowdFrame* f, const float3* p, int n) {
  float2 lo = (float2)(INFINITY), hi = (float2)(-INFINITY);
  for (int k = 0; k < n; ++k) {
    const float3 s = crowd_project_view(f, p[k]);
    lo = min(lo, s.xy);
    hi = max(hi, s.xy);
  }
  return (int4)(pixel_span(lo.x, hi.x, f->width), pixel_span(lo.y, hi.y, f->height));
}

/* The screen rectangle of the part of a billboard the near plane cuts: the part's corners
 * (a, h) cut to it, each projected. Its pixels behind the near plane are then left out one
 * by one, as the raster path clips. */
inline int4 cut_quad_rect(__constant CrowdFrame* f, const CrowdQuadForms* q, float2 a, float2 h) {
  const float3 corner[4] = {
      q->base + a.x * q->along + h.x * q->rise, q->base + a.y * q->along + h.x * q->rise,
      q->base + a.y * q->along + h.y * q->rise, q->base + a.x * q->along + h.y * q->rise};
  float3 kept[5];
  const int n = cut_to_near_plane(f, corner, 4, kept);
  return n ? points_rect(f, kept, n) : (int4)(0, -1, 0, -1);
}

/* Screen rectangles of eight billboards at (x, z) with normals (nx, 0, nz), in lanes: each the
 * part its cell's opaque texels cover (a in [a_lo, a_hi] along the quad, heights in [h_lo,
 * h_hi], worked out per cell when the atlas is loaded), so a walk skips the transparent
 * margins around the figure. Each camera-space coordinate of a point base + a qx + h up is
 * linear in (a, h), so its range over the box comes from the forms' ends, and x / z and
 * y / z over that range are extreme at its corners: two divisions a billboard. */
typedef struct {
  int8 x0, x1, y0, y1; /* inclusive; empty where x0 > x1 or y0 > y1 */
  int8 cut;            /* lanes the near plane cuts: their rectangle is cut_quad_rect's */
} CrowdRects;

inline void form_range(float8 base, float8 along, float rise, float8 a_lo, float8 a_hi, float8 h_lo,
                       float8 h_hi, float8* lo, float8* hi) {
  const float8 a0 = a_lo * along, a1 = a_hi * along, h0 = h_lo * rise, h1 = h_hi * rise;
  *lo = base + min(a0, a1) + min(h0, h1);
  *hi = base + max(a0, a1) + max(h0, h1);
}

inline CrowdRects billboard_rects(__constant CrowdFrame* f, float8 x, float8 z, float8 nx, float8 nz,
                                  float8 a_lo, float8 a_hi, float8 h_lo, float8 h_hi) {
  const float8 rx = x - f->position[0], rz = z - f->position[2];
  const float ry = -f->position[1];          /* bases are on the ground */
  float8 lo_x, hi_x, lo_y, hi_y, lo_z, hi_z; /* camera space: right, up, forward */
  form_range(rx * f->right[0] + ry * f->right[1] + rz * f->right[2], nz * f->right[0] - nx * f->right[2],
             f->right[1], a_lo, a_hi, h_lo, h_hi, &lo_x, &hi_x);
  form_range(rx * f->up[0] + ry * f->up[1] + rz * f->up[2], nz * f->up[0] - nx * f->up[2], f->up[1], a_lo,
             a_hi, h_lo, h_hi, &lo_y, &hi_y);
  form_range(rx * f->forward[0] + ry * f->forward[1] + rz * f->forward[2],
             nz * f->forward[0] - nx * f->forward[2], f->forward[1], a_lo, a_hi, h_lo, h_hi, &lo_z, &hi_z);
  const int8 empty =
      (a_lo > a_hi) | (hi_z < f->near_plane); /* an empty cell, or wholly behind the near plane */
  CrowdRects r;
  r.cut = ~empty & (lo_z <= f->near_plane);
  const float8 nearer = 1.0f / lo_z, farther = 1.0f / hi_z; /* of any sign where cut: masked */
  const float8 x0 = lo_x * select(farther, nearer, lo_x < 0.0f),
               x1 = hi_x * select(farther, nearer, hi_x > 0.0f);
  const float8 y0 = lo_y * select(farther, nearer, lo_y < 0.0f),
               y1 = hi_y * select(farther, nearer, hi_y > 0.0f);
  const float cx = 0.5f * f->width, cy = 0.5f * f->height;
  r.x0 = pixel_spans(cx + x0 * f->focal[0], cx + x1 * f->focal[0], f->width, &r.x1);
  r.y0 = pixel_spans(cy - y1 * f->focal[1], cy - y0 * f->focal[1], f->height, &r.y1);
  r.x1 = select(r.x1, (int8)(-1), empty | r.cut);
  return r;
}

/* Billboards, pass 5: each impostor's view (slice, stack) chosen from its heading and the
 * view direction, its quad placed and its screen rectangle found, eight impostors per
 * work-item in lanes. Then a small billboard is walked into the visibility buffer, column by
 * column with eight rows in lanes, and its tiles marked as holding fragments there; a
 * larger one counts in the bin of each tile it touches, and in tile_counts[tiles + t] of its
 * first tile t (for its record, see crowd_bin_fill). Per impostor `views` keeps what the
 * tiles need: its view (view_word: atlas cell and stack) and its rectangle (x0 | x1 << 16,
 * y0 | y1 << 16, inclusive; empty where x0 > x1). The fallback's id pass (DEPTH_PASS 2)
 * walks the small billboards again and counts nothing. A crossfading character's billboard
 * draws only its pixels of the pattern (crowd_fade.h). */
__kernel void crowd_billboards(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                               __global const int* list, __global const uchar* tiers,
                               __global const float2* stack_v, __global const uint* opaque,
                               __global const float4* cell_boxes, __global uint* views,
                               __global uint* tile_counts, __global uint* visibility,
                               __global uint* tile_marks) {
  const int k0 = 8 * get_global_id(0);
  if (k0 >= f->impostor_count) return;
  const int n = min(8, f->impostor_count - k0);
  /* Lanes past the end repeat the last impostor. */
  const int8 id =
      as_int8(gather_uint8((__global const uint*)list, k0 + min((int8)(0, 1, 2, 3, 4, 5, 6, 7), n - 1)));
  __global const uint* const character_words = (__global const uint*)characters; /* x, z, pose */
  const float8 x = as_float8(gather_uint8(character_words, 3 * id)),
               z = as_float8(gather_uint8(character_words, 3 * id + 1));
  const uint8 pose = gather_uint8(character_words, 3 * id + 2);
  int ids[8];
  float xs[8], zs[8];
  uint poses[8];
  vstore8(id, 0, ids), vstore8(x, 0, xs), vstore8(z, 0, zs), vstore8(pose, 0, poses);
  /* A character s times the model's size: its centre s times as high, its quad and the part of
   * it each cell covers s times as large. */
#if CROWD_SCALE
  const float8 scale = crowd_scales_of(f, as_uint8(id));
  const float8 center_y = f->center_y * scale;
#else
  const float8 center_y = (float8)(f->center_y);
#endif
  int slice_stack[8];
  vstore8(crowd_view_toward(f->slices, f->stacks, f->elevation_min, f->elevation_step, pose,
                            f->position[0] - x, f->position[1] - center_y, f->position[2] - z),
          0, slice_stack);
  int cell[8];
  uint view[8];
  for (int i = 0; i < 8; ++i) {
    const int slice = slice_stack[i] % f->slices, stack = slice_stack[i] / f->slices;
    cell[i] = (crowd_frame_of(f, poses[i]) * f->stacks + stack) * f->slices + slice;
    view[i] = view_word(cell[i], stack);
  }
  __global const uint* const box_words = (__global const uint*)cell_boxes;
  const int8 first_box_word = 4 * vload8(0, cell);
  float box[4][8];
  for (int k = 0; k < 4; ++k) {
#if CROWD_SCALE
    vstore8(scale * as_float8(gather_uint8(box_words, first_box_word + k)), 0, box[k]);
#else
    vstore8(as_float8(gather_uint8(box_words, first_box_word + k)), 0, box[k]);
#endif
  }
  float8 nx, nz;
  crowd_billboard_normals(f, x, z, pose, &nx, &nz);
  const CrowdRects r = billboard_rects(f, x, z, nx, nz, vload8(0, box[0]), vload8(0, box[1]),
                                       vload8(0, box[2]), vload8(0, box[3]));
  float nxs[8], nzs[8];
  vstore8(nx, 0, nxs);
  vstore8(nz, 0, nzs);
  int rects[5][8];
  vstore8(r.x0, 0, rects[0]);
  vstore8(r.x1, 0, rects[1]);
  vstore8(r.y0, 0, rects[2]);
  vstore8(r.y1, 0, rects[3]);
  vstore8(r.cut, 0, rects[4]);
  const int tiles_x = crowd_tiles_x(f), tiles = crowd_tile_count(f);
  for (int i = 0; i < n; ++i) {
    int4 rect = (int4)(rects[0][i], rects[1][i], rects[2][i], rects[3][i]);
    if (rects[4][i]) { /* the near plane cuts it */
      const CrowdQuadForms q = quad_forms(f, xs[i], zs[i], nxs[i], nzs[i]);
      rect = cut_quad_rect(f, &q, (float2)(box[0][i], box[1][i]), (float2)(box[2][i], box[3][i]));
    }
    if (rect.x > rect.y || rect.z > rect.w) rect = (int4)(1, 0, 1, 0); /* covers no pixel centre */
    vstore3((uint3)(view[i], (uint)rect.x | (uint)rect.y << 16, (uint)rect.z | (uint)rect.w << 16), ids[i],
            views);
    if (rect.x > rect.y) continue;
    if (!small_billboard(rect)) {
#if DEPTH_PASS != 2
      for (int ty = rect.z / CROWD_TILE; ty <= rect.w / CROWD_TILE; ++ty)
        for (int tx = rect.x / CROWD_TILE; tx <= rect.y / CROWD_TILE; ++tx)
          atomic_inc(tile_counts + ty * tiles_x + tx);
      atomic_inc(tile_counts + tiles + first_tile(rect, tiles_x));
#endif
      continue;
    }
    for (int ty = rect.z / CROWD_TILE; ty <= rect.w / CROWD_TILE; ++ty) /* a race of equal stores */
      for (int tx = rect.x / CROWD_TILE; tx <= rect.y / CROWD_TILE; ++tx) tile_marks[ty * tiles_x + tx] = 1u;
    const CrowdSpans span = cell_spans(f, stack_v, (uint)ids[i], view[i], (float8)(xs[i]), (float8)(zs[i]),
                                       (float8)(nxs[i]), (float8)(nzs[i])); /* this billboard in every lane */
    const float8 lane_rows = (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
#if CROSSFADE
    const uint fade_share = crowd_fade_share(tiers[ids[i]]);
#endif
    for (int px = rect.x; px <= rect.y; ++px)
      for (int y0 = rect.z; y0 <= rect.w; y0 += 8) {
        float8 z8;
        const int8 texel8 = crowd_billboard_texels(f, &span, (float8)((float)px), (float)y0 + lane_rows, &z8);
        int8 drawn = z8 >= f->near_plane & z8 <= f->far_plane;
#if CROSSFADE
        if (fade_share)
          drawn &= crowd_fade_impostor_lanes(f, (uint)ids[i], fade_share, px, (float)y0 + lane_rows);
#endif
        int texels[8];
        float depths[8];
        vstore8(select((int8)(-1), texel8, drawn), 0, texels);
        vstore8(z8, 0, depths);
        const int lanes = min(8, rect.w - y0 + 1);
        for (int j = 0; j < lanes; ++j) {
          const int texel = texels[j];
          if (texel >= 0 && ((opaque[texel >> 5] >> (texel & 31)) & 1u))
            visibility_write(visibility, (y0 + j) * f->width + px, depths[j],
                             small_billboard_key((uint)ids[i], texel - span.origin.s0));
        }
      }
  }
}
