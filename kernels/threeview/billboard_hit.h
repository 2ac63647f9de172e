#ifndef TRIVIEW_BILLBOARD_HIT_H
#define TRIVIEW_BILLBOARD_HIT_H
/* The billboard tier of objects. Once per instance and frame (threeview_bins.cl), the view
 * atlas cell facing the camera is picked by the direction from the object's axis to the eye
 * (the nearest slice, the stack holding its elevation), and the quad that cell was projected
 * onto (the vertical plane through the axis) is set up in world space; a pixel's ray then
 * meets the plane, and the texel there, if opaque, is the hit (threeview_trace.cl). */
#include "threeview/affine.h"
#include "threeview/trace_shared.h"

/* A billboard quad in world space: corner, the dual basis of its edges (u and v in [0, 1]
 * across it, v from the bottom), its plane's normal, and where its cell lies in the texels. */
typedef struct {
  float4 corner_cell;  /* xyz the bottom-left corner; w the cell's first texel (as int bits) */
  float4 du_cell_side; /* xyz u's gradient; w texels per cell side (as int bits) */
  float4 dv_row;       /* xyz v's gradient; w texels per atlas row (as int bits) */
  float4 normal;       /* xyz the plane's normal (unnormalized); w unused */
} TvBillboardQuad;

/* The quad of `b` for `instance` seen from `eye`, and its four world corners. */
inline TvBillboardQuad tv_billboard_quad(const TraceBillboard* b, const TraceInstance instance,
                                         const float3 eye, float3 corners[4]) {
  const float3 axis = load3(b->axis);
  const float3 to_eye = affine_point(instance.to_object, eye) - axis - (float3)(0.0f, b->center_y, 0.0f);
  const float two_pi = 6.28318530718f;
  const int slice =
      ((int)floor(atan2(to_eye.x, to_eye.z) / two_pi * b->slices + 0.5f) % b->slices + b->slices) % b->slices;
  const float elevation = atan2(to_eye.y, length(to_eye.xz));
  const int stack = clamp((int)floor((elevation - b->elevation_min) / b->elevation_step), 0, b->stacks - 1);
  const float a = two_pi * slice / b->slices;
  const float3 r = (float3)(cos(a), 0.0f, -sin(a));
  const float bottom = b->stack_v[2 * stack], top = b->stack_v[2 * stack + 1];
  for (int k = 0; k < 4; ++k)
    corners[k] = affine_point(instance.to_world, axis + (k & 1 ? b->half_width : -b->half_width) * r +
                                                     (float3)(0.0f, k & 2 ? top : bottom, 0.0f));
  const float3 u = corners[1] - corners[0], v = corners[2] - corners[0];
  const float uu = dot(u, u), uv = dot(u, v), vv = dot(v, v), det = uu * vv - uv * uv;
  TvBillboardQuad q;
  const int row = b->slices * b->cell;
  const int first = b->texel_offset + stack * b->cell * row + slice * b->cell;
  q.corner_cell = (float4)(corners[0], as_float(first));
  q.du_cell_side = (float4)((vv * u - uv * v) / det, as_float(b->cell));
  q.dv_row = (float4)((uu * v - uv * u) / det, as_float(row));
  q.normal = (float4)(cross(u, v), 0.0f);
  return q;
}

typedef struct {
  float t; /* world units along the ray; infinite on a miss */
  int texel;
} TvBillboardHit;

/* Where the ray from `origin` along unit `dir` meets an opaque texel of the quad, nearer than
 * `best_t`. */
inline TvBillboardHit tv_billboard_hit(__global const TvBillboardQuad* q, __global const float4* texels,
                                       const float3 origin, const float3 dir, const float near_t,
                                       const float best_t) {
  TvBillboardHit hit;
  hit.t = INFINITY;
  hit.texel = -1;
  const float4 c = q->corner_cell, n = q->normal;
  const float facing = dot(dir, n.xyz);
  if (facing == 0.0f) return hit;
  const float t = dot(c.xyz - origin, n.xyz) / facing;
  if (!(t > near_t && t < best_t)) return hit;
  const float3 p = origin + t * dir - c.xyz;
  const float4 du = q->du_cell_side, dv = q->dv_row;
  const float u = dot(p, du.xyz), v = dot(p, dv.xyz);
  if (!(u >= 0.0f && u < 1.0f && v >= 0.0f && v < 1.0f)) return hit;
  const int cell = as_int(du.w);
  const int x = min(cell - 1, (int)(u * cell)), y = min(cell - 1, (int)((1.0f - v) * cell));
  const int texel = as_int(c.w) + y * as_int(dv.w) + x;
  if (texels[2 * texel].w < 0.5f) return hit;
  hit.t = t;
  hit.texel = texel;
  return hit;
}

#endif
