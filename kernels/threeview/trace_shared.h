#ifndef TRIVIEW_TRACE_SHARED_H
#define TRIVIEW_TRACE_SHARED_H
/* Shared by kernels/threeview/threeview_trace.cl, the GLSL march (through display/raster/raster_frame.cpp)
 * and host/render/compute_renderer.cpp: valid OpenCL C 1.2 and C++.
 * Only 4-byte scalars and arrays of them, so the layout is the same on both sides. */
#include "bake/bake_shared.h" /* tv_int, tv_float */

#define TRIVIEW_MAX_LIGHTS 4
#define TRIVIEW_MAX_STACKS 32 /* of an object's billboard atlas */
#define TRIVIEW_NO_INSTANCE (-1)

/* Safe-step estimates (render.mode). */
#define TRIVIEW_MODE_DF 0
#define TRIVIEW_MODE_CDF 1
#define TRIVIEW_MODE_CYLINDER 2

/* Fields every per-frame struct starts with or holds, declared once: the camera (position,
 * unit axes, field of view, clip planes, size in pixels) and the scene's lighting (lights
 * pointing from the light, ambient term, background). host/scene/frame_fields.hpp fills them. */
#define TV_FRAME_CAMERA_FIELDS \
  tv_float position[3];        \
  tv_float forward[3];         \
  tv_float right[3];           \
  tv_float up[3];              \
  tv_float tan_half_fov_y;     \
  tv_float aspect;             \
  tv_float near_plane;         \
  tv_float far_plane;          \
  tv_int width;                \
  tv_int height;
#define TV_FRAME_LIGHTING_FIELDS                   \
  tv_int light_count;                              \
  tv_float light_direction[TRIVIEW_MAX_LIGHTS][3]; \
  tv_float light_color[TRIVIEW_MAX_LIGHTS][3];     \
  tv_float ambient[3];                             \
  tv_float background[4];

/* What the tracer marches (render.technique). */
#define TRIVIEW_TECHNIQUE_THREEVIEW 0
#define TRIVIEW_TECHNIQUE_TRUE_IMPOSTOR 1

/* The camera and everything per frame. */
typedef struct {
  TV_FRAME_CAMERA_FIELDS
  tv_int tile_size;
  tv_int tiles_x;
  TV_FRAME_LIGHTING_FIELDS
  tv_int max_iterations;
  tv_float min_step; /* texels: below this safe step the march goes cell by cell */
  tv_int mode;
  tv_int linear_steps; /* True Impostors: evenly spaced samples, then binary ones */
  tv_int binary_steps;
  tv_int frame_index; /* the crossfade's pattern changes with it */
} TraceFrame;

/* Texels per side of a block column: the union of a block's intervals bounds long steps
 * beside thin parts (16 took the F-16's 90th-percentile iterations from 11 to 9). */
#define TRIVIEW_BLOCK_TEXELS 16

/* One impostor as the tracer sees it. 3-view: texels of view v start at texel_offset[v] in the
 * texel buffer (float4: near, far, dist outside the silhouette or cyl_front inside,
 * cyl_back), attributes at the same offsets (two float4 per side: normal with the baked
 * occlusion in w, albedo). Block (I, J) of a view with H rows follows as texel (I, H + J):
 * near, far of the union. */
typedef struct {
  tv_float box_min[3];
  tv_float box_max[3];
  tv_float h;
  tv_float bias;            /* epsilon h: widening of the interval tests */
  tv_float cylinder_radius; /* r h */
  tv_int cells[3];          /* texels along x, y, z */
  tv_int texel_offset[3];   /* views along z, x, y */
  /* True Impostors: texel t's layer groups (four depths each) start at float4
   * texel_offset[0] + t * layer_groups; layer l's attributes at pair
   * layer_attributes + 4 t layer_groups + l. */
  tv_int layer_groups;
  tv_int layer_attributes;
  tv_int billboard; /* its TraceBillboard, or -1: the object has no billboard tier */
  /* The mean albedo of what the three views see: what a splat of the object shows. */
  tv_float average_albedo[4];
  /* The mean baked ambient occlusion over the same texels (1 where none was baked): what the
   * splat and billboard tiers are lit with under effects.occlusion. */
  tv_float average_occlusion;
} TraceImpostor;

/* An object's view atlas (bake/billboard_atlas.hpp, one frame) as the billboard tier reads
 * it: `slices` x `stacks` cells of `cell` texels, each the object projected onto the vertical
 * plane through its axis, from texel `texel_offset` of the billboard texels (two float4 each:
 * colour with coverage, object-space normal), row-major over the whole atlas; stack j's rows
 * span heights stack_v[2j] (bottom) to stack_v[2j + 1] (top). Object space, less `axis`: the
 * atlas was baked about the vertical line through the box's centre. */
typedef struct {
  tv_float axis[3];
  tv_float half_width;
  tv_float center_y; /* where the view direction is taken from */
  tv_float elevation_min;
  tv_float elevation_step;
  tv_int slices;
  tv_int stacks;
  tv_int cell;
  tv_int texel_offset;
  tv_int cell_extents; /* cell c = stack * slices + slice is cell cell_extents + c of
                          TraceAssets::billboard_cells */
  tv_float stack_v[2 * TRIVIEW_MAX_STACKS];
} TraceBillboard;

/* How instances of an object are turned and scaled: the linear part of object-to-world, its
 * inverse and inverse transpose (row-major 3x3), and the object's impostor. Instances that
 * differ only in where they stand share one (host/scene/trace_assets.cpp). */
typedef struct {
  tv_float to_world[9];
  tv_float to_object[9];
  tv_float normal_to_world[9];
  tv_int impostor;
} TracePlacement;

/* One instance, 16 bytes: object-to-world is its placement's linear part, then `position`
 * added. Its index among the scene's instances is its id. */
typedef struct {
  tv_float position[3];
  tv_int placement;
} TraceInstance;

/* Object level of detail: each instance's tier, by its projected size (scene "lod"). */
#define TRIVIEW_TIER_CULLED 0
#define TRIVIEW_TIER_SPLAT 1     /* one pixel of the object's mean albedo */
#define TRIVIEW_TIER_THREEVIEW 2 /* the 3-view march */
#define TRIVIEW_TIER_BILLBOARD 3 /* the view atlas's cell facing the camera */
#define TRIVIEW_TIER_GEOMETRY 4  /* the mesh itself (a crowd's near tier, the geometry path) */
/* In the band about the billboard bound (effects.crossfade): 3-view or billboard, pixel by
 * pixel, by common/crossfade.h. Never a pixel's tier, only an instance's. */
#define TRIVIEW_TIER_CROSSFADE 5
#define TRIVIEW_TIERS 6
/* An instance's tier byte: its tier and, while it crossfades, the billboard's share of its
 * pixels (1 to TV_FADE_LEVELS - 1, in the five bits above). */
#define TRIVIEW_TIER_BYTE(tier, share) ((tier) | ((share) << 3))
#define TRIVIEW_TIER_OF(byte) ((byte)&7)
#define TRIVIEW_FADE_SHARE(byte) ((byte) >> 3)

/* What level-of-detail selection and binning read per frame. */
typedef struct {
  TV_FRAME_CAMERA_FIELDS
  tv_int tile_size;
  tv_int tiles_x;
  tv_int tiles_y;
  tv_int count;             /* instances */
  tv_float focal;           /* pixels per scene unit at unit depth: height / (2 tan(fov_y / 2)) */
  tv_float splat_below;     /* projected diameter in pixels below which an instance is a splat */
  tv_int splats;            /* 1: splats are drawn; 0: an instance below splat_below is culled */
  tv_float billboard_below; /* below this, an object with a billboard atlas is its billboard */
  tv_int weight_metric;     /* 1: the bounds are LOD weights (far - z) / far, not pixels */
  tv_float fade_band;       /* effects.crossfade: the band's width about billboard_below, as a
                               fraction of it; 0: no crossfade */
} TraceLod;

/* A bin entry's item: the instance's index and, above it, the tier it is drawn in. */
#define TRIVIEW_ITEM(index, tier) ((index) | ((tier) << 28))
#define TRIVIEW_ITEM_INDEX(item) ((item)&0x0fffffff)
#define TRIVIEW_ITEM_TIER(item) ((item) >> 28)

#endif
