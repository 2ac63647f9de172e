/* Crowd passes 5 and 6: billboards and near geometry rasterized into a visibility buffer,
 * then shaded by the resolve pass from the (depth, id) that won each pixel: the billboard's
 * texel (its view and quad worked out again from the character), the near triangle's
 * attributes, or ground or sky. A far billboard's setup is most of its work, so its pixel or
 * two are shaded that way; a near one covers many pixels and is walked again instead.
 *
 * Visibility: per pixel a (depth, id) pair, the smallest winning, so the image never depends
 * on the order work-items run in. With 64-bit atomics (DEPTH_PASS 0) it is one atom_min of
 * depth bits << 32 | id (the pair's two 32-bit words, id first, as a little-endian ulong).
 * Without them the rasterizers run twice: DEPTH_PASS 1 takes the minimum depth, DEPTH_PASS 2
 * the minimum id among fragments at exactly that depth: the same pair.
 *
 * Build options: DEPTH_PASS 0/1/2, ANIMATED 0/1, TINT 0/1, SHADING 0/1/2, OUT_DEPTH,
 * OUT_NORMAL, OUT_INSTANCE 0/1. */
#if DEPTH_PASS == 0
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable
#pragma OPENCL EXTENSION cl_khr_int64_extended_atomics : enable
#endif
#include "tv_prelude_cl.h"
#include "crowd_shared.h"
#include "shading.h"

#ifndef DEPTH_PASS
#define DEPTH_PASS 0
#endif
#ifndef ANIMATED
#define ANIMATED 1
#endif
#ifndef TINT
#define TINT 1
#endif
#ifndef SHADING
#define SHADING 1
#endif
#ifndef OUT_DEPTH
#define OUT_DEPTH 0
#endif
#ifndef OUT_NORMAL
#define OUT_NORMAL 0
#endif
#ifndef OUT_INSTANCE
#define OUT_INSTANCE 0
#endif

#include "crowd_billboard.h"

inline void visibility_write(__global uint* visibility, int pixel, float depth, uint id)
{
    const uint d = as_uint(depth); /* depth > 0: its bits order as the floats do */
    /* A pixel's depth only ever falls, so a fragment behind the depth read here (however
     * stale) is behind the final one too: it skips the locked read-modify-write, most of an
     * occluded fragment's cost on a CPU. One 32-bit read, which cannot tear. */
    if (d > visibility[2 * pixel + 1]) return;
#if DEPTH_PASS == 0
    atom_min((volatile __global ulong*)visibility + pixel, ((ulong)d << 32) | (ulong)id);
#elif DEPTH_PASS == 1
    atomic_min(visibility + 2 * pixel + 1, d);
#else
    if (visibility[2 * pixel + 1] == d) atomic_min(visibility + 2 * pixel, id);
#endif
}

/* The pass that shades a pixel (the resolve pass, or the shade walk of what won it) also
 * clears it for the next frame: its cache line is already at hand, where a separate clear
 * would stream the whole buffer once more. */
inline void visibility_clear(__global uint* visibility, int pixel)
{
    vstore2((uint2)(CROWD_NO_HIT), pixel, visibility);
}

/* Inclusive pixel ranges whose centres may fall in [lo, hi], eight in lanes, clamped to [0,
 * size - 1]: ceil and floor by truncation of non-negative values, the same range for a
 * fraction of the cost of the library's rounding (paid per triangle and billboard). NaN
 * bounds give an empty range. The first pixels; the last in *last. */
inline int8 pixel_spans(float8 lo, float8 hi, int size, int8* last)
{
    const float8 l = lo - 0.5f, h = hi - 0.5f;
    const float8 c = min(l, (float)size);
    const int8 whole = convert_int8(c); /* masked where l <= 0, as below where h < 0 */
    *last = select((int8)(-1), convert_int8(min(h, (float)(size - 1))), h >= 0.0f);
    return select((int8)(0), whole - (convert_float8(whole) < c), l > 0.0f);
}

/* One range, as its lane of pixel_spans finds it. */
inline int2 pixel_span(float lo, float hi, int size)
{
    int8 last;
    const int8 first = pixel_spans((float8)(lo), (float8)(hi), size, &last);
    return (int2)(first.s0, last.s0);
}

/* A billboard's points base + a qx + h up in camera space (right, up, forward) as linear forms
 * in (a, h): a corner then costs three multiply-adds and one division. */
typedef struct {
    float3 base, along, rise;
} CrowdQuadForms;

inline CrowdQuadForms quad_forms(__constant CrowdFrame* f, float x, float z, float nx, float nz)
{
    const float3 right = (float3)(f->right[0], f->right[1], f->right[2]);
    const float3 up = (float3)(f->up[0], f->up[1], f->up[2]);
    const float3 forward = crowd_forward(f);
    const float3 rel = (float3)(x, 0.0f, z) - crowd_camera(f), qx = (float3)(nz, 0.0f, -nx);
    CrowdQuadForms q;
    q.base = (float3)(dot(rel, right), dot(rel, up), dot(rel, forward));
    q.along = (float3)(dot(qx, right), dot(qx, up), dot(qx, forward));
    q.rise = (float3)(right.y, up.y, forward.y);
    return q;
}

/* The screen rectangle of the points p[0 .. n - 1] in front of the near plane. */
inline int4 points_rect(__constant CrowdFrame* f, const float3* p, int n)
{
    float2 lo = (float2)(INFINITY), hi = (float2)(-INFINITY);
    for (int k = 0; k < n; ++k) {
        const float3 s = crowd_project_view(f, p[k]);
        lo = min(lo, s.xy);
        hi = max(hi, s.xy);
    }
    return (int4)(pixel_span(lo.x, hi.x, f->width), pixel_span(lo.y, hi.y, f->height));
}

/* The convex polygon v[0 .. n - 1] (camera space) cut to z >= near (Sutherland-Hodgman), as
 * a raster path clips: its up to n + 1 corners into out; returns how many. */
inline int cut_to_near_plane(__constant CrowdFrame* f, const float3* v, int n, float3* out)
{
    int kept = 0;
    for (int k = 0; k < n; ++k) {
        const float3 a = v[k], b = v[k + 1 == n ? 0 : k + 1];
        const int in_a = a.z >= f->near_plane, in_b = b.z >= f->near_plane;
        if (in_a) out[kept++] = a;
        if (in_a != in_b) {
            float3 c = a + (b - a) * ((f->near_plane - a.z) / (b.z - a.z));
            c.z = f->near_plane;
            out[kept++] = c;
        }
    }
    return kept;
}

/* The screen rectangle of the part of a billboard the near plane cuts: the part's corners
 * (a, h) cut to it, each projected. Its pixels behind the near plane are then left out one
 * by one, as the raster path clips. */
inline int4 cut_quad_rect(__constant CrowdFrame* f, const CrowdQuadForms* q, float2 a, float2 h)
{
    const float3 corner[4] = {q->base + a.x * q->along + h.x * q->rise, q->base + a.y * q->along + h.x * q->rise,
                              q->base + a.y * q->along + h.y * q->rise, q->base + a.x * q->along + h.y * q->rise};
    float3 kept[5];
    const int n = cut_to_near_plane(f, corner, 4, kept);
    return n ? points_rect(f, kept, n) : (int4)(0, -1, 0, -1);
}

/* Screen rectangles of eight billboards at (x, z) with normals (nx, 0, nz), in lanes: each the
 * part its cell's opaque texels cover (a in [a_lo, a_hi] along the quad, heights in [h_lo,
 * h_hi], worked out per cell when the atlas is loaded), so a walk skips the transparent
 * margins around the figure. Each camera-space coordinate of a point base + a qx + h up is
 * linear in (a, h), so its range over the box comes from the forms' ends, and x / z and
 * y / z over that range are extreme at its corners: two divisions a billboard. */
typedef struct {
    int8 x0, x1, y0, y1; /* inclusive; empty where x0 > x1 or y0 > y1 */
    int8 cut; /* lanes the near plane cuts: their rectangle is cut_quad_rect's */
} CrowdRects;

inline void form_range(float8 base, float8 along, float rise, float8 a_lo, float8 a_hi, float8 h_lo, float8 h_hi,
                       float8* lo, float8* hi)
{
    const float8 a0 = a_lo * along, a1 = a_hi * along, h0 = h_lo * rise, h1 = h_hi * rise;
    *lo = base + min(a0, a1) + min(h0, h1);
    *hi = base + max(a0, a1) + max(h0, h1);
}

inline CrowdRects billboard_rects(__constant CrowdFrame* f, float8 x, float8 z, float8 nx, float8 nz, float8 a_lo,
                                  float8 a_hi, float8 h_lo, float8 h_hi)
{
    const float8 rx = x - f->position[0], rz = z - f->position[2];
    const float ry = -f->position[1]; /* bases are on the ground */
    float8 lo_x, hi_x, lo_y, hi_y, lo_z, hi_z; /* camera space: right, up, forward */
    form_range(rx * f->right[0] + ry * f->right[1] + rz * f->right[2], nz * f->right[0] - nx * f->right[2], f->right[1],
               a_lo, a_hi, h_lo, h_hi, &lo_x, &hi_x);
    form_range(rx * f->up[0] + ry * f->up[1] + rz * f->up[2], nz * f->up[0] - nx * f->up[2], f->up[1], a_lo, a_hi, h_lo,
               h_hi, &lo_y, &hi_y);
    form_range(rx * f->forward[0] + ry * f->forward[1] + rz * f->forward[2], nz * f->forward[0] - nx * f->forward[2],
               f->forward[1], a_lo, a_hi, h_lo, h_hi, &lo_z, &hi_z);
    const int8 empty = (a_lo > a_hi) | (hi_z < f->near_plane); /* an empty cell, or wholly behind the near plane */
    CrowdRects r;
    r.cut = ~empty & (lo_z <= f->near_plane);
    const float8 nearer = 1.0f / lo_z, farther = 1.0f / hi_z; /* of any sign where cut: masked */
    const float8 x0 = lo_x * select(farther, nearer, lo_x < 0.0f), x1 = hi_x * select(farther, nearer, hi_x > 0.0f);
    const float8 y0 = lo_y * select(farther, nearer, lo_y < 0.0f), y1 = hi_y * select(farther, nearer, hi_y > 0.0f);
    const float cx = 0.5f * f->width, cy = 0.5f * f->height;
    r.x0 = pixel_spans(cx + x0 * f->focal[0], cx + x1 * f->focal[0], f->width, &r.x1);
    r.y0 = pixel_spans(cy - y1 * f->focal[1], cy - y0 * f->focal[1], f->height, &r.y1);
    r.x1 = select(r.x1, (int8)(-1), empty | r.cut);
    return r;
}

/* The ground's depth along eight pixel rays whose y components are dy (from the camera), in
 * lanes: infinite where a ray does not see the ground. */
inline float8 ground_depths(__constant CrowdFrame* f, float8 dy)
{
    const float8 z = -f->position[1] / dy;
    const int8 seen = (dy < 0.0f) & (z >= f->near_plane) & (z <= f->far_plane);
    return f->ground && f->position[1] > 0.0f ? select((float8)(INFINITY), z, seen) : (float8)(INFINITY);
}

/* The ground's depth at a pixel's ray d, as its lane of ground_depths finds it. */
inline float ground_depth(__constant CrowdFrame* f, float3 d) { return ground_depths(f, (float8)(d.y)).s0; }

#define CROWD_OUTPUTS \
    __global float4 *out_color, __global float2 *out_depth, __global float4 *out_normal, __global int *out_instance
#define CROWD_OUTPUT_ARGS out_color, out_depth, out_normal, out_instance

/* The lit colour of a surface of colour albedo and normal n seen along the ray d. */
inline float3 shade_surface(__constant CrowdFrame* f, float3 d, float3 albedo, float3 n)
{
#if SHADING == 0
    return albedo;
#else
    float3 lit = albedo * (float3)(f->ambient[0], f->ambient[1], f->ambient[2]);
    /* Lambert needs only which side the eye is on: no square root per pixel. */
    const float3 to_eye = SHADING == 2 ? -normalize(d) : -d;
    const float3 nf = tv_facing(n, to_eye);
    for (int l = 0; l < f->light_count; ++l)
        lit += tv_light_term(albedo, nf, to_eye,
                             -(float3)(f->light_direction[l][0], f->light_direction[l][1], f->light_direction[l][2]),
                             (float3)(f->light_color[l][0], f->light_color[l][1], f->light_color[l][2]), SHADING == 2);
    return lit;
#endif
}

inline float4 sky_color(__constant CrowdFrame* f)
{
    return (float4)(f->background[0], f->background[1], f->background[2], f->background[3]);
}

inline void write_pixel(__constant CrowdFrame* f, int pixel, float3 d, int hit, float z, float3 albedo, float3 n,
                        int character, CROWD_OUTPUTS)
{
    out_color[pixel] = hit ? (float4)(shade_surface(f, d, albedo, n), 1.0f) : sky_color(f);
#if OUT_DEPTH
    out_depth[pixel] = hit ? (float2)(z, tv_gl_depth(z, f->near_plane, f->far_plane)) : (float2)(f->far_plane, 1.0f);
#endif
#if OUT_NORMAL
    out_normal[pixel] = hit ? (float4)(n, 0.0f) : (float4)(0.0f);
#endif
#if OUT_INSTANCE
    out_instance[pixel] = character;
#endif
}

inline float3 unpack_rgb8(uint c) { return (float3)(c & 255u, (c >> 8) & 255u, (c >> 16) & 255u) / 255.0f; }
inline float3 unpack_normal8(uint n) { return normalize(unpack_rgb8(n) * 2.0f - 1.0f); }

inline float3 billboard_tint(__constant CrowdFrame* f, uint id)
{
#if TINT
    return crowd_tint(f->seed, id);
#else
    return (float3)(1.0f);
#endif
}

/* A billboard pixel from its atlas texel a (colour, packed normal in the character's frame). */
inline void write_billboard_pixel(__constant CrowdFrame* f, int pixel, float3 d, float z, uint2 a, float3 tint,
                                  float2 cs, int id, CROWD_OUTPUTS)
{
    write_pixel(f, pixel, d, 1, z, unpack_rgb8(a.x) * tint, crowd_to_world(cs, unpack_normal8(a.y)), id,
                CROWD_OUTPUT_ARGS);
}

/* The alpha test reads `opaque`, one bit per atlas texel (alpha at least 0.5), not the 8-byte
 * texels: 64 times less memory to miss in, and the whole test of a fragment.
 * Eight impostors per work-item: their set-up (views, placement, screen rectangles) in lanes,
 * then each walked in turn.
 * SHADE 0: each billboard's fragments into the visibility buffer. SHADE 1: the walked
 * billboards (crowd_billboard_walked) shade the pixels they won; crowd_resolve shades the
 * others' pixels. */
__kernel void crowd_billboards(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                               __global const int* list, __global const float2* stack_v, __global const uint2* atlas,
                               __global const uint* opaque, __global const float4* cell_boxes,
                               __global int* views, __global uint* visibility, const int shade, CROWD_OUTPUTS)
{
    const int k0 = 8 * get_global_id(0);
    if (k0 >= f->impostor_count) return;
    const int n = min(8, f->impostor_count - k0);
    int ids[8], todo[8];
    float xs[8], zs[8];
    uint poses[8];
    int some = 0; /* lanes to walk */
    for (int i = 0; i < 8; ++i) { /* lanes past the end repeat the last impostor */
        const int id = list[k0 + min(i, n - 1)];
        const CrowdCharacter ch = characters[id];
        ids[i] = id;
        xs[i] = ch.x;
        zs[i] = ch.z;
        poses[i] = ch.pose;
        todo[i] = i < n && (!shade || crowd_billboard_walked(f, ch));
        some |= todo[i];
    }
    if (!some) return;
    const float8 x = vload8(0, xs), z = vload8(0, zs);
    int slice_stack[8];
    if (!shade) /* the views, chosen here and kept for the shade walk and the resolve pass */
        vstore8(crowd_view_toward(f->slices, f->stacks, f->elevation_min, f->elevation_step, vload8(0, poses),
                                  f->position[0] - x, (float8)(f->position[1] - f->center_y), f->position[2] - z),
                0, slice_stack);
    int3 view[8];
    float box[4][8];
    for (int i = 0; i < 8; ++i) {
        if (shade) {
            view[i] = vload3(ids[i], views); /* the depth pass's */
        } else {
            const int slice = slice_stack[i] % f->slices, stack = slice_stack[i] / f->slices;
            view[i] = (int3)(slice, stack, crowd_frame_of(f, poses[i]) * f->stacks + stack);
            if (i < n) vstore3(view[i], ids[i], views);
        }
        const float4 b = cell_boxes[view[i].z * f->slices + view[i].x];
        box[0][i] = b.x, box[1][i] = b.y, box[2][i] = b.z, box[3][i] = b.w;
    }
    float8 nx, nz;
    crowd_billboard_normals(f, x, z, vload8(0, poses), &nx, &nz);
    const CrowdRects r =
        billboard_rects(f, x, z, nx, nz, vload8(0, box[0]), vload8(0, box[1]), vload8(0, box[2]), vload8(0, box[3]));
    float nxs[8], nzs[8];
    vstore8(nx, 0, nxs);
    vstore8(nz, 0, nzs);
    int rects[5][8];
    vstore8(r.x0, 0, rects[0]);
    vstore8(r.x1, 0, rects[1]);
    vstore8(r.y0, 0, rects[2]);
    vstore8(r.y1, 0, rects[3]);
    vstore8(r.cut, 0, rects[4]);
    for (int i = 0; i < n; ++i) {
        if (!todo[i]) continue;
        const int id = ids[i];
        int4 rect = (int4)(rects[0][i], rects[1][i], rects[2][i], rects[3][i]);
        if (rects[4][i]) { /* the near plane cuts it */
            const CrowdQuadForms q = quad_forms(f, xs[i], zs[i], nxs[i], nzs[i]);
            rect = cut_quad_rect(f, &q, (float2)(box[0][i], box[1][i]), (float2)(box[2][i], box[3][i]));
        }
        if (rect.x > rect.y || rect.z > rect.w) continue; /* covers no pixel centre */
        const float3 tint = shade ? billboard_tint(f, (uint)id) : (float3)(1.0f);
        const float2 cs = shade ? crowd_heading_cs(poses[i]) : (float2)(1.0f, 0.0f); /* for normals */
        const float2 rows = stack_v[view[i].y];
        /* This billboard in every lane. */
        const CrowdSpans span = crowd_billboard_spans(f, (float8)(xs[i]), (float8)(zs[i]), (float8)(nxs[i]),
                                                      (float8)(nzs[i]), (float8)(rows.x), (float8)(rows.y),
                                                      (int8)(crowd_cell_origin(f, view[i].x, view[i].z)));
        const float8 lane_rows = (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
        /* Column by column, eight rows at a time (billboards are taller than wide). */
        for (int px = rect.x; px <= rect.y; ++px)
            for (int y0 = rect.z; y0 <= rect.w; y0 += 8) {
                float8 z8;
                const int8 texel8 = crowd_billboard_texels(f, &span, (float8)((float)px), (float)y0 + lane_rows, &z8);
                int texels[8];
                float depths[8];
                vstore8(select((int8)(-1), texel8, z8 >= f->near_plane & z8 <= f->far_plane), 0, texels);
                vstore8(z8, 0, depths);
                const int lanes = min(8, rect.w - y0 + 1);
                for (int j = 0; j < lanes; ++j) {
                    const int texel = texels[j];
                    if (texel < 0 || !((opaque[texel >> 5] >> (texel & 31)) & 1u)) continue;
                    const int y = y0 + j, pixel = y * f->width + px;
                    if (!shade) {
                        visibility_write(visibility, pixel, depths[j], (uint)id);
                        continue;
                    }
                    if (visibility[2 * pixel] != (uint)id) continue;
                    visibility_clear(visibility, pixel);
                    const float3 d = crowd_pixel_ray(f, px, y);
                    if (!(ground_depth(f, d) < depths[j]))
                        write_billboard_pixel(f, pixel, d, depths[j], atlas[texel], tint, cs, id, CROWD_OUTPUT_ARGS);
                }
            }
    }
}

/* Near geometry, the paper's per-frame display lists instanced, as a vertex pass and a
 * triangle pass over a batch of the geometry list (entries first .. first + batch - 1):
 * vertices posed in their character's frame, placed, and projected once each. */
__kernel void crowd_geometry_vertices(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                      __global const int* list, __global const float4* positions, const int first,
                                      const int batch, __global float4* screen)
{
    /* One work-item per character and run of CROWD_VERTEX_RUN vertices: the character's
     * placement is worked out once per run. */
    const int runs = (f->vertices + CROWD_VERTEX_RUN - 1) / CROWD_VERTEX_RUN;
    const int item = get_global_id(0);
    if (item >= batch * runs) return;
    const int local_g = item / runs, v0 = (item % runs) * CROWD_VERTEX_RUN;
    const CrowdCharacter ch = characters[list[f->list_capacity - 1 - (first + local_g)]];
    const float2 cs = crowd_heading_cs(ch.pose);
    const float3 at = (float3)(ch.x, 0.0f, ch.z);
    __global const float4* posed = positions + crowd_frame_of(f, ch.pose) * f->vertices;
    const int v1 = min(v0 + CROWD_VERTEX_RUN, f->vertices);
    for (int v = v0; v < v1; ++v) {
        const float3 c = crowd_view_space(f, at + crowd_to_world(cs, posed[v].xyz));
        screen[local_g * f->vertices + v] = crowd_screen_vertex(f, c);
    }
}

/* A vertex's camera-space position from its screen form (see crowd_screen_vertex). */
inline float3 vertex_view(__constant CrowdFrame* f, float4 s)
{
    if (s.w != 0.0f) return s.xyz;
    return (float3)((s.x - 0.5f * f->width) * s.z / f->focal[0], (0.5f * f->height - s.y) * s.z / f->focal[1], s.z);
}

/* The barycentric weights (of vertices 0 and 1) of the point a triangle, given by its
 * camera-space vertices, shows at pixel (x, y): the pixel's ray met with the triangle's plane
 * (Moller-Trumbore). For triangles cut by the near plane, whose screen forms do not span it. */
inline float2 ray_triangle_weights(__constant CrowdFrame* f, float3 v0, float3 v1, float3 v2, int x, int y)
{
    const float3 d = (float3)((x + 0.5f - 0.5f * f->width) / f->focal[0], (0.5f * f->height - (y + 0.5f)) / f->focal[1], 1.0f);
    const float3 e1 = v1 - v0, e2 = v2 - v0, p = cross(d, e2), q = cross(-v0, e1);
    const float det = dot(e1, p);
    if (det == 0.0f) return (float2)(1.0f / 3.0f); /* edge-on to the ray: any point of it */
    const float inv = 1.0f / det;
    const float b1 = dot(-v0, p) * inv, b2 = dot(d, q) * inv;
    return (float2)(1.0f - b1 - b2, b1);
}

/* A projected triangle's barycentrics as linear forms in pixel centres, w0 = a0 px + b0 py + c0
 * and w1 likewise, and its vertices' 1/z. */
typedef struct {
    float a0, b0, c0, a1, b1, c1;
    float3 iz;
} CrowdTriangleSetup;

inline CrowdTriangleSetup crowd_triangle_setup(float3 s0, float3 s1, float3 s2, float inv_area)
{
    CrowdTriangleSetup t;
    t.a0 = (s1.y - s2.y) * inv_area;
    t.b0 = (s2.x - s1.x) * inv_area;
    t.c0 = (s1.x * s2.y - s2.x * s1.y) * inv_area;
    t.a1 = (s2.y - s0.y) * inv_area;
    t.b1 = (s0.x - s2.x) * inv_area;
    t.c1 = (s2.x * s0.y - s0.x * s2.y) * inv_area;
    t.iz = (float3)(1.0f / s0.z, 1.0f / s1.z, 1.0f / s2.z);
    return t;
}

#define CROWD_MESH_DECL                                                                                          \
    __global const CrowdCharacter *characters, __global const int *list, __global const float4 *normals,         \
        __global const uint *vertex_colors, __global const float2 *vertex_uvs, __global const int4 *texture_table, \
        __global const uint *texels
#define CROWD_MESH_ARGS characters, list, normals, vertex_colors, vertex_uvs, texture_table, texels

/* Shades pixel (x, y) of geometry list entry g's triangle t at depth z, with the weights q of
 * its vertices 0 and 1 at the surface point (perspective-correct). */
inline void shade_geometry_fragment(__constant CrowdFrame* f, int g, int4 t, float2 q, float z, int x, int y,
                                    CROWD_MESH_DECL, CROWD_OUTPUTS)
{
    const int character = list[f->list_capacity - 1 - g];
    const CrowdCharacter ch = characters[character];
    const int base = crowd_frame_of(f, ch.pose) * f->vertices;
    const float q0 = q.x, q1 = q.y, q2 = 1.0f - q0 - q1;
    float3 albedo = q0 * unpack_rgb8(vertex_colors[t.x]) + q1 * unpack_rgb8(vertex_colors[t.y]) +
                    q2 * unpack_rgb8(vertex_colors[t.z]);
    if (t.w >= 0) { /* the triangle's texture, nearest texel, wrapping */
        const int4 tex = texture_table[t.w];
        const float2 uv = q0 * vertex_uvs[t.x] + q1 * vertex_uvs[t.y] + q2 * vertex_uvs[t.z];
        const int i = (int)floor(uv.x * tex.y), j = (int)floor(uv.y * tex.z);
        albedo *= unpack_rgb8(texels[tex.x + ((j % tex.z) + tex.z) % tex.z * tex.y + ((i % tex.y) + tex.y) % tex.y]);
    }
#if TINT
    albedo *= crowd_tint(f->seed, (uint)character);
#endif
    const float3 nm = q0 * normals[base + t.x].xyz + q1 * normals[base + t.y].xyz + q2 * normals[base + t.z].xyz;
    const float3 n = crowd_to_world(crowd_heading_cs(ch.pose), dot(nm, nm) > 0.0f ? normalize(nm) : (float3)(0.0f, 1.0f, 0.0f));
    write_pixel(f, y * f->width + x, crowd_pixel_ray(f, x, y), 1, z, albedo, n, character, CROWD_OUTPUT_ARGS);
}

/* Pixel centres inside one screen triangle s0 s1 s2 (x, y, z; edge functions), depth from
 * 1/z interpolated in screen space, into the visibility buffer as `id`; in shade mode the
 * pixels it won are shaded (the weights from the screen triangle, or for a piece of a
 * triangle cut by the near plane from the whole triangle's camera-space vertices v). */
inline void raster_triangle(__constant CrowdFrame* f, float3 s0, float3 s1, float3 s2, uint id, int g, int4 t,
                            int cut, float3 v0, float3 v1, float3 v2, __global uint* visibility, int shade,
                            CROWD_MESH_DECL, CROWD_OUTPUTS)
{
    const float area = (s1.x - s0.x) * (s2.y - s0.y) - (s2.x - s0.x) * (s1.y - s0.y);
    /* Edge-on, or a back face of a closed mesh (a front face is always nearer). */
    if (area == 0.0f || (float)f->cull * area > 0.0f) return;
    const int2 xs = pixel_span(min(s0.x, min(s1.x, s2.x)), max(s0.x, max(s1.x, s2.x)), f->width);
    const int2 ys = pixel_span(min(s0.y, min(s1.y, s2.y)), max(s0.y, max(s1.y, s2.y)), f->height);
    if (xs.x > xs.y || ys.x > ys.y) return;
    const CrowdTriangleSetup e = crowd_triangle_setup(s0, s1, s2, 1.0f / area);
    for (int y = ys.x; y <= ys.y; ++y)
        for (int x = xs.x; x <= xs.y; ++x) {
            const float px = x + 0.5f, py = y + 0.5f;
            const float w0 = e.a0 * px + e.b0 * py + e.c0, w1 = e.a1 * px + e.b1 * py + e.c1;
            const float w2 = 1.0f - w0 - w1;
            if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
            const float z = 1.0f / (w0 * e.iz.x + w1 * e.iz.y + w2 * e.iz.z);
            if (z < f->near_plane || z > f->far_plane) continue;
            const int pixel = y * f->width + x;
            if (!shade) {
                visibility_write(visibility, pixel, z, id);
                continue;
            }
            if (visibility[2 * pixel] != id) continue;
            visibility_clear(visibility, pixel);
            if (ground_depth(f, crowd_pixel_ray(f, x, y)) < z) continue;
            const float2 q = cut ? ray_triangle_weights(f, v0, v1, v2, x, y)
                                 : (float2)(w0 * e.iz.x * z, w1 * e.iz.y * z);
            shade_geometry_fragment(f, g, t, q, z, x, y, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
        }
}

/* Eight triangles of one near character of the batch per work-item, on two axes. A triangle's w
 * names its texture in texture_table (offset, width, height), or is -1. A triangle the near
 * plane cuts is clipped to it (one or two pieces, as a raster path clips); one wholly at or
 * behind it is not drawn. In shade mode it shades the pixels it won (when the resolve pass
 * cannot: see below). */
__kernel void crowd_geometry(__constant CrowdFrame* f, CROWD_MESH_DECL, __global const int4* triangles,
                             __global const float4* screen, const int first, const int batch,
                             __global uint* visibility, const int shade, CROWD_OUTPUTS)
{
    /* Most triangles are back faces or cover no pixel centre, found out here in lanes; the
     * rest are rasterized one at a time. Two axes: no division. */
    const int tri0 = 8 * get_global_id(0), local_g = get_global_id(1);
    if (tri0 >= f->triangles || local_g >= batch) return;
    const int n = min(8, f->triangles - tri0), vbase = local_g * f->vertices;
    int4 t[8];
    float c[9][8]; /* x, y, w of each lane's three screen vertices */
    for (int i = 0; i < 8; ++i) { /* lanes past the end repeat the last triangle */
        t[i] = triangles[tri0 + min(i, n - 1)];
        const float4 s0 = screen[vbase + t[i].x], s1 = screen[vbase + t[i].y], s2 = screen[vbase + t[i].z];
        c[0][i] = s0.x, c[1][i] = s0.y, c[2][i] = s0.w;
        c[3][i] = s1.x, c[4][i] = s1.y, c[5][i] = s1.w;
        c[6][i] = s2.x, c[7][i] = s2.y, c[8][i] = s2.w;
    }
    const float8 x0 = vload8(0, c[0]), y0 = vload8(0, c[1]), x1 = vload8(0, c[3]), y1 = vload8(0, c[4]),
                 x2 = vload8(0, c[6]), y2 = vload8(0, c[7]);
    const int8 on_screen = (vload8(0, c[2]) == 0.0f) & (vload8(0, c[5]) == 0.0f) & (vload8(0, c[8]) == 0.0f);
    const int8 behind = (vload8(0, c[2]) != 0.0f) & (vload8(0, c[5]) != 0.0f) & (vload8(0, c[8]) != 0.0f);
    /* As raster_triangle tests them: edge-on, a back face, no pixel centre inside the box. */
    const float8 area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    int8 last_x, last_y;
    const int8 first_x = pixel_spans(min(x0, min(x1, x2)), max(x0, max(x1, x2)), f->width, &last_x);
    const int8 first_y = pixel_spans(min(y0, min(y1, y2)), max(y0, max(y1, y2)), f->height, &last_y);
    const int8 drawn = (area != 0.0f) & ((float)f->cull * area <= 0.0f) & (first_x <= last_x) & (first_y <= last_y);
    /* 1: on the screen and drawn; 2: cut by the near plane; 0: not drawn (edge-on, a back face,
     * no pixel centre, or wholly nearer than the near plane). */
    int go[8];
    vstore8(select((int8)(0), (int8)(1), on_screen & drawn) | select((int8)(0), (int8)(2), ~on_screen & ~behind), 0, go);
    for (int i = 0; i < n; ++i) {
        if (!go[i]) continue;
        const int tri = tri0 + i, g = first + local_g;
        const uint id = CROWD_GEOMETRY_BIT | (uint)(g * f->triangles + tri);
        const float4 s0 = screen[vbase + t[i].x], s1 = screen[vbase + t[i].y], s2 = screen[vbase + t[i].z];
        if (go[i] == 1) {
            raster_triangle(f, s0.xyz, s1.xyz, s2.xyz, id, g, t[i], 0, (float3)(0.0f), (float3)(0.0f),
                            (float3)(0.0f), visibility, shade, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
            continue;
        }
        /* Three or four corners in front of the near plane: a fan of one or two pieces. */
        const float3 v[3] = {vertex_view(f, s0), vertex_view(f, s1), vertex_view(f, s2)};
        float3 corner[4];
        const int corners = cut_to_near_plane(f, v, 3, corner);
        float3 p[4];
        for (int k = 0; k < corners; ++k) p[k] = crowd_project_view(f, corner[k]);
        for (int k = 1; k + 1 < corners; ++k)
            raster_triangle(f, p[0], p[k], p[k + 1], id, g, t[i], 1, v[0], v[1], v[2], visibility, shade,
                            CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
    }
}

/* A pixel won by near triangle `item` (geometry list index * triangles + triangle) at depth
 * z, shaded from the projected vertices in `screen`. */
inline void shade_geometry_pixel(__constant CrowdFrame* f, int item, float z, int x, int y, CROWD_MESH_DECL,
                                 __global const int4* triangles, __global const float4* screen, CROWD_OUTPUTS)
{
    const int g = item / f->triangles;
    const int4 t = triangles[item % f->triangles];
    const int vbase = g * f->vertices;
    const float4 s0 = screen[vbase + t.x], s1 = screen[vbase + t.y], s2 = screen[vbase + t.z];
    float2 q;
    if (s0.w == 0.0f && s1.w == 0.0f && s2.w == 0.0f) {
        const float area = (s1.x - s0.x) * (s2.y - s0.y) - (s2.x - s0.x) * (s1.y - s0.y);
        const CrowdTriangleSetup e = crowd_triangle_setup(s0.xyz, s1.xyz, s2.xyz, 1.0f / area);
        const float px = x + 0.5f, py = y + 0.5f;
        q = (float2)((e.a0 * px + e.b0 * py + e.c0) * e.iz.x * z, (e.a1 * px + e.b1 * py + e.c1) * e.iz.y * z);
    } else { /* cut by the near plane */
        q = ray_triangle_weights(f, vertex_view(f, s0), vertex_view(f, s1), vertex_view(f, s2), x, y);
    }
    shade_geometry_fragment(f, g, t, q, z, x, y, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
}

/* Pixel (x, y), won by `won` (id, depth bits), the ground at depth zg along its ray d: the
 * billboard that won it, unless a walked one (shaded from its character and the view the
 * billboard pass chose for it, the quad worked out again for this pixel), or ground or
 * background (a walked billboard's pixels too, until its shade walk). With shade_geometry
 * (every near character's projected vertices are in `screen`), a pixel won by a near
 * triangle is shaded here from its id too, so no triangle is walked twice. */
inline void resolve_pixel(__constant CrowdFrame* f, int x, int y, uint2 won, float zg, __global uint* visibility,
                          int shade_geometry, CROWD_MESH_DECL, __global const int4* triangles,
                          __global const float4* screen, __global const float2* stack_v, __global const uint2* atlas,
                          __global const int* views, CROWD_OUTPUTS)
{
    const int pixel = y * f->width + x;
    const float3 d = crowd_pixel_ray(f, x, y);
    const uint id = won.x;
    const float z = as_float(won.y);
    const int billboard = id != CROWD_NO_HIT && !(id & CROWD_GEOMETRY_BIT);
    CrowdCharacter ch;
    int walked = 0;
    if (billboard) {
        ch = characters[id];
        walked = crowd_billboard_walked(f, ch);
    }
    /* A walked billboard's pixels, and near triangles' pixels when shaded by their walk, stay
     * for those walks to shade and clear. */
    if (!walked && !(id != CROWD_NO_HIT && (id & CROWD_GEOMETRY_BIT) && !shade_geometry))
        visibility_clear(visibility, pixel);
    if (billboard && !walked && !(zg < z)) {
        /* One billboard in every lane, as its lane of the billboard pass saw it. */
        const float8 bx = (float8)(ch.x), bz = (float8)(ch.z);
        float8 nx, nz;
        crowd_billboard_normals(f, bx, bz, (uint8)(ch.pose), &nx, &nz);
        const int3 view = vload3(id, views); /* the billboard pass's */
        const float2 rows = stack_v[view.y];
        const CrowdSpans s = crowd_billboard_spans(f, bx, bz, nx, nz, (float8)(rows.x), (float8)(rows.y),
                                                   (int8)(crowd_cell_origin(f, view.x, view.z)));
        float8 t;
        const int texel = crowd_billboard_texels(f, &s, (float8)((float)x), (float8)((float)y), &t).s0;
        if (texel >= 0) { /* as the fragment found it */
            write_billboard_pixel(f, pixel, d, z, atlas[texel], billboard_tint(f, id), crowd_heading_cs(ch.pose),
                                  (int)id, CROWD_OUTPUT_ARGS);
            return;
        }
    }
    if (shade_geometry && id != CROWD_NO_HIT && (id & CROWD_GEOMETRY_BIT) && !(zg < z)) {
        shade_geometry_pixel(f, (int)(id & ~CROWD_GEOMETRY_BIT), z, x, y, CROWD_MESH_ARGS, triangles, screen,
                             CROWD_OUTPUT_ARGS);
        return;
    }
    write_pixel(f, pixel, d, zg < INFINITY, zg, (float3)(f->ground_color[0], f->ground_color[1], f->ground_color[2]),
                (float3)(0.0f, 1.0f, 0.0f), -1, CROWD_OUTPUT_ARGS);
}

/* With flat shading and nothing but colour out, the ground is one colour and the sky another:
 * the pixels nothing won (most of a frame) are then told apart in lanes. */
#define FLAT_BACKDROP (SHADING < 2 && !OUT_DEPTH && !OUT_NORMAL && !OUT_INSTANCE)

/* Every pixel, eight of a row per work-item (see resolve_pixel). */
__kernel void crowd_resolve(__constant CrowdFrame* f, __global uint* visibility, const int shade_geometry,
                            CROWD_MESH_DECL, __global const int4* triangles, __global const float4* screen,
                            __global const float2* stack_v, __global const uint2* atlas,
                            __global const int* views, CROWD_OUTPUTS)
{
    const int x0 = 8 * get_global_id(0), y = get_global_id(1);
    if (x0 >= f->width || y >= f->height) return;
    const int n = min(8, f->width - x0), pixel0 = y * f->width + x0;
    uint won[16]; /* (id, depth bits) of each pixel */
    if (n == 8)
        vstore16(vload16(0, visibility + 2 * pixel0), 0, won);
    else
        for (int i = 0; i < 2 * n; ++i) won[i] = visibility[2 * pixel0 + i];
    /* The rays' y components as crowd_pixel_ray works them out. */
    const float8 xs = (float8)((float)x0) + (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
    const float8 dy = f->ray0[1] + xs * f->ray_dx[1] + (float)y * f->ray_dy[1];
    float zg[8];
    vstore8(ground_depths(f, dy), 0, zg);
#if FLAT_BACKDROP
    const float3 ground_color = (float3)(f->ground_color[0], f->ground_color[1], f->ground_color[2]);
    const float3 down = (float3)(0.0f, -1.0f, 0.0f), up = (float3)(0.0f, 1.0f, 0.0f); /* flat shading: one colour for every ray to it */
    const float4 ground = (float4)(shade_surface(f, down, ground_color, up), 1.0f);
    const float4 sky = sky_color(f);
#endif
    for (int i = 0; i < n; ++i) {
#if FLAT_BACKDROP
        if (won[2 * i] == CROWD_NO_HIT) {
            out_color[pixel0 + i] = zg[i] < INFINITY ? ground : sky;
            continue;
        }
#endif
        resolve_pixel(f, x0 + i, y, (uint2)(won[2 * i], won[2 * i + 1]), zg[i], visibility, shade_geometry,
                      CROWD_MESH_ARGS, triangles, screen, stack_v, atlas, views, CROWD_OUTPUT_ARGS);
    }
}

/* For the tests: the view (slice, stack) crowd_select_views picks for each model-space
 * direction, eight per work-item. */
__kernel void crowd_view_probe(__constant CrowdFrame* f, __global const float4* directions, __global int2* views,
                               const int count)
{
    const int i0 = 8 * get_global_id(0);
    if (i0 >= count) return;
    float d[3][8];
    for (int k = 0; k < 8; ++k) {
        const float3 v = normalize(directions[min(i0 + k, count - 1)].xyz);
        d[0][k] = v.x, d[1][k] = v.y, d[2][k] = v.z;
    }
    int picked[8];
    vstore8(crowd_select_views(f, vload8(0, d[0]), vload8(0, d[1]), vload8(0, d[2])), 0, picked);
    for (int k = 0; k < 8 && i0 + k < count; ++k) views[i0 + k] = (int2)(picked[k] % f->slices, picked[k] / f->slices);
}
