/* Crowd pass 6, near geometry: the near characters' posed frames, their vertices projected
 * and their triangles rasterized into the visibility buffer (crowd_visibility.h); in shade
 * mode (near characters in batches) their pixels shaded once the tiles are drawn. Build
 * options: crowd_options.h. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_billboard.h"
#include "crowd/crowd_lanes.h"
#include "crowd/crowd_visibility.h"
#include "crowd/crowd_coverage.h"
#include "crowd/crowd_tiling.h"
#include "crowd/crowd_ground.h"
#include "crowd/crowd_triangle.h"
#include "crowd/crowd_geometry_shading.h"
#include "crowd/crowd_fade.h"

/* Near geometry, the paper's per-frame display lists instanced, as a vertex pass and a
 * triangle pass over a batch of the geometry list (entries first .. first + batch - 1):
 * vertices posed in their character's frame, placed, and projected once each. */
__kernel void crowd_geometry_vertices(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                      __global const int* list, __global const float4* positions,
                                      const int first, const int batch, __global float4* screen) {
  /* One work-item per character and run of CROWD_VERTEX_RUN vertices: the character's
   * placement is worked out once per run. */
  const int runs = (f->vertices + CROWD_VERTEX_RUN - 1) / CROWD_VERTEX_RUN;
  const int item = get_global_id(0);
  if (item >= batch * runs) return;
  const int local_g = item / runs, v0 = (item % runs) * CROWD_VERTEX_RUN;
  const int id = list[f->list_capacity - 1 - (first + local_g)];
  const CrowdCharacter ch = characters[id];
  const float2 cs = crowd_heading_cs(ch.pose);
  const float3 at = (float3)(ch.x, 0.0f, ch.z);
#if CROWD_SCALE /* about the character's base */
  const float scale = crowd_scales_of(f, (uint8)((uint)id)).s0;
#endif
  __global const float4* posed = positions + crowd_frame_of(f, ch.pose) * f->vertices;
  const int v1 = min(v0 + CROWD_VERTEX_RUN, f->vertices);
  for (int v = v0; v < v1; ++v) {
#if CROWD_SCALE
    const float3 c = crowd_view_space(f, at + scale * crowd_to_world(cs, posed[v].xyz));
#else
    const float3 c = crowd_view_space(f, at + crowd_to_world(cs, posed[v].xyz));
#endif
    screen[local_g * f->vertices + v] = crowd_screen_vertex(f, c);
  }
}

/* Pixel centres inside one screen triangle s0 s1 s2 (x, y, z; edge functions), depth from
 * 1/z interpolated in screen space, into the visibility buffer as `id`; in shade mode the
 * pixels it won are shaded (the weights from the screen triangle, or for a piece of a
 * triangle cut by the near plane from the whole triangle's camera-space vertices v). Of a
 * crossfading character (`fade_share` its impostor's, else 0), only the pixels the pattern
 * leaves its geometry. */
inline void raster_triangle(__constant CrowdFrame* f, float3 s0, float3 s1, float3 s2, uint id, int g, int4 t,
                            int cut, float3 v0, float3 v1, float3 v2, uint character, uint fade_share,
                            __global uint* visibility, __global uint* tile_marks, int shade, CROWD_MESH_DECL,
                            CROWD_OUTPUTS) {
  const float area = (s1.x - s0.x) * (s2.y - s0.y) - (s2.x - s0.x) * (s1.y - s0.y);
  /* Edge-on, or a back face of a closed mesh (a front face is always nearer). */
  if (area == 0.0f || (float)f->cull * area > 0.0f) return;
  const int2 xs = pixel_span(min(s0.x, min(s1.x, s2.x)), max(s0.x, max(s1.x, s2.x)), f->width);
  const int2 ys = pixel_span(min(s0.y, min(s1.y, s2.y)), max(s0.y, max(s1.y, s2.y)), f->height);
  if (xs.x > xs.y || ys.x > ys.y) return;
  if (!shade) /* the tiles its box touches, for the tile pass to read (a race of equal stores) */
    for (int ty = ys.x / CROWD_TILE; ty <= ys.y / CROWD_TILE; ++ty)
      for (int tx = xs.x / CROWD_TILE; tx <= xs.y / CROWD_TILE; ++tx)
        tile_marks[ty * crowd_tiles_x(f) + tx] = 1u;
  const CrowdTriangleSetup e = crowd_triangle_setup(s0, s1, s2, 1.0f / area);
  for (int y = ys.x; y <= ys.y; ++y)
    for (int x = xs.x; x <= xs.y; ++x) {
      const float px = x + 0.5f, py = y + 0.5f;
      const float w0 = e.a0 * px + e.b0 * py + e.c0, w1 = e.a1 * px + e.b1 * py + e.c1;
      const float w2 = 1.0f - w0 - w1;
      if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
#if CROSSFADE
      if (fade_share && tv_fade_far((uint)x, (uint)y, character, (uint)f->frame_index, fade_share)) continue;
#endif
      const float z = 1.0f / (w0 * e.iz.x + w1 * e.iz.y + w2 * e.iz.z);
      if (z < f->near_plane || z > f->far_plane) continue;
      const int pixel = y * f->width + x;
      if (!shade) {
        visibility_write(visibility, pixel, z, id);
        continue;
      }
      if (visibility[2 * pixel] != id) continue;
      visibility_clear(visibility, pixel);
      if (ground_depth(f, crowd_pixel_ray(f, x, y)) < z) continue;
      const float2 q =
          cut ? ray_triangle_weights(f, v0, v1, v2, x, y) : (float2)(w0 * e.iz.x * z, w1 * e.iz.y * z);
      shade_geometry_fragment(f, g, t, q, z, x, y, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
    }
}

/* Eight triangles of one near character of the batch per work-item, on two axes. A triangle's w
 * names its texture in texture_table (offset, width, height), or is -1. A triangle the near
 * plane cuts is clipped to it (one or two pieces, as a raster path clips); one wholly at or
 * behind it is not drawn. In shade mode it shades the pixels it won (when the tile pass
 * cannot: see crowd_tiles). */
__kernel void crowd_geometry(__constant CrowdFrame* f, CROWD_MESH_DECL, __global const int4* triangles,
                             __global const float4* screen, const int first, const int batch,
                             __global uint* visibility, __global uint* tile_marks, const int shade,
                             __global const uchar* tiers, CROWD_OUTPUTS) {
  /* Most triangles are back faces or cover no pixel centre, found out here in lanes; the
   * rest are rasterized one at a time. Two axes: no division. */
  const int tri0 = 8 * get_global_id(0), local_g = get_global_id(1);
  if (tri0 >= f->triangles || local_g >= batch) return;
  const int n = min(8, f->triangles - tri0), vbase = local_g * f->vertices;
  /* Each lane's triangle (lanes past the end repeat the last) and its three screen vertices'
   * x, y and w, gathered. */
  __global const uint* const corner_of = (__global const uint*)triangles;
  __global const uint* const screen_of = (__global const uint*)screen;
  const int8 first_word = 4 * (tri0 + min((int8)(0, 1, 2, 3, 4, 5, 6, 7), n - 1));
  const int8 v0 = 4 * (vbase + as_int8(gather_uint8(corner_of, first_word))),
             v1 = 4 * (vbase + as_int8(gather_uint8(corner_of, first_word + 1))),
             v2 = 4 * (vbase + as_int8(gather_uint8(corner_of, first_word + 2)));
  const float8 x0 = as_float8(gather_uint8(screen_of, v0)), y0 = as_float8(gather_uint8(screen_of, v0 + 1));
  const float8 x1 = as_float8(gather_uint8(screen_of, v1)), y1 = as_float8(gather_uint8(screen_of, v1 + 1));
  const float8 x2 = as_float8(gather_uint8(screen_of, v2)), y2 = as_float8(gather_uint8(screen_of, v2 + 1));
  const float8 w0 = as_float8(gather_uint8(screen_of, v0 + 3)),
               w1 = as_float8(gather_uint8(screen_of, v1 + 3)),
               w2 = as_float8(gather_uint8(screen_of, v2 + 3));
  const int8 on_screen = (w0 == 0.0f) & (w1 == 0.0f) & (w2 == 0.0f);
  const int8 behind = (w0 != 0.0f) & (w1 != 0.0f) & (w2 != 0.0f);
  /* As raster_triangle tests them: edge-on, a back face, no pixel centre inside the box. */
  const float8 area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
  int8 last_x, last_y;
  const int8 first_x = pixel_spans(min(x0, min(x1, x2)), max(x0, max(x1, x2)), f->width, &last_x);
  const int8 first_y = pixel_spans(min(y0, min(y1, y2)), max(y0, max(y1, y2)), f->height, &last_y);
  const int8 drawn =
      (area != 0.0f) & ((float)f->cull * area <= 0.0f) & (first_x <= last_x) & (first_y <= last_y);
  /* 1: on the screen and drawn; 2: cut by the near plane; 0: not drawn (edge-on, a back face,
   * no pixel centre, or wholly nearer than the near plane). */
  int go[8];
  vstore8(
      select((int8)(0), (int8)(1), on_screen & drawn) | select((int8)(0), (int8)(2), ~on_screen & ~behind), 0,
      go);
#if CROSSFADE
  const uint character = (uint)list[f->list_capacity - 1 - (first + local_g)];
  const uint fade_share = crowd_fade_share(tiers[character]);
#else
  const uint character = 0u, fade_share = 0u;
#endif
  for (int i = 0; i < n; ++i) {
    if (!go[i]) continue;
    const int tri = tri0 + i, g = first + local_g;
    const uint id = CROWD_GEOMETRY_BIT | (uint)(g * f->triangles + tri);
    const int4 t = triangles[tri];
    const float4 s0 = screen[vbase + t.x], s1 = screen[vbase + t.y], s2 = screen[vbase + t.z];
    if (go[i] == 1) {
      raster_triangle(f, s0.xyz, s1.xyz, s2.xyz, id, g, t, 0, (float3)(0.0f), (float3)(0.0f), (float3)(0.0f),
                      character, fade_share, visibility, tile_marks, shade, CROWD_MESH_ARGS,
                      CROWD_OUTPUT_ARGS);
      continue;
    }
    /* Three or four corners in front of the near plane: a fan of one or two pieces. */
    const float3 v[3] = {vertex_view(f, s0), vertex_view(f, s1), vertex_view(f, s2)};
    float3 corner[4];
    const int corners = cut_to_near_plane(f, v, 3, corner);
    float3 p[4];
    for (int k = 0; k < corners; ++k) p[k] = crowd_project_view(f, corner[k]);
    for (int k = 1; k + 1 < corners; ++k)
      raster_triangle(f, p[0], p[k], p[k + 1], id, g, t, 1, v[0], v[1], v[2], character, fade_share,
                      visibility, tile_marks, shade, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
  }
}
