/* For the tests: the crowd's view selection (crowd_billboard.h), probed. Build options:
 * crowd_options.h. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_billboard.h"

/* For the tests: the view (slice, stack) crowd_select_views picks for each model-space
 * direction, eight per work-item. */
__kernel void crowd_view_probe(__constant CrowdFrame* f, __global const float4* directions,
                               __global int2* views, const int count) {
  const int i0 = 8 * get_global_id(0);
  if (i0 >= count) return;
  float d[3][8];
  for (int k = 0; k < 8; ++k) {
    const float3 v = normalize(directions[min(i0 + k, count - 1)].xyz);
    d[0][k] = v.x, d[1][k] = v.y, d[2][k] = v.z;
  }
  int picked[8];
  vstore8(crowd_select_views(f, vload8(0, d[0]), vload8(0, d[1]), vload8(0, d[2])), 0, picked);
  for (int k = 0; k < 8 && i0 + k < count; ++k)
    views[i0 + k] = (int2)(picked[k] % f->slices, picked[k] / f->slices);
}
