#ifndef TRIVIEW_BILLBOARD_HIT_H
#define TRIVIEW_BILLBOARD_HIT_H
/* The billboard tier of objects. Once per instance and frame (threeview_bins.cl), the view
 * atlas cell facing the camera is picked by the direction from the object's axis to the eye
 * (the nearest slice, the stack holding its elevation), and kept, two bytes; the quad that
 * cell was projected onto (the vertical plane through the axis) is set up in world space
 * from it; a pixel's ray then meets the plane, and the texel there, if opaque, is the hit
 * (threeview_trace.cl). */
#include "threeview/affine.h"
#include "threeview/trace_shared.h"

/* A billboard quad in world space: corner, the dual basis of its edges (u and v in [0, 1]
 * across it, v from the bottom), its plane's normal, and where its cell lies in the texels. */
typedef struct {
  float3 corner, du, dv, normal;
  int first_texel, cell_side, row_texels;
} TvBillboardQuad;

/* The atlas cell of `b` facing `eye` (stack * slices + slice): the slice nearest the direction
 * from the object's axis to the eye, the stack holding its elevation. */
inline int tv_billboard_cell(__global const TraceBillboard* b, const TracePlacement* placement,
                             const TraceInstance* instance, const float3 eye) {
  const float3 to_eye = instance_to_object(placement, instance, eye) -
                        (float3)(b->axis[0], b->axis[1], b->axis[2]) - (float3)(0.0f, b->center_y, 0.0f);
  const float two_pi = 6.28318530718f;
  const int slice =
      ((int)floor(atan2(to_eye.x, to_eye.z) / two_pi * b->slices + 0.5f) % b->slices + b->slices) % b->slices;
  const float elevation = atan2(to_eye.y, length(to_eye.xz));
  const int stack = clamp((int)floor((elevation - b->elevation_min) / b->elevation_step), 0, b->stacks - 1);
  return stack * b->slices + slice;
}

/* Cell `cell`'s quad for the instance (the cell's texels projected onto the vertical plane
 * through the axis), and the four world corners of the part of it the cell's opaque texels
 * cover (`cells`: TraceAssets::billboard_cells); *corner_count is 0 where it has none. The
 * bins set it up once per instance for its rectangle, the trace again where a pixel may hit. */
inline TvBillboardQuad tv_billboard_quad(__global const TraceBillboard* b, __global const float4* cells,
                                         const TracePlacement* placement, const TraceInstance* instance,
                                         const int cell, float3 corners[4], int* corner_count) {
  const float4 extent = cells[2 * (b->cell_extents + cell)], shape = cells[2 * (b->cell_extents + cell) + 1];
  const float3 r = (float3)(shape.x, 0.0f, shape.y), axis = (float3)(b->axis[0], b->axis[1], b->axis[2]);
  const float3 origin =
      instance_to_world(placement, instance, axis - b->half_width * r + (float3)(0.0f, shape.z, 0.0f));
  const float3 u = linear3(placement->to_world, 2.0f * b->half_width * r),
               v = linear3(placement->to_world, (float3)(0.0f, shape.w - shape.z, 0.0f));
  *corner_count = extent.x > extent.y ? 0 : 4;
  for (int k = 0; k < 4; ++k)
    corners[k] = origin + (k & 1 ? extent.y : extent.x) * u + (k & 2 ? extent.w : extent.z) * v;
  const float uu = dot(u, u), uv = dot(u, v), vv = dot(v, v), det = uu * vv - uv * uv;
  const int slice = cell % b->slices, stack = cell / b->slices;
  TvBillboardQuad q;
  q.corner = origin;
  q.du = (vv * u - uv * v) / det;
  q.dv = (uu * v - uv * u) / det;
  q.normal = cross(u, v);
  q.cell_side = b->cell;
  q.row_texels = b->slices * b->cell;
  q.first_texel = b->texel_offset + stack * b->cell * q.row_texels + slice * b->cell;
  return q;
}

typedef struct {
  float t; /* world units along the ray; infinite on a miss */
  int texel;
} TvBillboardHit;

/* Where the ray from `origin` along unit `dir` meets an opaque texel of the quad, nearer than
 * `best_t`. */
inline TvBillboardHit tv_billboard_hit(const TvBillboardQuad* q, __global const float4* texels,
                                       const float3 origin, const float3 dir, const float near_t,
                                       const float best_t) {
  TvBillboardHit hit;
  hit.t = INFINITY;
  hit.texel = -1;
  const float facing = dot(dir, q->normal);
  if (facing == 0.0f) return hit;
  const float t = dot(q->corner - origin, q->normal) / facing;
  if (!(t > near_t && t < best_t)) return hit;
  const float3 p = origin + t * dir - q->corner;
  const float u = dot(p, q->du), v = dot(p, q->dv);
  if (!(u >= 0.0f && u < 1.0f && v >= 0.0f && v < 1.0f)) return hit;
  const int side = q->cell_side;
  const int x = min(side - 1, (int)(u * side)), y = min(side - 1, (int)((1.0f - v) * side));
  const int texel = q->first_texel + y * q->row_texels + x;
  if (texels[2 * texel].w < 0.5f) return hit;
  hit.t = t;
  hit.texel = texel;
  return hit;
}

#endif
