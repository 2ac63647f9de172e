#ifndef TRIVIEW_CROWD_SHARED_H
#define TRIVIEW_CROWD_SHARED_H
/* Shared by the crowd passes (kernels/crowd/crowd_*.cl) and host/render/crowd_passes.cpp: valid OpenCL C
 * 1.2 and C++. Only 4-byte scalars and arrays of them, so the layout is the same on both sides. */
#include "threeview/trace_shared.h" /* tv_int, tv_uint, tv_float, TRIVIEW_MAX_LIGHTS */

#define CROWD_BEHAVIOR_STATIC 0
#define CROWD_BEHAVIOR_SPIN 1
#define CROWD_BEHAVIOR_WALK 2

/* What detail selection decides per character (one byte each). */
#define CROWD_TIER_CULLED 0
#define CROWD_TIER_IMPOSTOR 1
#define CROWD_TIER_GEOMETRY 2
/* In the band about the geometry bound (effects.crossfade): geometry or impostor pixel by
 * pixel, by common/crossfade.h. The byte is then TRIVIEW_TIER_BYTE(tier, the impostor's
 * share), as the objects'; the character is in both lists. */
#define CROWD_TIER_CROSSFADE TRIVIEW_TIER_CROSSFADE

/* Characters per block of the prefix sum (one expansion work-item each). */
#define CROWD_BLOCK 256

/* Vertices of one near character projected by one work-item. */
#define CROWD_VERTEX_RUN 64

/* Visibility buffer: per pixel a (depth, id) pair, smallest wins; a geometry id carries this
 * bit over (geometry list index * triangles + triangle). */
#define CROWD_GEOMETRY_BIT 0x80000000u
#define CROWD_NO_HIT 0xffffffffu

/* Billboards are binned to screen tiles of CROWD_TILE x CROWD_TILE pixels, all but the small
 * ones (a screen rectangle of at most CROWD_SMALL_BILLBOARD pixels), which their set-up draws
 * straight into the visibility buffer: a bin entry would cost them more than their pixels. */
#define CROWD_TILE 32
#ifndef CROWD_SMALL_BILLBOARD
#define CROWD_SMALL_BILLBOARD 32
#endif

#include "crowd/crowd_character.h" /* the pose word and the per-character variation */

/* One character: 12 bytes. Everything else about it (speed, spin rate, colour) follows from
 * its id and the crowd's seed through crowd_variation, so it costs no memory. */
typedef struct {
  tv_float x;
  tv_float z;
  tv_uint pose;
} CrowdCharacter;

/* A binned billboard as the bin fill sets it up once for every tile that walks it: its id and
 * pose and its plane crossing's forms (CrowdSpans, one billboard); its screen rectangle is in
 * each of its bin entries. 64 bytes: one cache line per billboard a tile walks. */
typedef struct {
  tv_uint id;
  tv_uint pose;
  tv_float den0, den_x, den_y;
  tv_float along0, along_x, along_y;
  tv_float k, u0, v1, v_scale;
  tv_int origin;
  tv_uint fade_share; /* while crossfading, its share of TV_FADE_LEVELS (1 to 31); else 0 */
  tv_int unused[2];
} CrowdBinned;

/* The update pass's inputs, fixed for a crowd. */
typedef struct {
  tv_int count;
  tv_int behavior;
  tv_int animate;
  tv_uint seed;
  tv_float walk_step;       /* distance per frame at speed factor 1 */
  tv_float region_min;      /* walk: x at or below which a character turns towards +x */
  tv_float region_max;      /* and at or above which it turns towards -x */
  tv_uint phase_step;       /* phase units per frame at rate factor 1 */
  tv_float subnormal_probe; /* 2^-140: twice it is 0 where the device flushes subnormals */
} CrowdUpdateParams;

/* Everything the LOD map, detail selection and rasterization need per frame. */
typedef struct {
  TV_FRAME_CAMERA_FIELDS
  tv_float focal[2]; /* pixels per unit of x / z and of y / z */
  /* Pixel (x, y)'s ray is ray0 + x ray_dx + y ray_dy, one unit along the camera axis. */
  tv_float ray0[3];
  tv_float ray_dx[3];
  tv_float ray_dy[3];
  /* The frustum's six planes (a, b, c, d), normals inwards: inside when a x + b y + c z + d >= 0. */
  tv_float planes[6][4];
  /* LOD map: lod_size x lod_size texels over [area_min, area_max] on the plane y = center_y. */
  tv_float area_min[2];
  tv_float area_max[2];
  tv_int lod_size;
  tv_float threshold;      /* geometry above this weight */
  tv_float geometry_depth; /* and nearer than this (camera z of the centre): its impostor magnified */
  tv_float visibility;     /* culled at or below this weight */
  tv_int count;
  /* The character: model height range, its bounding sphere about (0, center_y, 0). */
  tv_float center_y;
  tv_float radius;
  /* The atlas: slices around +y, stacks of elevation, frames of the cycle. */
  tv_int slices;
  tv_int stacks;
  tv_int frames;
  tv_int cell;
  tv_float half_width;
  tv_float u_scale;       /* 1 / (2 half_width) */
  tv_float elevation_min; /* radians: stack j is centred at elevation_min + (j + 0.5) elevation_step */
  tv_float elevation_step;
  /* Geometry: posed frames of one mesh. */
  tv_int vertices; /* per frame */
  tv_int triangles;
  tv_int cull; /* the mesh is closed: 1 skips triangles of positive screen area (y down), -1 negative */
  tv_int impostor_count;
  tv_int geometry_count;
  tv_int list_capacity; /* the geometry list fills the shared list from this end down */
  tv_int tint;          /* per-character colour on */
  tv_uint seed;
  tv_int ground;
  tv_float ground_color[3];
  /* Per-character scale (CROWD_SCALE 1): lo + range u about the character's base. */
  tv_float scale_min;
  tv_float scale_range;
  /* The crossfade (CROSSFADE 1): the band's width about the geometry bound, as a fraction of
   * it, and the frame its pattern is drawn for. */
  tv_float fade_band;
  tv_int frame_index;
  TV_FRAME_LIGHTING_FIELDS
} CrowdFrame;

/* Spin: heading units per frame, +-(96 .. 351). Rate and speed: factors in 1/256, 192 .. 319. */
static inline tv_int crowd_spin_step(tv_uint seed, tv_uint id) {
  const tv_uint h = crowd_variation(seed, id, CROWD_VARY_SPIN);
  const tv_int magnitude = 96 + (tv_int)(h & 255u);
  return (h & 256u) ? -magnitude : magnitude;
}
static inline tv_uint crowd_factor256(tv_uint seed, tv_uint id, tv_uint what) {
  return 192u + (crowd_variation(seed, id, what) & 127u);
}

#endif
