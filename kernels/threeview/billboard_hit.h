#ifndef TRIVIEW_BILLBOARD_HIT_H
#define TRIVIEW_BILLBOARD_HIT_H
/* The billboard tier of objects. Once per instance and frame (threeview_bins.cl), the view
 * atlas cell facing the camera is picked by the direction from the object's axis to the eye
 * (the nearest slice, the stack holding its elevation), and kept, two bytes; the quad that
 * cell was projected onto (the vertical plane through the axis) is set up in world space
 * from it; a pixel's ray then meets the plane, and the texel there, if opaque, is the hit
 * (threeview_trace.cl). */
#include "threeview/affine.h"
#include "threeview/billboard_quad.h"
#include "threeview/trace_shared.h"

/* A billboard quad in world space, and where its cell lies in the texels. */
typedef struct {
  TvQuadEdges edges;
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
  const TvQuadEdges object_quad = tv_cell_quad((float3)(b->axis[0], b->axis[1], b->axis[2]), b->half_width,
                                               (float3)(shape.x, 0.0f, shape.y), shape.z, shape.w);
  TvBillboardQuad q;
  q.edges.corner = instance_to_world(placement, instance, object_quad.corner);
  q.edges.u = linear3(placement->to_world, object_quad.u);
  q.edges.v = linear3(placement->to_world, object_quad.v);
  *corner_count = extent.x > extent.y ? 0 : 4;
  for (int k = 0; k < 4; ++k)
    corners[k] = q.edges.corner + (k & 1 ? extent.y : extent.x) * q.edges.u +
                 (k & 2 ? extent.w : extent.z) * q.edges.v;
  q.cell_side = b->cell;
  q.row_texels = b->slices * b->cell;
  q.first_texel =
      b->texel_offset + (cell / b->slices) * b->cell * q.row_texels + (cell % b->slices) * b->cell;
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
  const float3 c = tv_quad_crossing(q->edges, origin, dir);
  if (!(c.x > near_t && c.x < best_t)) return hit;
  if (!(c.y >= 0.0f && c.y < 1.0f && c.z >= 0.0f && c.z < 1.0f)) return hit;
  const int texel = tv_cell_texel(c.y, c.z, q->cell_side, q->first_texel, q->row_texels);
  if (texels[2 * texel].w < 0.5f) return hit;
  hit.t = c.x;
  hit.texel = texel;
  return hit;
}

#endif
