#ifndef TRIVIEW_CROWD_BILLBOARD_H
#define TRIVIEW_CROWD_BILLBOARD_H
/* A character's billboard, as the billboard pass and the tiles see it: the atlas view chosen
 * from its heading and the view direction, its animation frame, and the camera-facing quad
 * Qx = up x (camera - P), Qy = up. Needs crowd_shared.h and OpenCL C. */

#include "crowd/crowd_view.h"

inline float3 crowd_camera(__constant CrowdFrame* f) {
  return (float3)(f->position[0], f->position[1], f->position[2]);
}
inline float3 crowd_forward(__constant CrowdFrame* f) {
  return (float3)(f->forward[0], f->forward[1], f->forward[2]);
}

/* The atlas views nearest eight directions (x, y, z) in the character's frame, as stack *
 * slices + slice (see crowd_view_of). */
inline int8 crowd_select_views(__constant CrowdFrame* f, float8 x, float8 y, float8 z) {
  return crowd_view_toward(f->slices, f->stacks, f->elevation_min, f->elevation_step, (uint8)(0u), x, y, z);
}

/* Eight characters' sizes relative to the model (crowd.scale), in lanes; 1 where the build
 * leaves scale out. */
inline float8 crowd_scales_of(__constant CrowdFrame* f, uint8 id) {
#if CROWD_SCALE
  return crowd_scale_lanes(f->seed, id, f->scale_min, f->scale_range);
#else
  return (float8)(1.0f);
#endif
}

inline int crowd_frame_of(__constant CrowdFrame* f, tv_uint pose) {
#if ANIMATED
  return crowd_frame_index(CROWD_PHASE(pose), f->frames);
#else
  return 0;
#endif
}

/* The camera-facing normals (nx, 0, nz) of eight characters' quads at (x, z), in lanes: unit,
 * horizontal, towards the camera, and the quad's axis is qx = up x n = (nz, 0, -nx). A
 * character straight below the camera faces along its heading. */
inline void crowd_billboard_normals(__constant CrowdFrame* f, float8 x, float8 z, uint8 pose, float8* nx,
                                    float8* nz) {
  const float8 fx = f->position[0] - x, fz = f->position[2] - z;
  const float8 horizontal = sqrt(fx * fx + fz * fz);
  const float8 inv = 1.0f / horizontal;
  *nx = fx * inv;
  *nz = fz * inv;
  const int8 level = horizontal > 1e-6f;
  if (lanes_all(level)) return;
  int levels[8];
  uint poses[8];
  float xs[8], zs[8];
  vstore8(level, 0, levels);
  vstore8(pose, 0, poses);
  vstore8(*nx, 0, xs);
  vstore8(*nz, 0, zs);
  for (int i = 0; i < 8; ++i)
    if (!levels[i]) { /* the heading turns model +z, the quad's normal, to (sin, 0, cos) */
      const float2 cs = crowd_heading_cs(poses[i]);
      xs[i] = cs.y;
      zs[i] = cs.x;
    }
  *nx = vload8(0, xs);
  *nz = vload8(0, zs);
}

/* The first texel of atlas cell `cell` ((frame * stacks + stack) * slices + slice). On the
 * device the atlas is stored cell after cell, each cell's columns in turn. */
inline int crowd_cell_origin(__constant CrowdFrame* f, int cell) { return cell * f->cell * f->cell; }

/* Billboards' plane crossings as linear forms in pixel coordinates, in lanes (eight
 * billboards, or one in every lane): with the pixel ray d(x, y) = ray0 + x ray_dx + y ray_dy,
 * the ray parameter is t = k / dot(d, n), and the crossing's offset along qx and its height
 * are linear in t d: a division per pixel. */
typedef struct {
  float8 den0, den_x, den_y;       /* dot(d, n) = den0 + x den_x + y den_y */
  float8 along0, along_x, along_y; /* dot(d, qx) */
  float8 k;                        /* dot(base - o, n) */
  float8 u0;                       /* the camera's offset along qx from the base */
  float8 v1, v_scale;              /* the quad's top height and 1 / its height */
  int8 origin;                     /* the cell's first texel */
} CrowdSpans;

/* Quads standing at (x, 0, z) with normals (nx, 0, nz) (crowd_billboard_normals) from
 * height v0 to v1 (their stack's rows), showing the cells at `origin`. The ray's y terms drop
 * out of dot(d, n) and dot(d, qx), as n and qx are horizontal. Contraction is off here and in
 * crowd_billboard_texels: the same pixel of the same billboard then gives the same texel in
 * every pass and lane. */
inline CrowdSpans crowd_billboard_spans(__constant CrowdFrame* f, float8 x, float8 z, float8 nx, float8 nz,
                                        float8 v0, float8 v1, int8 origin) {
#pragma OPENCL FP_CONTRACT OFF
  CrowdSpans s;
  s.den0 = f->ray0[0] * nx + f->ray0[2] * nz;
  s.den_x = f->ray_dx[0] * nx + f->ray_dx[2] * nz;
  s.den_y = f->ray_dy[0] * nx + f->ray_dy[2] * nz;
  s.along0 = f->ray0[0] * nz - f->ray0[2] * nx; /* qx = (nz, 0, -nx) */
  s.along_x = f->ray_dx[0] * nz - f->ray_dx[2] * nx;
  s.along_y = f->ray_dy[0] * nz - f->ray_dy[2] * nx;
  s.k = (x - f->position[0]) * nx + (z - f->position[2]) * nz;
  s.u0 = (f->position[0] - x) * nz - (f->position[2] - z) * nx;
  s.v1 = v1;
  s.v_scale = 1.0f / (v1 - v0);
  s.origin = origin;
  return s;
}

/* The crossings of quads scaled by s about their base: the quad s times as wide (the offset
 * along qx over s gives the unscaled u) and its rows s times as high. */
inline void crowd_scale_spans(CrowdSpans* s, float8 scale) {
#pragma OPENCL FP_CONTRACT OFF
  const float8 inv = 1.0f / scale;
  s->along0 *= inv;
  s->along_x *= inv;
  s->along_y *= inv;
  s->u0 *= inv;
  s->v1 *= scale;
  s->v_scale *= inv;
}

/* The atlas texel each lane's pixel (x, y) sees of its lane's billboard, or -1 outside the
 * quad, and in *t the ray parameter (the depth along the camera axis). A walk (the billboard
 * pass's or a tile's) puts one billboard in every lane and eight rows of a column in the
 * lanes: one vector division and conversion for eight pixels, where a CPU compiler vectorizes
 * none of a work-item's scalar code. */
inline int8 crowd_billboard_texels(__constant CrowdFrame* f, const CrowdSpans* s, float8 x, float8 y,
                                   float8* t) {
#pragma OPENCL FP_CONTRACT OFF
  const float8 den = (s->den0 + x * s->den_x) + y * s->den_y;
  *t = s->k / den;
  const float8 along = (s->along0 + x * s->along_x) + y * s->along_y;
  const float8 rise = (f->ray0[1] + x * f->ray_dx[1]) + y * f->ray_dy[1]; /* d.y */
  const float8 u = (s->u0 + *t * along + f->half_width) * f->u_scale;
  const float8 v = (s->v1 - (f->position[1] + *t * rise)) * s->v_scale;
  const int8 inside = fabs(den) >= 1e-12f & u >= 0.0f & u < 1.0f & v >= 0.0f & v < 1.0f;
  /* Lanes outside are masked below: their conversions may be of anything. */
  const int8 tx = min(convert_int8(u * (float)f->cell), f->cell - 1);
  const int8 ty = min(convert_int8(v * (float)f->cell), f->cell - 1);
  return select((int8)(-1), s->origin + tx * f->cell + ty, inside);
}

/* The camera ray through pixel (x, y)'s centre (y grows downwards), scaled to one unit along
 * the camera axis, so a ray parameter is the distance along that axis (z). Linear in x, y. */
inline float3 crowd_pixel_ray(__constant CrowdFrame* f, int x, int y) {
  return (float3)(f->ray0[0], f->ray0[1], f->ray0[2]) +
         (float)x * (float3)(f->ray_dx[0], f->ray_dx[1], f->ray_dx[2]) +
         (float)y * (float3)(f->ray_dy[0], f->ray_dy[1], f->ray_dy[2]);
}

/* A world point in camera space: along right, up and forward (z, the depth). */
inline float3 crowd_view_space(__constant CrowdFrame* f, float3 p) {
  const float3 rel = p - crowd_camera(f);
  return (float3)(dot(rel, (float3)(f->right[0], f->right[1], f->right[2])),
                  dot(rel, (float3)(f->up[0], f->up[1], f->up[2])), dot(rel, crowd_forward(f)));
}

/* A camera-space point in front of the camera on the screen: pixel coordinates and z. */
inline float3 crowd_project_view(__constant CrowdFrame* f, float3 c) {
  const float iz = 1.0f / c.z; /* one division per point: paid per vertex */
  return (float3)(0.5f * f->width + c.x * iz * f->focal[0], 0.5f * f->height - c.y * iz * f->focal[1], c.z);
}

/* A vertex as the triangle pass reads it: on the screen with w = 0, or, nearer than the near
 * plane (where it has no usable screen position), its camera-space position with w = 1. */
inline float4 crowd_screen_vertex(__constant CrowdFrame* f, float3 c) {
  return c.z < f->near_plane ? (float4)(c, 1.0f) : (float4)(crowd_project_view(f, c), 0.0f);
}

#endif
