/* 3-view bake: per view, conservative near/far intervals over every texel footprint, the
 * surfaces seen at texel centres, and cylinder variations. One work-item per triangle for the
 * rasterizing passes; int atomics on order-preserving keys, so the result does not depend on
 * the order in which work-items run. */
#include "bake_shared.h"

inline int float_key(const float f)
{
    const int bits = as_int(f);
    return bits >= 0 ? bits : bits ^ 0x7fffffff;
}

/* The triangle in view coordinates: a, b in texels from the view origin, d in object units. */
typedef struct {
    float a[3], b[3], d[3];
} ViewTriangle;

inline ViewTriangle view_triangle(__global const float* positions, __global const uint* indices, const int t,
                                  const BakeView view)
{
    ViewTriangle tri;
    for (int k = 0; k < 3; ++k) {
        const uint v = indices[3 * t + k];
        tri.a[k] = (positions[3 * v + view.axis_a] - view.origin_a) / view.h;
        tri.b[k] = (positions[3 * v + view.axis_b] - view.origin_b) / view.h;
        tri.d[k] = positions[3 * v + view.axis_d];
    }
    return tri;
}

/* Separating-axis test of the triangle against the square [lo, hi] (texel units). The
 * square's own axes are covered by the caller's bounding-box loop. */
inline bool overlaps_square(const ViewTriangle* tri, const float2 lo, const float2 hi)
{
    const float2 centre = 0.5f * (lo + hi), extent = 0.5f * (hi - lo);
    for (int e = 0; e < 3; ++e) {
        const int f = (e + 1) % 3;
        const float2 n = (float2)(tri->b[e] - tri->b[f], tri->a[f] - tri->a[e]);
        float t_min = INFINITY, t_max = -INFINITY;
        for (int k = 0; k < 3; ++k) {
            const float t = n.x * tri->a[k] + n.y * tri->b[k];
            t_min = fmin(t_min, t);
            t_max = fmax(t_max, t);
        }
        const float c = dot(n, centre), r = fabs(n.x) * extent.x + fabs(n.y) * extent.y;
        if (t_max < c - r || t_min > c + r) return false;
    }
    return true;
}

__kernel void bake_intervals(__global const float* positions, __global const uint* indices, const BakeView view,
                             __global int* near_key, __global int* far_key)
{
    const int t = get_global_id(0);
    if (t >= view.triangles) return;
    const ViewTriangle tri = view_triangle(positions, indices, t, view);

    const float g = view.guard / view.h; /* guard in texels */
    const float a_min = fmin(fmin(tri.a[0], tri.a[1]), tri.a[2]), a_max = fmax(fmax(tri.a[0], tri.a[1]), tri.a[2]);
    const float b_min = fmin(fmin(tri.b[0], tri.b[1]), tri.b[2]), b_max = fmax(fmax(tri.b[0], tri.b[1]), tri.b[2]);
    const float d_min = fmin(fmin(tri.d[0], tri.d[1]), tri.d[2]), d_max = fmax(fmax(tri.d[0], tri.d[1]), tri.d[2]);
    const int i0 = max(0, (int)floor(a_min - g)), i1 = min(view.width - 1, (int)floor(a_max + g));
    const int j0 = max(0, (int)floor(b_min - g)), j1 = min(view.height - 1, (int)floor(b_max + g));

    /* Depth is linear over the triangle's plane: d = d0 + slope . ((a, b) - (a0, b0)). A plane
     * seen edge-on has no usable slope; its vertex range is then the bound. */
    const float ea1 = tri.a[1] - tri.a[0], eb1 = tri.b[1] - tri.b[0], ed1 = tri.d[1] - tri.d[0];
    const float ea2 = tri.a[2] - tri.a[0], eb2 = tri.b[2] - tri.b[0], ed2 = tri.d[2] - tri.d[0];
    const float area2 = ea1 * eb2 - ea2 * eb1;
    const float scale = fabs(ea1 * eb2) + fabs(ea2 * eb1);
    const bool has_slope = fabs(area2) > 1e-4f * scale && fabs(area2) > 0.0f;
    const float slope_a = has_slope ? (ed1 * eb2 - ed2 * eb1) / area2 : 0.0f;
    const float slope_b = has_slope ? (ea1 * ed2 - ea2 * ed1) / area2 : 0.0f;

    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            const float2 lo = (float2)(i - g, j - g), hi = (float2)(i + 1 + g, j + 1 + g);
            if (!overlaps_square(&tri, lo, hi)) continue;
            float near = d_min, far = d_max;
            if (has_slope) {
                /* Range of the plane over the square: at its corners. */
                const float d_lo = tri.d[0] + slope_a * ((slope_a > 0 ? lo.x : hi.x) - tri.a[0]) +
                                   slope_b * ((slope_b > 0 ? lo.y : hi.y) - tri.b[0]);
                const float d_hi = tri.d[0] + slope_a * ((slope_a > 0 ? hi.x : lo.x) - tri.a[0]) +
                                   slope_b * ((slope_b > 0 ? hi.y : lo.y) - tri.b[0]);
                if (d_lo - view.guard <= far && d_hi + view.guard >= near) {
                    near = fmax(near, d_lo);
                    far = fmin(far, d_hi);
                }
            }
            const int texel = j * view.width + i;
            atomic_min(&near_key[texel], float_key(near - view.guard));
            atomic_max(&far_key[texel], float_key(far + view.guard));
        }
}

/* Surfaces seen at texel centres. pass 0: the nearest and farthest depth at each centre;
 * pass 1: the smallest triangle index reaching that depth (a deterministic tie-break). */
__kernel void bake_centers(__global const float* positions, __global const uint* indices, const BakeView view,
                           const int pass, __global int* front_key, __global int* back_key,
                           __global int* front_id, __global int* back_id)
{
    const int t = get_global_id(0);
    if (t >= view.triangles) return;
    const ViewTriangle tri = view_triangle(positions, indices, t, view);
    const float area2 = (tri.a[1] - tri.a[0]) * (tri.b[2] - tri.b[0]) - (tri.a[2] - tri.a[0]) * (tri.b[1] - tri.b[0]);
    if (area2 == 0.0f) return; /* edge-on: seen at no centre */

    const float a_min = fmin(fmin(tri.a[0], tri.a[1]), tri.a[2]), a_max = fmax(fmax(tri.a[0], tri.a[1]), tri.a[2]);
    const float b_min = fmin(fmin(tri.b[0], tri.b[1]), tri.b[2]), b_max = fmax(fmax(tri.b[0], tri.b[1]), tri.b[2]);
    const int i0 = max(0, (int)ceil(a_min - 0.5f)), i1 = min(view.width - 1, (int)floor(a_max - 0.5f));
    const int j0 = max(0, (int)ceil(b_min - 0.5f)), j1 = min(view.height - 1, (int)floor(b_max - 0.5f));
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            const float pa = i + 0.5f, pb = j + 0.5f;
            /* Barycentric weights from edge functions; inside when all agree with the area's sign. */
            const float w0 = ((tri.a[1] - pa) * (tri.b[2] - pb) - (tri.a[2] - pa) * (tri.b[1] - pb)) / area2;
            const float w1 = ((tri.a[2] - pa) * (tri.b[0] - pb) - (tri.a[0] - pa) * (tri.b[2] - pb)) / area2;
            const float w2 = 1.0f - w0 - w1;
            if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
            const int key = float_key(w0 * tri.d[0] + w1 * tri.d[1] + w2 * tri.d[2]);
            const int texel = j * view.width + i;
            if (pass == 0) {
                atomic_min(&front_key[texel], key);
                atomic_max(&back_key[texel], key);
            } else {
                if (key == front_key[texel]) atomic_min(&front_id[texel], t);
                if (key == back_key[texel]) atomic_min(&back_id[texel], t);
            }
        }
}

/* Cylinder variations inside the silhouette: how far below a texel's near depth (beyond its
 * far depth) any surface comes within the cylinder reach. The disk of the reach is covered
 * by a few rectangles (chosen on the host); each is a separable window min/max, a row pass
 * then a column pass that folds into the running result. */
inline float near_or_inf(__global const float* near, __global const float* far, const int texel)
{
    return near[texel] <= far[texel] ? near[texel] : INFINITY;
}

inline float far_or_minus_inf(__global const float* near, __global const float* far, const int texel)
{
    return near[texel] <= far[texel] ? far[texel] : -INFINITY;
}

__kernel void cylinder_rows(__global const float* near, __global const float* far, const BakeView view,
                            const int half_width, __global float* row_low, __global float* row_high)
{
    const int i = get_global_id(0), j = get_global_id(1);
    if (i >= view.width || j >= view.height) return;
    float low = INFINITY, high = -INFINITY;
    for (int x = max(0, i - half_width); x <= min(view.width - 1, i + half_width); ++x) {
        low = fmin(low, near_or_inf(near, far, j * view.width + x));
        high = fmax(high, far_or_minus_inf(near, far, j * view.width + x));
    }
    row_low[j * view.width + i] = low;
    row_high[j * view.width + i] = high;
}

__kernel void cylinder_columns(__global const float* row_low, __global const float* row_high, const BakeView view,
                               const int half_height, __global float* low, __global float* high)
{
    const int i = get_global_id(0), j = get_global_id(1);
    if (i >= view.width || j >= view.height) return;
    const int texel = j * view.width + i;
    float l = low[texel], h = high[texel];
    for (int y = max(0, j - half_height); y <= min(view.height - 1, j + half_height); ++y) {
        l = fmin(l, row_low[y * view.width + i]);
        h = fmax(h, row_high[y * view.width + i]);
    }
    low[texel] = l;
    high[texel] = h;
}

__kernel void cylinder_finish(__global const float* near, __global const float* far, const BakeView view,
                              __global float* cyl_front, __global float* cyl_back)
{
    const int i = get_global_id(0), j = get_global_id(1);
    if (i >= view.width || j >= view.height) return;
    const int texel = j * view.width + i;
    const bool inside = near[texel] <= far[texel];
    /* cyl_* hold the window's lowest near and highest far on entry. */
    cyl_front[texel] = inside ? near[texel] - cyl_front[texel] : 0.0f;
    cyl_back[texel] = inside ? cyl_back[texel] - far[texel] : 0.0f;
}
