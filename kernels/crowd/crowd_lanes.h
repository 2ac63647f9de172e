#ifndef TRIVIEW_CROWD_LANES_H
#define TRIVIEW_CROWD_LANES_H
/* Lane helpers of the crowd's raster passes: eight pixels (or billboards, or triangles) in
 * the lanes of one work-item's vectors, where a CPU compiler vectorizes none of its scalar
 * code. The masks' lanes_any, lanes_all and lanes_bits are tv_prelude_cl.h's. Included by
 * crowd_billboards.cl, crowd_geometry.cl, crowd_tiles.cl and crowd_shading.h. */

/* The words p[i] of eight lanes: a CPU compiler makes it one gather, where a vector loaded
 * from eight scalar stores would stall on the stores. */
inline uint8 gather_uint8(__global const uint* p, int8 i) {
  return (uint8)(p[i.s0], p[i.s1], p[i.s2], p[i.s3], p[i.s4], p[i.s5], p[i.s6], p[i.s7]);
}

/* A vector's three components for eight pixels, in lanes. */
typedef struct {
  float8 x, y, z;
} CrowdLanes3;

inline float8 lanes_dot(CrowdLanes3 a, CrowdLanes3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

inline CrowdLanes3 lanes_normalize(CrowdLanes3 v) {
  const float8 s = rsqrt(lanes_dot(v, v));
  return (CrowdLanes3){v.x * s, v.y * s, v.z * s};
}

/* Eight channels of RGBA8 words c as floats in [0, 1]. */
inline CrowdLanes3 lanes_unpack_rgb8(uint8 c) {
  return (CrowdLanes3){convert_float8(c & 255u) / 255.0f, convert_float8((c >> 8) & 255u) / 255.0f,
                       convert_float8((c >> 16) & 255u) / 255.0f};
}

/* Eight pixels' RGBA, in lanes (r, g, b, a), as eight float4 pixels. */
inline void lanes_to_pixels(float8 r, float8 g, float8 b, float8 a, float4* pixels) {
  /* r and g (b and a) interleaved: pixels 0-3 from the low lanes, 4-7 from the high. */
  const uint8 low = (uint8)(0, 8, 1, 9, 2, 10, 3, 11), high = low + 4u;
  const float8 rg_low = shuffle2(r, g, low), rg_high = shuffle2(r, g, high);
  const float8 ba_low = shuffle2(b, a, low), ba_high = shuffle2(b, a, high);
  pixels[0] = (float4)(rg_low.s01, ba_low.s01), pixels[1] = (float4)(rg_low.s23, ba_low.s23);
  pixels[2] = (float4)(rg_low.s45, ba_low.s45), pixels[3] = (float4)(rg_low.s67, ba_low.s67);
  pixels[4] = (float4)(rg_high.s01, ba_high.s01), pixels[5] = (float4)(rg_high.s23, ba_high.s23);
  pixels[6] = (float4)(rg_high.s45, ba_high.s45), pixels[7] = (float4)(rg_high.s67, ba_high.s67);
}

#endif
