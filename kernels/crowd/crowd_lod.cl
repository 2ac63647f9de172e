/* Crowd passes 2 and 3: the LOD map and detail selection.
 *
 * LOD map: the view frustum, widened by the character's bounding radius, cut with the plane
 * of character centres (y = center_y) is a convex polygon; a texel inside it holds the paper's
 * equation 1, w = (z_far - z_p) / z_far with z_p the texel's distance along the camera axis
 * (linear on the plane, so the same as interpolating the polygon's vertex weights), and 0
 * outside. Detail selection reads each character's texel: geometry above `threshold`,
 * an impostor above `visibility`, else culled (step functions).
 *
 * LOD_MAP 0 (a one-tier crowd) skips the map: each character's bounding sphere is tested
 * against the frustum directly, visible characters are impostors.
 *
 * CROWD_SCALE 1 (crowd_options.h): characters of several sizes. The host widens `radius` to
 * the farthest any scaled sphere reaches from the unscaled centre, so both tests stay
 * conservative; a character s times the model's size is geometry out to s times the depth.
 *
 * CROSSFADE 1 (crowd_options.h; with the map only): a character in the band about the
 * geometry bound is crossfading, drawn as geometry or impostor pixel by pixel (crowd_fade.h). */
#pragma OPENCL FP_CONTRACT OFF /* texel lookup as the host computes it */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "crowd/crowd_view.h"
#include "common/crossfade.h"

#ifndef LOD_MAP
#define LOD_MAP 1
#endif

/* Whether spheres of radius r about (x, y, z), eight in lanes, touch the frustum
 * (conservative at the corners): -1 in a lane that does, 0 in one that does not. */
inline int8 spheres_in_frustum(__constant CrowdFrame* f, float8 x, float y, float8 z, float r) {
  int8 inside = (int8)(-1);
  for (int k = 0; k < 6; ++k)
    inside &= (f->planes[k][0] * x + f->planes[k][1] * y + f->planes[k][2] * z + f->planes[k][3]) >= -r;
  return inside;
}

/* Eight texels of a row per work-item, x in lanes: PoCL vectorizes none of a scalar
 * work-item's code, and a row of eight costs little more than one texel. */
__kernel void crowd_lod_map(__constant CrowdFrame* f, __global float* map) {
  const int i0 = 8 * get_global_id(0), j = get_global_id(1);
  if (i0 >= f->lod_size || j >= f->lod_size) return;
  const float8 i = (float8)((float)i0) + (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
  const float8 x = f->area_min[0] + (i + 0.5f) * (f->area_max[0] - f->area_min[0]) / f->lod_size;
  const float z = f->area_min[1] + (j + 0.5f) * (f->area_max[1] - f->area_min[1]) / f->lod_size;
  const float y = f->center_y;
  const int8 inside = spheres_in_frustum(f, x, y, z, f->radius);
  const float8 depth = (x - f->position[0]) * f->forward[0] + (y - f->position[1]) * f->forward[1] +
                       (z - f->position[2]) * f->forward[2];
  const float8 w = select((float8)(0.0f), clamp((f->far_plane - depth) / f->far_plane, 0.0f, 1.0f), inside);
  __global float* row = map + j * f->lod_size;
  if (i0 + 8 <= f->lod_size) {
    vstore8(w, 0, row + i0);
  } else {
    float lanes[8];
    vstore8(w, 0, lanes);
    for (int k = 0; i0 + k < f->lod_size; ++k) row[i0 + k] = lanes[k];
  }
}

inline int8 lod_texels(float8 v, float lo, float hi, int size) {
  return clamp(convert_int8(floor((v - lo) / (hi - lo) * size)), 0, size - 1);
}

/* Eight characters per work-item, in float8 lanes, as the map pass: the places, texel
 * lookups, depths and thresholds of eight cost little more than one's. */
__kernel void crowd_detail(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                           __global const float* map, __global uchar* tier) {
  const int i0 = 8 * get_global_id(0);
  if (i0 >= f->count) return;
  const int n = min(8, f->count - i0);
  float xs[8], zs[8];
  for (int k = 0; k < 8; ++k) { /* lanes past the end repeat the last character */
    const CrowdCharacter c = characters[i0 + min(k, n - 1)];
    xs[k] = c.x;
    zs[k] = c.z;
  }
  const float8 x = vload8(0, xs), z = vload8(0, zs);
  const float y = f->center_y;
#if LOD_MAP
  int texels[8];
  vstore8(lod_texels(z, f->area_min[1], f->area_max[1], f->lod_size) * f->lod_size +
              lod_texels(x, f->area_min[0], f->area_max[0], f->lod_size),
          0, texels);
  float ws[8];
  for (int k = 0; k < 8; ++k) ws[k] = map[texels[k]];
  const float8 w = vload8(0, ws);
  /* Geometry where the map says near and an impostor would show its texels (the metric the
   * crowd paper proposes beyond its threshold): else the impostor looks the same for less. */
  const float8 depth = (x - f->position[0]) * f->forward[0] + (y - f->position[1]) * f->forward[1] +
                       (z - f->position[2]) * f->forward[2];
#if CROWD_SCALE
  const uint8 ids = (uint8)((uint)i0) + convert_uint8(min((int8)(0, 1, 2, 3, 4, 5, 6, 7), n - 1));
  const float8 geometry_depth =
      f->geometry_depth * crowd_scale_lanes(f->seed, ids, f->scale_min, f->scale_range);
#else
  const float geometry_depth = f->geometry_depth;
#endif
  int8 t = select(select((int8)(CROWD_TIER_CULLED), (int8)(CROWD_TIER_IMPOSTOR), w > f->visibility),
                  (int8)(CROWD_TIER_GEOMETRY), w > f->threshold & depth < geometry_depth);
#if CROSSFADE
  /* Both bounds as one ratio r, below 1 exactly where the character is geometry (an
   * undefined term, w = threshold = 1, drops out of fmax). In the band about r = 1 the
   * impostor's share of its pixels rises from none to all; a share of none or all keeps the
   * tier above. */
  const float8 r = fmax(depth / geometry_depth, (1.0f - w) / (1.0f - f->threshold));
  const float lo = 1.0f - 0.5f * f->fade_band, hi = 1.0f + 0.5f * f->fade_band;
  const int8 share = convert_int8(rint(TV_FADE_LEVELS * (r - lo) / (hi - lo)));
  const int8 fading =
      (r >= lo) & (r < hi) & (w > f->visibility) & (share > 0) & (share < (int)TV_FADE_LEVELS);
  t = select(t, CROWD_TIER_CROSSFADE | (share << 3), fading); /* TRIVIEW_TIER_BYTE */
#endif
#else
  const int8 t = select((int8)(CROWD_TIER_CULLED), (int8)(CROWD_TIER_IMPOSTOR),
                        spheres_in_frustum(f, x, y, z, f->radius));
#endif
  if (n == 8) {
    vstore8(convert_uchar8(t), 0, tier + i0);
  } else {
    int lanes[8];
    vstore8(t, 0, lanes);
    for (int k = 0; k < n; ++k) tier[i0 + k] = (uchar)lanes[k];
  }
}
