#ifndef TRIVIEW_AFFINE_H
#define TRIVIEW_AFFINE_H
/* Points, directions and normals between world and an instance's object space (TraceInstance,
 * TracePlacement: a row-major 3x3 linear part, then the instance's position), for the OpenCL
 * passes. raster_frame.glsl does the same for the raster path. */
#include "threeview/trace_shared.h"

inline float3 load3(const float* v) { return (float3)(v[0], v[1], v[2]); }

inline float3 linear3(const float* m, const float3 v) {
  return (float3)(m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
                  m[6] * v.x + m[7] * v.y + m[8] * v.z);
}

inline float3 instance_to_world(const TracePlacement* p, const TraceInstance* i, const float3 x) {
  return linear3(p->to_world, x) + load3(i->position);
}

inline float3 instance_to_object(const TracePlacement* p, const TraceInstance* i, const float3 x) {
  return linear3(p->to_object, x - load3(i->position));
}

#endif
