#ifndef TRIVIEW_CROWD_GEOMETRY_SHADING_H
#define TRIVIEW_CROWD_GEOMETRY_SHADING_H
/* A near triangle's pixels shaded: colour from its vertices' colours and its texture, the
 * character's tint, the normal of its posed frame. By the triangles' shade walk, which has the
 * weights at hand, and by the tile pass, from the id that won a pixel. Included by
 * crowd_geometry.cl and crowd_tiles.cl. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_billboard.h"
#include "crowd/crowd_outputs.h"
#include "crowd/crowd_triangle.h"

/* Out of clang-format's hands: it spaces a macro's pointers as products, then the file's others to match. */
/* clang-format off */
#define CROWD_MESH_DECL                                                                                \
  __global const CrowdCharacter* characters, __global const int* list, __global const float4* normals, \
      __global const uint* vertex_colors, __global const float2* vertex_uvs,                           \
      __global const int4* texture_table, __global const uint* texels
#define CROWD_MESH_ARGS characters, list, normals, vertex_colors, vertex_uvs, texture_table, texels
/* clang-format on */

inline float3 unpack_rgb8(uint c) { return (float3)(c & 255u, (c >> 8) & 255u, (c >> 16) & 255u) / 255.0f; }

/* Shades pixel (x, y) of geometry list entry g's triangle t at depth z, with the weights q of
 * its vertices 0 and 1 at the surface point (perspective-correct). */
inline void shade_geometry_fragment(__constant CrowdFrame* f, int g, int4 t, float2 q, float z, int x, int y,
                                    CROWD_MESH_DECL, CROWD_OUTPUTS) {
  const int character = list[f->list_capacity - 1 - g];
  const CrowdCharacter ch = characters[character];
  const int base = crowd_frame_of(f, ch.pose) * f->vertices;
  const float q0 = q.x, q1 = q.y, q2 = 1.0f - q0 - q1;
  float3 albedo = q0 * unpack_rgb8(vertex_colors[t.x]) + q1 * unpack_rgb8(vertex_colors[t.y]) +
                  q2 * unpack_rgb8(vertex_colors[t.z]);
  if (t.w >= 0) { /* the triangle's texture, nearest texel, wrapping */
    const int4 tex = texture_table[t.w];
    const float2 uv = q0 * vertex_uvs[t.x] + q1 * vertex_uvs[t.y] + q2 * vertex_uvs[t.z];
    const int i = (int)floor(uv.x * tex.y), j = (int)floor(uv.y * tex.z);
    albedo *=
        unpack_rgb8(texels[tex.x + ((j % tex.z) + tex.z) % tex.z * tex.y + ((i % tex.y) + tex.y) % tex.y]);
  }
#if TINT
  albedo *= crowd_tint(f->seed, (uint)character);
#endif
  const float3 nm =
      q0 * normals[base + t.x].xyz + q1 * normals[base + t.y].xyz + q2 * normals[base + t.z].xyz;
  const float3 n = crowd_to_world(crowd_heading_cs(ch.pose),
                                  dot(nm, nm) > 0.0f ? normalize(nm) : (float3)(0.0f, 1.0f, 0.0f));
  write_pixel(f, y * f->width + x, crowd_pixel_ray(f, x, y), 1, z, albedo, n, character, CROWD_OUTPUT_ARGS);
}

/* A pixel won by near triangle `item` (geometry list index * triangles + triangle) at depth
 * z, shaded from the projected vertices in `screen`. */
inline void shade_geometry_pixel(__constant CrowdFrame* f, int item, float z, int x, int y, CROWD_MESH_DECL,
                                 __global const int4* triangles, __global const float4* screen,
                                 CROWD_OUTPUTS) {
  const int g = item / f->triangles;
  const int4 t = triangles[item % f->triangles];
  const int vbase = g * f->vertices;
  const float4 s0 = screen[vbase + t.x], s1 = screen[vbase + t.y], s2 = screen[vbase + t.z];
  float2 q;
  if (s0.w == 0.0f && s1.w == 0.0f && s2.w == 0.0f) {
    const float area = (s1.x - s0.x) * (s2.y - s0.y) - (s2.x - s0.x) * (s1.y - s0.y);
    const CrowdTriangleSetup e = crowd_triangle_setup(s0.xyz, s1.xyz, s2.xyz, 1.0f / area);
    const float px = x + 0.5f, py = y + 0.5f;
    q = (float2)((e.a0 * px + e.b0 * py + e.c0) * e.iz.x * z, (e.a1 * px + e.b1 * py + e.c1) * e.iz.y * z);
  } else { /* cut by the near plane */
    q = ray_triangle_weights(f, vertex_view(f, s0), vertex_view(f, s1), vertex_view(f, s2), x, y);
  }
  shade_geometry_fragment(f, g, t, q, z, x, y, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
}

#endif
