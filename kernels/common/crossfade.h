#ifndef TRIVIEW_CROSSFADE_H
#define TRIVIEW_CROSSFADE_H
/* The dithered crossfade of an instance between two tiers (scene effects.crossfade), written
 * once for the host (C++), the kernels (OpenCL C) and the raster shaders (GLSL). An instance
 * in the band about a tier bound gives its far tier `share` of TV_FADE_LEVELS of its pixels:
 * pixel (x, y), y down the image, draws the far tier where its rank is below the share, the
 * near tier elsewhere, so every pixel belongs to exactly one of the two. The rank is an 8x8
 * ordered (Bayer) dither shifted by a hash of the instance and the frame: each 8x8 block of
 * pixels gives the far tier exactly 2 share of its 64, the two tiers interleave finely, and
 * neighbours fading together do not share one pattern. Integer arithmetic only, so every
 * path and thread count picks the same pixels. The includer defines tv_uint. */
#ifndef TV_SHARED_FN
#define TV_SHARED_FN static inline
#endif

#define TV_FADE_LEVELS 32u

TV_SHARED_FN tv_uint tv_fade_rank(tv_uint x, tv_uint y, tv_uint id, tv_uint frame) {
  tv_uint h = id * 0x9e3779b1u ^ frame * 0x85ebca77u;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  x += h;
  y += h >> 3;
  tv_uint v = x ^ y;
  tv_uint bayer = ((v & 1u) << 5) | ((x & 1u) << 4) | ((v & 2u) << 2) | ((x & 2u) << 1) | ((v & 4u) >> 1) |
                  ((x & 4u) >> 2);
  return bayer >> 1;
}

/* 1 where pixel (x, y) of instance `id` draws the far tier. */
TV_SHARED_FN int tv_fade_far(tv_uint x, tv_uint y, tv_uint id, tv_uint frame, tv_uint share) {
  return tv_fade_rank(x, y, id, frame) < share ? 1 : 0;
}

#endif
