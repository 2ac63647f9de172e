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
 * against the frustum directly, visible characters are impostors. */
#pragma OPENCL FP_CONTRACT OFF /* texel lookup as the host computes it */
#include "crowd_shared.h"

#ifndef LOD_MAP
#define LOD_MAP 1
#endif

inline float plane_distance(__constant CrowdFrame* f, int k, float3 p)
{
    return f->planes[k][0] * p.x + f->planes[k][1] * p.y + f->planes[k][2] * p.z + f->planes[k][3];
}

/* Whether a sphere of radius r about p touches the frustum (conservative at the corners). */
inline int sphere_in_frustum(__constant CrowdFrame* f, float3 p, float r)
{
    for (int k = 0; k < 6; ++k)
        if (plane_distance(f, k, p) < -r) return 0;
    return 1;
}

inline float lod_weight(__constant CrowdFrame* f, float3 p)
{
    if (!sphere_in_frustum(f, p, f->radius)) return 0.0f;
    const float3 cam = (float3)(f->position[0], f->position[1], f->position[2]);
    const float3 forward = (float3)(f->forward[0], f->forward[1], f->forward[2]);
    const float z = dot(p - cam, forward);
    return clamp((f->far_plane - z) / f->far_plane, 0.0f, 1.0f);
}

__kernel void crowd_lod_map(__constant CrowdFrame* f, __global float* map)
{
    const int i = get_global_id(0), j = get_global_id(1);
    if (i >= f->lod_size || j >= f->lod_size) return;
    const float x = f->area_min[0] + (i + 0.5f) * (f->area_max[0] - f->area_min[0]) / f->lod_size;
    const float z = f->area_min[1] + (j + 0.5f) * (f->area_max[1] - f->area_min[1]) / f->lod_size;
    map[j * f->lod_size + i] = lod_weight(f, (float3)(x, f->center_y, z));
}

inline int lod_texel(float v, float lo, float hi, int size)
{
    return clamp((int)floor((v - lo) / (hi - lo) * size), 0, size - 1);
}

__kernel void crowd_detail(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                           __global const float* map, __global uchar* tier)
{
    const int i = get_global_id(0);
    if (i >= f->count) return;
    const CrowdCharacter c = characters[i];
#if LOD_MAP
    const int tx = lod_texel(c.x, f->area_min[0], f->area_max[0], f->lod_size);
    const int tz = lod_texel(c.z, f->area_min[1], f->area_max[1], f->lod_size);
    const float w = map[tz * f->lod_size + tx];
    /* Geometry where the map says near and an impostor would show its texels (the metric the
     * crowd paper proposes beyond its threshold): else the impostor looks the same for less. */
    const float3 cam = (float3)(f->position[0], f->position[1], f->position[2]);
    const float depth = dot((float3)(c.x, f->center_y, c.z) - cam, (float3)(f->forward[0], f->forward[1], f->forward[2]));
    tier[i] = w > f->threshold && depth < f->geometry_depth ? CROWD_TIER_GEOMETRY
              : w > f->visibility                           ? CROWD_TIER_IMPOSTOR
                                                            : CROWD_TIER_CULLED;
#else
    tier[i] = sphere_in_frustum(f, (float3)(c.x, f->center_y, c.z), f->radius) ? CROWD_TIER_IMPOSTOR
                                                                                : CROWD_TIER_CULLED;
#endif
}
