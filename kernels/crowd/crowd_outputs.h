#ifndef TRIVIEW_CROWD_OUTPUTS_H
#define TRIVIEW_CROWD_OUTPUTS_H
/* A pixel's outputs, as the triangles' shade walk and the tile pass write them: its colour,
 * and its depth, normal and character where the build asks for them (OUT_DEPTH, OUT_NORMAL,
 * OUT_INSTANCE), or the sky's. Included by crowd_geometry_shading.h and crowd_tiles.cl. */
#include "crowd/crowd_options.h"
#include "crowd/crowd_shading.h"

/* Out of clang-format's hands: it spaces a macro's pointers as products, then the file's others to match. */
/* clang-format off */
#define CROWD_OUTPUTS                                                                  \
  __global float4* out_color, __global float2* out_depth, __global float4* out_normal, \
      __global int* out_instance
#define CROWD_OUTPUT_ARGS out_color, out_depth, out_normal, out_instance
/* clang-format on */

inline float4 sky_color(__constant CrowdFrame* f) {
  return (float4)(f->background[0], f->background[1], f->background[2], f->background[3]);
}

/* A pixel's outputs: a surface's lit colour `lit` at depth z with normal n, or sky. */
inline void write_outputs(__constant CrowdFrame* f, int pixel, int hit, float z, float3 lit, float3 n,
                          int character, CROWD_OUTPUTS) {
  out_color[pixel] = hit ? (float4)(lit, 1.0f) : sky_color(f);
#if OUT_DEPTH
  out_depth[pixel] =
      hit ? (float2)(z, tv_gl_depth(z, f->near_plane, f->far_plane)) : (float2)(f->far_plane, 1.0f);
#endif
#if OUT_NORMAL
  out_normal[pixel] = hit ? (float4)(n, 0.0f) : (float4)(0.0f);
#endif
#if OUT_INSTANCE
  out_instance[pixel] = character;
#endif
}

inline void write_pixel(__constant CrowdFrame* f, int pixel, float3 d, int hit, float z, float3 albedo,
                        float3 n, int character, CROWD_OUTPUTS) {
  write_outputs(f, pixel, hit, z, hit ? shade_surface(f, d, albedo, n) : (float3)(0.0f), n, character,
                CROWD_OUTPUT_ARGS);
}

#endif
