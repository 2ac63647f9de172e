#ifndef TRIVIEW_CROWD_GROUND_H
#define TRIVIEW_CROWD_GROUND_H
/* The ground plane's depth along pixel rays, the depth a fragment must be nearer than to be
 * seen: in lanes for the tile pass, one pixel at a time for the triangles' shade walk.
 * Included by crowd_geometry.cl and crowd_tiles.cl. */
#include "crowd/crowd_shared.h"

/* The ground's depth along eight pixel rays whose y components are dy (from the camera), in
 * lanes: infinite where a ray does not see the ground. */
inline float8 ground_depths(__constant CrowdFrame* f, float8 dy) {
  const float8 z = -f->position[1] / dy;
  const int8 seen = (dy < 0.0f) & (z >= f->near_plane) & (z <= f->far_plane);
  return f->ground && f->position[1] > 0.0f ? select((float8)(INFINITY), z, seen) : (float8)(INFINITY);
}

/* The ground's depth at a pixel's ray d, as its lane of ground_depths finds it. */
inline float ground_depth(__constant CrowdFrame* f, float3 d) { return ground_depths(f, (float8)(d.y)).s0; }

#endif
