#ifndef TRIVIEW_BAKE_SHARED_H
#define TRIVIEW_BAKE_SHARED_H
/* Shared by kernels/bake/bake.cl and bake/bake.cpp: valid OpenCL C 1.2 and C++. Only 4-byte
 * scalars and arrays of them, so the layout is the same on both sides. */
#ifdef __OPENCL_C_VERSION__
typedef int tv_int;
typedef uint tv_uint;
typedef float tv_float;
#else
#include <cstdint>
typedef std::int32_t tv_int;
typedef std::uint32_t tv_uint;
typedef float tv_float;
#endif

/* One view of the box: texel (i, j) covers [origin_a + i h, origin_a + (i + 1) h] along axis
 * `axis_a` and the same along `axis_b`; depth is the object coordinate along `axis_d`. */
typedef struct {
  tv_float origin_a;
  tv_float origin_b;
  tv_float h;
  tv_float guard; /* widening of every footprint and interval, against float rounding */
  tv_int width;
  tv_int height;
  tv_int axis_a;
  tv_int axis_b;
  tv_int axis_d;
  tv_int triangles;
  tv_int pad[2];
} BakeView;

/* Order-preserving map from float to int, so int atomics take float minima and maxima. */
#define TRIVIEW_KEY_EMPTY_NEAR 0x7fffffff
#define TRIVIEW_KEY_EMPTY_FAR (-0x7fffffff - 1)
#define TRIVIEW_NO_TRIANGLE 0x7fffffff

#endif
