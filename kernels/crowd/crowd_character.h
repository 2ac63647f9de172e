#ifndef TRIVIEW_CROWD_CHARACTER_H
#define TRIVIEW_CROWD_CHARACTER_H
/* The pose word and the per-character variation, written once for the host (C++), the
 * crowd passes (OpenCL C) and the raster path (GLSL). The includer defines tv_uint; GLSL
 * also defines CROWD_HASH_FN empty, as it has no static inline. */
#ifndef CROWD_HASH_FN
#define CROWD_HASH_FN static inline
#endif

/* Pose word: heading in the high 16 bits (units of 2 pi / 65536, turning +z towards +x), the
 * animation phase in the low 16 (units of one cycle / 65536). */
#define CROWD_HEADING(pose) ((pose) >> 16)
#define CROWD_PHASE(pose) ((pose)&0xffffu)
#define CROWD_POSE(heading, phase) ((((tv_uint)(heading)&0xffffu) << 16) | ((tv_uint)(phase)&0xffffu))

/* ---- per-character variation: a hash of (seed, id, what), the same on host and device ---- */
/* The steps on x, of any unsigned 32-bit type: one value here, eight lanes in the crowd's tile
 * pass (crowd_variation_lanes). */
#define CROWD_MIX_STEPS(x) \
  x ^= x >> 16;            \
  x *= 0x85ebca6bu;        \
  x ^= x >> 13;            \
  x *= 0xc2b2ae35u;        \
  x ^= x >> 16
#define CROWD_VARIATION_STEPS(x, seed, what) \
  x += 0x9e3779b9u * ((what) + 1u);          \
  CROWD_MIX_STEPS(x);                        \
  x ^= (seed);                               \
  CROWD_MIX_STEPS(x)
CROWD_HASH_FN tv_uint crowd_mix(tv_uint x) {
  CROWD_MIX_STEPS(x);
  return x;
}
CROWD_HASH_FN tv_uint crowd_variation(tv_uint seed, tv_uint id, tv_uint what) {
  CROWD_VARIATION_STEPS(id, seed, what);
  return id;
}
#define CROWD_VARY_SPIN 0u
#define CROWD_VARY_RATE 1u
#define CROWD_VARY_SPEED 2u
#define CROWD_VARY_COLOR 3u
#define CROWD_VARY_PLACE 4u
#define CROWD_VARY_SCALE 5u

#endif
