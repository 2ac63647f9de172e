/* Crowd passes 5 and 6. Near triangles and small billboards are rasterized into a visibility
 * buffer: per pixel a (depth, id) pair, the smallest winning, so the image never depends on
 * the order work-items run in. With 64-bit atomics (DEPTH_PASS 0) it is one atom_min of depth
 * bits << 32 | id (the pair's two 32-bit words, id first, as a little-endian ulong). Without
 * them those rasterizers run twice: DEPTH_PASS 1 takes the minimum depth, DEPTH_PASS 2 the
 * minimum id among fragments at exactly that depth: the same pair.
 * Larger billboards are binned to screen tiles, and each tile rasterizes those and shades
 * every one of its pixels at once: a billboard's texel, a near triangle's attributes (from
 * its id), or ground or sky. The same (depth, id) order decides there, without atomics.
 *
 * Build options: DEPTH_PASS 0/1/2, ANIMATED 0/1, TINT 0/1, SHADING 0/1/2, OUT_DEPTH,
 * OUT_NORMAL, OUT_INSTANCE 0/1. */
#if DEPTH_PASS == 0
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable
#pragma OPENCL EXTENSION cl_khr_int64_extended_atomics : enable
#endif
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "common/shading.h"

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
/* A billboard's entry in the visibility buffer, and the id its fragments are ordered by: its
 * id shifted up by CROWD_TEXEL_BITS, a small billboard's texel within its cell below. Where the
 * host finds ids and texels fit in 31 bits it sets the bits (2 log2 cell), and the tiles read a
 * small billboard's texel there instead of setting the billboard up again; 0 keeps plain ids.
 * Fragments still order by depth, then id (the texel of one billboard's pixel is one). */
#ifndef CROWD_TEXEL_BITS
#define CROWD_TEXEL_BITS 0
#endif

#include "crowd/crowd_billboard.h"

/* The words p[i] of eight lanes: a CPU compiler makes it one gather, where a vector loaded
 * from eight scalar stores would stall on the stores. */
inline uint8 gather_uint8(__global const uint* p, int8 i)
{
    return (uint8)(p[i.s0], p[i.s1], p[i.s2], p[i.s3], p[i.s4], p[i.s5], p[i.s6], p[i.s7]);
}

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

/* The pass that shades a pixel (the tile pass, or the triangles' shade walk) also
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

/* A pixel's outputs: a surface's lit colour `lit` at depth z with normal n, or sky. */
inline void write_outputs(__constant CrowdFrame* f, int pixel, int hit, float z, float3 lit, float3 n, int character,
                          CROWD_OUTPUTS)
{
    out_color[pixel] = hit ? (float4)(lit, 1.0f) : sky_color(f);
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

inline void write_pixel(__constant CrowdFrame* f, int pixel, float3 d, int hit, float z, float3 albedo, float3 n,
                        int character, CROWD_OUTPUTS)
{
    write_outputs(f, pixel, hit, z, hit ? shade_surface(f, d, albedo, n) : (float3)(0.0f), n, character,
                  CROWD_OUTPUT_ARGS);
}

inline float3 unpack_rgb8(uint c) { return (float3)(c & 255u, (c >> 8) & 255u, (c >> 16) & 255u) / 255.0f; }

/* The tints of eight billboards (ids `id`), in lanes. */
inline CrowdTintLanes billboard_tints(__constant CrowdFrame* f, uint8 id)
{
#if TINT
    return crowd_tint_lanes(f->seed, id);
#else
    return (CrowdTintLanes){1.0f, 1.0f, 1.0f};
#endif
}

/* Screen tiles across the frame. */
inline int crowd_tiles_x(__constant CrowdFrame* f) { return (f->width + CROWD_TILE - 1) / CROWD_TILE; }
inline int crowd_tile_count(__constant CrowdFrame* f)
{
    return crowd_tiles_x(f) * ((f->height + CROWD_TILE - 1) / CROWD_TILE);
}

/* The tile of a screen rectangle's first pixel (x0, y0), whose records hold its billboard's. */
inline int first_tile(int4 rect, int tiles_x) { return (rect.z / CROWD_TILE) * tiles_x + rect.x / CROWD_TILE; }

/* A billboard's view as the passes keep it: its atlas cell in the low 24 bits (an atlas has at
 * most 2^24 cells, see check_atlas_parameters) and its stack in the high 8, so that no pass
 * divides to find the stack's rows (three integer divisions were a fifth of a small
 * billboard's set-up in the tiles). */
inline uint view_word(int cell, int stack) { return (uint)cell | (uint)stack << 24; }
#define VIEW_CELL(view) ((view)&0xffffffu)

/* The plane crossings of quads at (x, z) with normals (nx, 0, nz) showing the view `view`
 * (view_word), in lanes. */
inline CrowdSpans cell_spans(__constant CrowdFrame* f, __global const float2* stack_v, uint view, float8 x, float8 z,
                             float8 nx, float8 nz)
{
    const float2 v = stack_v[view >> 24]; /* the stack's rows */
    return crowd_billboard_spans(f, x, z, nx, nz, (float8)(v.x), (float8)(v.y),
                                 (int8)(crowd_cell_origin(f, (int)VIEW_CELL(view))));
}

/* A small billboard's fragment as the visibility buffer keeps it: id `id`, the texel `t`
 * within its cell (see CROWD_TEXEL_BITS). */
inline uint small_billboard_key(uint id, int t)
{
#if CROWD_TEXEL_BITS
    return id << CROWD_TEXEL_BITS | (uint)t;
#else
    return id;
#endif
}

/* Whether a billboard's screen rectangle (x0, x1, y0, y1; not empty) is small: see
 * CROWD_SMALL_BILLBOARD. */
inline int small_billboard(int4 rect) { return (rect.y - rect.x + 1) * (rect.w - rect.z + 1) <= CROWD_SMALL_BILLBOARD; }

/* Billboard `id`'s plane crossing (one billboard in every lane, as every pass sees it), from
 * its character and the view its set-up kept; its pose in *pose. */
inline CrowdSpans billboard_spans_of(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                     __global const uint* views, __global const float2* stack_v, uint id, uint* pose)
{
    const CrowdCharacter ch = characters[id];
    const float8 x = (float8)(ch.x), z = (float8)(ch.z);
    float8 nx, nz;
    crowd_billboard_normals(f, x, z, (uint8)(ch.pose), &nx, &nz);
    *pose = ch.pose;
    return cell_spans(f, stack_v, views[3 * id], x, z, nx, nz);
}

/* Billboards, pass 5: each impostor's view (slice, stack) chosen from its heading and the
 * view direction, its quad placed and its screen rectangle found, eight impostors per
 * work-item in lanes. Then a small billboard is walked into the visibility buffer, column by
 * column with eight rows in lanes, and its tiles marked as holding fragments there; a
 * larger one counts in the bin of each tile it touches, and in tile_counts[tiles + t] of its
 * first tile t (for its record, see crowd_bin_fill). Per impostor `views` keeps what the
 * tiles need: its view (view_word: atlas cell and stack) and its rectangle (x0 | x1 << 16,
 * y0 | y1 << 16, inclusive; empty where x0 > x1). The fallback's id pass (DEPTH_PASS 2)
 * walks the small billboards again and counts nothing. */
__kernel void crowd_billboards(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                               __global const int* list, __global const float2* stack_v, __global const uint* opaque,
                               __global const float4* cell_boxes, __global uint* views, __global uint* tile_counts,
                               __global uint* visibility, __global uint* tile_marks)
{
    const int k0 = 8 * get_global_id(0);
    if (k0 >= f->impostor_count) return;
    const int n = min(8, f->impostor_count - k0);
    /* Lanes past the end repeat the last impostor. */
    const int8 id = as_int8(gather_uint8((__global const uint*)list, k0 + min((int8)(0, 1, 2, 3, 4, 5, 6, 7), n - 1)));
    __global const uint* const character_words = (__global const uint*)characters; /* x, z, pose */
    const float8 x = as_float8(gather_uint8(character_words, 3 * id)),
                 z = as_float8(gather_uint8(character_words, 3 * id + 1));
    const uint8 pose = gather_uint8(character_words, 3 * id + 2);
    int ids[8];
    float xs[8], zs[8];
    uint poses[8];
    vstore8(id, 0, ids), vstore8(x, 0, xs), vstore8(z, 0, zs), vstore8(pose, 0, poses);
    int slice_stack[8];
    vstore8(crowd_view_toward(f->slices, f->stacks, f->elevation_min, f->elevation_step, pose,
                              f->position[0] - x, (float8)(f->position[1] - f->center_y), f->position[2] - z),
            0, slice_stack);
    int cell[8];
    uint view[8];
    for (int i = 0; i < 8; ++i) {
        const int slice = slice_stack[i] % f->slices, stack = slice_stack[i] / f->slices;
        cell[i] = (crowd_frame_of(f, poses[i]) * f->stacks + stack) * f->slices + slice;
        view[i] = view_word(cell[i], stack);
    }
    __global const uint* const box_words = (__global const uint*)cell_boxes;
    const int8 first_box_word = 4 * vload8(0, cell);
    float box[4][8];
    for (int k = 0; k < 4; ++k) vstore8(as_float8(gather_uint8(box_words, first_box_word + k)), 0, box[k]);
    float8 nx, nz;
    crowd_billboard_normals(f, x, z, pose, &nx, &nz);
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
    const int tiles_x = crowd_tiles_x(f), tiles = crowd_tile_count(f);
    for (int i = 0; i < n; ++i) {
        int4 rect = (int4)(rects[0][i], rects[1][i], rects[2][i], rects[3][i]);
        if (rects[4][i]) { /* the near plane cuts it */
            const CrowdQuadForms q = quad_forms(f, xs[i], zs[i], nxs[i], nzs[i]);
            rect = cut_quad_rect(f, &q, (float2)(box[0][i], box[1][i]), (float2)(box[2][i], box[3][i]));
        }
        if (rect.x > rect.y || rect.z > rect.w) rect = (int4)(1, 0, 1, 0); /* covers no pixel centre */
        vstore3((uint3)(view[i], (uint)rect.x | (uint)rect.y << 16, (uint)rect.z | (uint)rect.w << 16), ids[i],
                views);
        if (rect.x > rect.y) continue;
        if (!small_billboard(rect)) {
#if DEPTH_PASS != 2
            for (int ty = rect.z / CROWD_TILE; ty <= rect.w / CROWD_TILE; ++ty)
                for (int tx = rect.x / CROWD_TILE; tx <= rect.y / CROWD_TILE; ++tx)
                    atomic_inc(tile_counts + ty * tiles_x + tx);
            atomic_inc(tile_counts + tiles + first_tile(rect, tiles_x));
#endif
            continue;
        }
        for (int ty = rect.z / CROWD_TILE; ty <= rect.w / CROWD_TILE; ++ty) /* a race of equal stores */
            for (int tx = rect.x / CROWD_TILE; tx <= rect.y / CROWD_TILE; ++tx) tile_marks[ty * tiles_x + tx] = 1u;
        const CrowdSpans span = cell_spans(f, stack_v, view[i], (float8)(xs[i]), (float8)(zs[i]), (float8)(nxs[i]),
                                           (float8)(nzs[i])); /* this billboard in every lane */
        const float8 lane_rows = (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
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
                    if (texel >= 0 && ((opaque[texel >> 5] >> (texel & 31)) & 1u))
                        visibility_write(visibility, (y0 + j) * f->width + px, depths[j],
                                         small_billboard_key((uint)ids[i], texel - span.origin.s0));
                }
            }
    }
}

/* A screen rectangle (x0, x1, y0, y1) from its two words, x0 | x1 << 16 and y0 | y1 << 16. */
inline int4 unpack_rect(uint x, uint y) { return (int4)(x & 0xffffu, x >> 16, y & 0xffffu, y >> 16); }

/* A billboard's screen rectangle as crowd_billboards keeps it. */
inline int4 billboard_rect(__global const uint* views, int id)
{
    return unpack_rect(views[3 * id + 1], views[3 * id + 2]);
}

/* Each tile's first entry in the bins and first record of the billboards whose first tile it
 * is (exclusive scans of the two counts: offsets[t] and offsets[tiles + 2 + t], the totals in
 * offsets[tiles] and offsets[tiles + 1]), and the counts back to 0 to count what is placed:
 * a thousand or so tiles, one work-item. */
__kernel void crowd_bin_offsets(const int tiles, __global uint* tile_counts, __global uint* offsets)
{
    if (get_global_id(0) != 0) return;
    uint entries = 0, records = 0;
    for (int t = 0; t < tiles; ++t) {
        offsets[t] = entries;
        offsets[tiles + 2 + t] = records;
        entries += tile_counts[t];
        records += tile_counts[tiles + t];
        tile_counts[t] = 0;
        tile_counts[tiles + t] = 0;
    }
    offsets[tiles] = entries;
    offsets[tiles + 1] = records;
}

/* Every impostor not small set up once in a record of `binned` (among those of its first
 * tile), and the record's place put into the bin of each tile its rectangle touches, its
 * rectangle beside it in `bin_rects` (so that a block tests eight entries at once). The
 * order of the records and within a bin is the order the atomics ran in; nothing depends on
 * it (see crowd_tiles). */
__kernel void crowd_bin_fill(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                             __global const int* list, __global const uint* views, __global const float2* stack_v,
                             __global const uint* offsets, __global uint* placed, __global CrowdBinned* binned,
                             __global int* bins, __global uint2* bin_rects)
{
    const int k = get_global_id(0);
    if (k >= f->impostor_count) return;
    const int id = list[k];
    const int4 rect = billboard_rect(views, id);
    if (rect.x > rect.y || small_billboard(rect)) return;
    const int tiles_x = crowd_tiles_x(f), tiles = crowd_tile_count(f);
    const int first = first_tile(rect, tiles_x);
    const int place = (int)(offsets[tiles + 2 + first] + atomic_inc(placed + tiles + first));
    const uint2 rect_words = (uint2)(views[3 * id + 1], views[3 * id + 2]);
    for (int ty = rect.z / CROWD_TILE; ty <= rect.w / CROWD_TILE; ++ty)
        for (int tx = rect.x / CROWD_TILE; tx <= rect.y / CROWD_TILE; ++tx) {
            const int t = ty * tiles_x + tx;
            const uint entry = offsets[t] + atomic_inc(placed + t);
            bins[entry] = place;
            bin_rects[entry] = rect_words;
        }
    uint pose;
    const CrowdSpans s = billboard_spans_of(f, characters, views, stack_v, (uint)id, &pose);
    binned[place] = (CrowdBinned){(uint)id,     pose,        s.den0.s0, s.den_x.s0, s.den_y.s0,  s.along0.s0,
                                  s.along_x.s0, s.along_y.s0, s.k.s0,    s.u0.s0,    s.v1.s0,     s.v_scale.s0,
                                  s.origin.s0,  {0, 0, 0}};
}

/* A binned billboard's plane crossing, in every lane. */
inline CrowdSpans binned_spans(const CrowdBinned* b)
{
    return (CrowdSpans){(float8)(b->den0),   (float8)(b->den_x),   (float8)(b->den_y), (float8)(b->along0),
                        (float8)(b->along_x), (float8)(b->along_y), (float8)(b->k),     (float8)(b->u0),
                        (float8)(b->v1),      (float8)(b->v_scale), (int8)(b->origin)};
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
                            int cut, float3 v0, float3 v1, float3 v2, __global uint* visibility,
                            __global uint* tile_marks, int shade, CROWD_MESH_DECL, CROWD_OUTPUTS)
{
    const float area = (s1.x - s0.x) * (s2.y - s0.y) - (s2.x - s0.x) * (s1.y - s0.y);
    /* Edge-on, or a back face of a closed mesh (a front face is always nearer). */
    if (area == 0.0f || (float)f->cull * area > 0.0f) return;
    const int2 xs = pixel_span(min(s0.x, min(s1.x, s2.x)), max(s0.x, max(s1.x, s2.x)), f->width);
    const int2 ys = pixel_span(min(s0.y, min(s1.y, s2.y)), max(s0.y, max(s1.y, s2.y)), f->height);
    if (xs.x > xs.y || ys.x > ys.y) return;
    if (!shade) /* the tiles its box touches, for the tile pass to read (a race of equal stores) */
        for (int ty = ys.x / CROWD_TILE; ty <= ys.y / CROWD_TILE; ++ty)
            for (int tx = xs.x / CROWD_TILE; tx <= xs.y / CROWD_TILE; ++tx) tile_marks[ty * crowd_tiles_x(f) + tx] = 1u;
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
 * behind it is not drawn. In shade mode it shades the pixels it won (when the tile pass
 * cannot: see crowd_tiles). */
__kernel void crowd_geometry(__constant CrowdFrame* f, CROWD_MESH_DECL, __global const int4* triangles,
                             __global const float4* screen, const int first, const int batch,
                             __global uint* visibility, __global uint* tile_marks, const int shade, CROWD_OUTPUTS)
{
    /* Most triangles are back faces or cover no pixel centre, found out here in lanes; the
     * rest are rasterized one at a time. Two axes: no division. */
    const int tri0 = 8 * get_global_id(0), local_g = get_global_id(1);
    if (tri0 >= f->triangles || local_g >= batch) return;
    const int n = min(8, f->triangles - tri0), vbase = local_g * f->vertices;
    /* Each lane's triangle (lanes past the end repeat the last) and its three screen vertices'
     * x, y and w, gathered. */
    __global const uint* const corner_of = (__global const uint*)triangles;
    __global const uint* const screen_of = (__global const uint*)screen;
    const int8 first_word = 4 * (tri0 + min((int8)(0, 1, 2, 3, 4, 5, 6, 7), n - 1));
    const int8 v0 = 4 * (vbase + as_int8(gather_uint8(corner_of, first_word))),
               v1 = 4 * (vbase + as_int8(gather_uint8(corner_of, first_word + 1))),
               v2 = 4 * (vbase + as_int8(gather_uint8(corner_of, first_word + 2)));
    const float8 x0 = as_float8(gather_uint8(screen_of, v0)), y0 = as_float8(gather_uint8(screen_of, v0 + 1));
    const float8 x1 = as_float8(gather_uint8(screen_of, v1)), y1 = as_float8(gather_uint8(screen_of, v1 + 1));
    const float8 x2 = as_float8(gather_uint8(screen_of, v2)), y2 = as_float8(gather_uint8(screen_of, v2 + 1));
    const float8 w0 = as_float8(gather_uint8(screen_of, v0 + 3)), w1 = as_float8(gather_uint8(screen_of, v1 + 3)),
                 w2 = as_float8(gather_uint8(screen_of, v2 + 3));
    const int8 on_screen = (w0 == 0.0f) & (w1 == 0.0f) & (w2 == 0.0f);
    const int8 behind = (w0 != 0.0f) & (w1 != 0.0f) & (w2 != 0.0f);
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
        const int4 t = triangles[tri];
        const float4 s0 = screen[vbase + t.x], s1 = screen[vbase + t.y], s2 = screen[vbase + t.z];
        if (go[i] == 1) {
            raster_triangle(f, s0.xyz, s1.xyz, s2.xyz, id, g, t, 0, (float3)(0.0f), (float3)(0.0f),
                            (float3)(0.0f), visibility, tile_marks, shade, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
            continue;
        }
        /* Three or four corners in front of the near plane: a fan of one or two pieces. */
        const float3 v[3] = {vertex_view(f, s0), vertex_view(f, s1), vertex_view(f, s2)};
        float3 corner[4];
        const int corners = cut_to_near_plane(f, v, 3, corner);
        float3 p[4];
        for (int k = 0; k < corners; ++k) p[k] = crowd_project_view(f, corner[k]);
        for (int k = 1; k + 1 < corners; ++k)
            raster_triangle(f, p[0], p[k], p[k + 1], id, g, t, 1, v[0], v[1], v[2], visibility, tile_marks,
                            shade, CROWD_MESH_ARGS, CROWD_OUTPUT_ARGS);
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

/* With flat shading and nothing but colour out, the ground is one colour and the sky another:
 * the pixels nothing won (most of a frame) are then told apart in lanes. */
#define FLAT_BACKDROP (SHADING < 2 && !OUT_DEPTH && !OUT_NORMAL && !OUT_INSTANCE)

/* A pixel nothing nearer than the ground won: the ground at depth zg along its ray d, or sky. */
inline void write_backdrop(__constant CrowdFrame* f, int pixel, float3 d, float zg, CROWD_OUTPUTS)
{
    write_pixel(f, pixel, d, zg < INFINITY, zg, (float3)(f->ground_color[0], f->ground_color[1], f->ground_color[2]),
                (float3)(0.0f, 1.0f, 0.0f), -1, CROWD_OUTPUT_ARGS);
}

/* Where eight texels t are opaque (-1; 0 where t < 0). A column of pixels mostly sees one
 * column of its cell, whose bits share a word: then one load, not a gather. */
inline int8 opaque_texels(__global const uint* opaque, int8 t)
{
    const int8 w = max(t, 0) >> 5;
    const uint8 bits = lanes_all(w == (int8)(w.s0)) ? (uint8)(opaque[w.s0]) : gather_uint8(opaque, w);
    return (t >= 0) & (((bits >> as_uint8(t & 31)) & 1u) != 0u);
}

/* A vector's three components for eight pixels, in lanes. */
typedef struct {
    float8 x, y, z;
} CrowdLanes3;

inline float8 lanes_dot(CrowdLanes3 a, CrowdLanes3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

inline CrowdLanes3 lanes_normalize(CrowdLanes3 v)
{
    const float8 s = rsqrt(lanes_dot(v, v));
    return (CrowdLanes3){v.x * s, v.y * s, v.z * s};
}

/* Eight channels of RGBA8 words c as floats in [0, 1]. */
inline CrowdLanes3 lanes_unpack_rgb8(uint8 c)
{
    return (CrowdLanes3){convert_float8(c & 255u) / 255.0f, convert_float8((c >> 8) & 255u) / 255.0f,
                         convert_float8((c >> 16) & 255u) / 255.0f};
}

/* shade_surface for eight pixels at once. */
inline CrowdLanes3 shade_surface_lanes(__constant CrowdFrame* f, CrowdLanes3 d, CrowdLanes3 albedo, CrowdLanes3 n)
{
#if SHADING == 0
    return albedo;
#else
    CrowdLanes3 lit = {albedo.x * f->ambient[0], albedo.y * f->ambient[1], albedo.z * f->ambient[2]};
    const CrowdLanes3 to_eye = SHADING == 2 ? lanes_normalize((CrowdLanes3){-d.x, -d.y, -d.z})
                                            : (CrowdLanes3){-d.x, -d.y, -d.z};
    const int8 away = lanes_dot(n, to_eye) < 0.0f; /* two-sided, as tv_facing */
    n = (CrowdLanes3){select(n.x, -n.x, away), select(n.y, -n.y, away), select(n.z, -n.z, away)};
    for (int l = 0; l < f->light_count; ++l) {
        const float3 to_light = -(float3)(f->light_direction[l][0], f->light_direction[l][1], f->light_direction[l][2]);
        const float3 light = (float3)(f->light_color[l][0], f->light_color[l][1], f->light_color[l][2]);
        const float8 diffuse = TV_DIFFUSE(n.x * to_light.x + n.y * to_light.y + n.z * to_light.z);
        float8 r = albedo.x * light.x * diffuse, g = albedo.y * light.y * diffuse, b = albedo.z * light.z * diffuse;
#if SHADING == 2
        const CrowdLanes3 halfway =
            lanes_normalize((CrowdLanes3){to_light.x + to_eye.x, to_light.y + to_eye.y, to_light.z + to_eye.z});
        const float8 highlight = TV_HIGHLIGHT(lanes_dot(n, halfway));
        r += TV_HIGHLIGHT_WEIGHT * light.x * highlight;
        g += TV_HIGHLIGHT_WEIGHT * light.y * highlight;
        b += TV_HIGHLIGHT_WEIGHT * light.z * highlight;
#endif
        lit.x += r, lit.y += g, lit.z += b;
    }
    return lit;
#endif
}

#if CROWD_TEXEL_BITS
/* The texels and poses of the lanes `redo` of a column that small billboards won, from their
 * keys in the visibility buffer (small_billboard_key): the texel within the cell is there, the
 * cell in the view the billboard pass kept. No set-up, and no loop over the billboards. */
inline void resolve_small_billboards(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                     __global const uint* views, int8 redo, uint8 key, int8* texel, uint8* pose)
{
    if (!lanes_any(redo)) return;
    const int8 id = as_int8(select((uint8)(0u), key >> CROWD_TEXEL_BITS, redo));
    const uint8 view = gather_uint8(views, 3 * id);
    const int8 origin = as_int8(VIEW_CELL(view)) * f->cell * f->cell; /* as crowd_cell_origin */
    *texel = select(*texel, origin + as_int8(key & ((1u << CROWD_TEXEL_BITS) - 1u)), redo);
    *pose = select(*pose, gather_uint8((__global const uint*)characters, 3 * id + 2), redo);
}
#else
/* A billboard's plane crossing kept from one column to the next (id CROWD_NO_HIT: none). */
typedef struct {
    uint id, pose;
    CrowdSpans spans;
} CrowdSpansCache;

/* The texels and poses of the lanes `redo` of a column at x (rows in lanes) that small
 * billboards won in the visibility buffer, which keeps no texel: each billboard's quad again,
 * once for all the lanes it won, and once for the columns it covers while no other small
 * billboard comes between. */
inline void resolve_small_billboards(__constant CrowdFrame* f, __global const CrowdCharacter* characters,
                                     __global const uint* views, __global const float2* stack_v, int8 redo, uint8 id,
                                     float x, float8 rows, int8* texel, uint8* pose, CrowdSpansCache* cache)
{
    while (lanes_any(redo)) {
        int lanes[8];
        uint ids[8];
        vstore8(redo, 0, lanes);
        vstore8(id, 0, ids);
        int r = 0;
        while (!lanes[r]) ++r;
        if (ids[r] != cache->id) {
            cache->spans = billboard_spans_of(f, characters, views, stack_v, ids[r], &cache->pose);
            cache->id = ids[r];
        }
        float8 t;
        const int8 mine = redo & (id == (uint8)(ids[r]));
        *texel = select(*texel, crowd_billboard_texels(f, &cache->spans, (float8)(x), rows, &t), mine);
        *pose = select(*pose, (uint8)(cache->pose), mine);
        redo &= ~mine;
    }
}
#endif

/* The lit colours and world normals of a column's billboard pixels (the lanes `lit`, at least
 * one) from their atlas texels, every step in lanes. */
inline void shade_billboard_lanes(__constant CrowdFrame* f, __global const uint2* atlas, int8 lit, uint8 id,
                                  int8 texel, uint8 pose, float x, float8 rows, CrowdLanes3* color,
                                  CrowdLanes3* normal)
{
    /* The texels' two words, gathered (lanes not lit read texel 0). */
    __global const uint* const words = (__global const uint*)atlas;
    const int8 w = 2 * select((int8)(0), texel, lit);
    const uint8 colors = gather_uint8(words, w), normals = gather_uint8(words, w + 1);
    /* Tint and heading in lanes, whichever billboards the column shows: no branch per run of
     * pixels, which mispredicted. */
    const CrowdTintLanes tint = billboard_tints(f, id);
    const CrowdHeadingLanes heading = crowd_heading_lanes(pose);
    CrowdLanes3 albedo = lanes_unpack_rgb8(colors);
    albedo.x *= tint.r, albedo.y *= tint.g, albedo.z *= tint.b;
    CrowdLanes3 m = lanes_unpack_rgb8(normals);
    m = lanes_normalize((CrowdLanes3){m.x * 2.0f - 1.0f, m.y * 2.0f - 1.0f, m.z * 2.0f - 1.0f});
    *normal = (CrowdLanes3){m.x * heading.c + m.z * heading.s, m.y,
                            -m.x * heading.s + m.z * heading.c}; /* as crowd_to_world */
    const CrowdLanes3 d = {f->ray0[0] + x * f->ray_dx[0] + rows * f->ray_dy[0],
                           f->ray0[1] + x * f->ray_dx[1] + rows * f->ray_dy[1],
                           f->ray0[2] + x * f->ray_dx[2] + rows * f->ray_dy[2]};
    *color = shade_surface_lanes(f, d, albedo, *normal);
}

/* A binned billboard (its record and screen rectangle) walked over the columns of the block at
 * bx (rows `rows`) that it covers: a pixel's fragment replaces the best so far (depth, key,
 * texel and pose, per column in lanes) where it is opaque and nearer, or as near with a
 * smaller key. Whether any did. */
inline int walk_binned(__constant CrowdFrame* f, const CrowdBinned* record, int4 rect, int bx, float8 rows,
                       __global const uint* opaque, float8* best_z, uint8* best_key, int8* best_texel,
                       uint8* best_pose)
{
    const uint key = record->id << CROWD_TEXEL_BITS, pose = record->pose; /* ordered as the buffer's keys */
    const CrowdSpans s = binned_spans(record);
    const int8 in_rows = (rows >= (float)rect.z) & (rows <= (float)rect.w);
    int won = 0;
    for (int px = max(rect.x, bx); px <= min(rect.y, bx + 7); ++px) {
        float8 z8;
        const int8 texel8 = crowd_billboard_texels(f, &s, (float8)((float)px), rows, &z8);
        const int8 inside = in_rows & (texel8 >= 0) & (z8 >= f->near_plane) & (z8 <= f->far_plane);
        if (!lanes_any(inside)) continue;
        const int c = px - bx;
        const float8 z_best = best_z[c];
        const uint8 key_best = best_key[c];
        const int8 better = inside & opaque_texels(opaque, select((int8)(-1), texel8, inside)) &
                            ((z8 < z_best) | ((z8 == z_best) & ((uint8)(key) < key_best)));
        best_z[c] = select(z_best, z8, better);
        best_key[c] = select(key_best, (uint8)(key), better);
        best_texel[c] = select(best_texel[c], texel8, better);
        best_pose[c] = select(best_pose[c], (uint8)(pose), better);
        won |= lanes_any(better);
    }
    return won;
}

/* Eight pixels' RGBA, in lanes (r, g, b, a), as eight float4 pixels. */
inline void lanes_to_pixels(float8 r, float8 g, float8 b, float8 a, float4* pixels)
{
    /* r and g (b and a) interleaved: pixels 0-3 from the low lanes, 4-7 from the high. */
    const uint8 low = (uint8)(0, 8, 1, 9, 2, 10, 3, 11), high = low + 4u;
    const float8 rg_low = shuffle2(r, g, low), rg_high = shuffle2(r, g, high);
    const float8 ba_low = shuffle2(b, a, low), ba_high = shuffle2(b, a, high);
    pixels[0] = (float4)(rg_low.s01, ba_low.s01), pixels[1] = (float4)(rg_low.s23, ba_low.s23);
    pixels[2] = (float4)(rg_low.s45, ba_low.s45), pixels[3] = (float4)(rg_low.s67, ba_low.s67);
    pixels[4] = (float4)(rg_high.s01, ba_high.s01), pixels[5] = (float4)(rg_high.s23, ba_high.s23);
    pixels[6] = (float4)(rg_high.s45, ba_high.s45), pixels[7] = (float4)(rg_high.s67, ba_high.s67);
}

/* A column's pixels at x from row y0 on: a lit billboard's colour, a near triangle's ahead of
 * the ground (when this pass shades them), else ground or sky (with a flat backdrop, the
 * colours `ground` and `sky`). Where the triangles' shade walk follows, the visibility
 * buffer's pixels it held (`held`) are cleared here unless a near triangle won them. */
inline void write_column(__constant CrowdFrame* f, int x, int y0, uint8 id, float8 z, float8 zg, int8 lit,
                         int8 geometry, int8 ahead, CrowdLanes3 color, CrowdLanes3 normal, float4 ground,
                         float4 sky, int8 held, int shade_geometry, __global uint* visibility, CROWD_MESH_DECL,
                         __global const int4* triangles, __global const float4* screen, CROWD_OUTPUTS)
{
    const int rows = min(8, f->height - y0);
#if FLAT_BACKDROP
    /* Colour alone out: every pixel's colour picked in lanes and the column written with no
     * branch per pixel (one mispredicted at each change of what the column shows: tiles 7.0 ->
     * 6.6 ms a frame at 64K characters), then near triangles' pixels and clears one by one. */
    const int8 on_ground = zg < INFINITY;
    float4 pixels[8];
    lanes_to_pixels(select(select((float8)(sky.x), (float8)(ground.x), on_ground), color.x, lit),
                    select(select((float8)(sky.y), (float8)(ground.y), on_ground), color.y, lit),
                    select(select((float8)(sky.z), (float8)(ground.z), on_ground), color.z, lit),
                    select(select((float8)(sky.w), (float8)(ground.w), on_ground), (float8)(1.0f), lit), pixels);
    for (int r = 0; r < rows; ++r) out_color[(y0 + r) * f->width + x] = pixels[r];
    held &= ~geometry & (int8)(shade_geometry - 1); /* the pixels to clear here */
    geometry &= ahead & (int8)(-shade_geometry);    /* the near triangles' pixels to shade here */
    if (!lanes_any(geometry | held)) return;
    lit = (int8)(0);
#endif
    int lit_of[8], geometry_of[8], ahead_of[8], held_of[8];
    uint id_of[8];
    float z_of[8], zg_of[8], rgb[3][8], n[3][8];
    vstore8(lit, 0, lit_of), vstore8(geometry, 0, geometry_of), vstore8(ahead, 0, ahead_of), vstore8(id, 0, id_of);
    vstore8(held, 0, held_of);
    vstore8(z, 0, z_of), vstore8(zg, 0, zg_of);
    vstore8(color.x, 0, rgb[0]), vstore8(color.y, 0, rgb[1]), vstore8(color.z, 0, rgb[2]);
    vstore8(normal.x, 0, n[0]), vstore8(normal.y, 0, n[1]), vstore8(normal.z, 0, n[2]);
    for (int r = 0; r < rows; ++r) {
        const int y = y0 + r, pixel = y * f->width + x;
        if (held_of[r] && !shade_geometry && !geometry_of[r]) visibility_clear(visibility, pixel);
        if (lit_of[r]) {
            write_outputs(f, pixel, 1, z_of[r], (float3)(rgb[0][r], rgb[1][r], rgb[2][r]),
                          (float3)(n[0][r], n[1][r], n[2][r]), (int)id_of[r], CROWD_OUTPUT_ARGS);
        } else if (geometry_of[r] && ahead_of[r] && shade_geometry) {
            shade_geometry_pixel(f, (int)(id_of[r] & ~CROWD_GEOMETRY_BIT), z_of[r], x, y, CROWD_MESH_ARGS, triangles,
                                 screen, CROWD_OUTPUT_ARGS);
        } else if (!FLAT_BACKDROP) {
            write_backdrop(f, pixel, crowd_pixel_ray(f, x, y), zg_of[r], CROWD_OUTPUT_ARGS);
        }
    }
}

/* A block of ground and sky with a flat backdrop (colours `ground` and `sky`), row by row;
 * zg: per column, the ground's depths. A block of one of them (most are) is written four
 * pixels a store (an empty frame's tiles 1.07 -> 0.91 ms). */
inline void write_flat_backdrop(__constant CrowdFrame* f, int bx, int by, const float8* zg, float4 ground, float4 sky,
                                __global float4* out_color)
{
    int8 some_ground = (int8)(0), all_ground = (int8)(-1);
    for (int c = 0; c < 8; ++c) {
        const int8 on_ground = zg[c] < INFINITY;
        some_ground |= on_ground;
        all_ground &= on_ground;
    }
    if (bx + 8 <= f->width && (lanes_all(all_ground) || !lanes_any(some_ground))) {
        const float4 colour = lanes_all(all_ground) ? ground : sky;
        const float16 four = (float16)(colour, colour, colour, colour);
        for (int r = 0; r < 8 && by + r < f->height; ++r) {
            __global float* const row = (__global float*)(out_color + (by + r) * f->width + bx);
            vstore16(four, 0, row);
            vstore16(four, 1, row);
        }
        return;
    }
    const float* const zg_of = (const float*)zg;
    for (int r = 0; r < 8 && by + r < f->height; ++r) {
        __global float4* const row = out_color + (by + r) * f->width + bx;
        for (int c = 0; c < 8 && bx + c < f->width; ++c) row[c] = zg_of[8 * c + r] < INFINITY ? ground : sky;
    }
}

/* Pass 5's rasterization of the binned billboards and the shading of every pixel, a block of
 * 8 x 8 pixels per work-item: each walks the billboards of its tile's bin that cover its block
 * (each set up once, in `binned`, by the bin fill), column by column with the eight rows in
 * lanes, and keeps per pixel the fragment that wins: the smallest (depth, id), so the image
 * does not depend on the order of the bins. No atomics and no second walk: a pixel's winner
 * comes with its texel. The alpha test reads `opaque`, one bit per atlas texel (alpha at least
 * 0.5), not the 8-byte texels: 64 times less memory to miss in. In the tiles `tile_marks`
 * names, the visibility buffer's fragments (small billboards, near triangles) compete too: a
 * small billboard's texel comes from its key (or, where keys hold no texel, is worked out
 * again for the pixel it won); a near triangle's pixel is shaded here from its id with
 * shade_geometry (every near character's projected vertices in `screen`), else by the
 * triangles' shade walk after this pass, which finds it still in the visibility buffer. The
 * block is then shaded column by column with the rows in lanes, as it was walked; with a flat
 * backdrop, a block nothing but ground and sky reached is written row by row. */
__kernel void crowd_tiles(__constant CrowdFrame* f, CROWD_MESH_DECL, __global const int4* triangles,
                          __global const float4* screen, __global const uint* views, __global const uint* offsets,
                          __global const CrowdBinned* binned, __global const int* bins, __global const uint* bin_rects,
                          __global const float2* stack_v, __global const uint2* atlas, __global const uint* opaque,
                          __global uint* visibility, __global const uint* tile_marks, const int shade_geometry,
                          CROWD_OUTPUTS)
{
    const int bx = 8 * get_global_id(0), by = 8 * get_global_id(1);
    if (bx >= f->width || by >= f->height) return;
    const int tile = (by / CROWD_TILE) * crowd_tiles_x(f) + bx / CROWD_TILE;
    const uint first = offsets[tile], last = offsets[tile + 1];
    const float8 rows = (float)by + (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
    float8 zg[8]; /* per column: the ground's depth, the rays' y components as crowd_pixel_ray works them out */
    for (int c = 0; c < 8; ++c)
        zg[c] = ground_depths(f, f->ray0[1] + (float)(bx + c) * f->ray_dx[1] + rows * f->ray_dy[1]);
    const float3 ground_color = (float3)(f->ground_color[0], f->ground_color[1], f->ground_color[2]);
    const float3 down = (float3)(0.0f, -1.0f, 0.0f), up = (float3)(0.0f, 1.0f, 0.0f); /* any ray to the ground */
    const float4 ground = (float4)(shade_surface(f, down, ground_color, up), 1.0f), sky = sky_color(f);
#if FLAT_BACKDROP
    if (!tile_marks[tile] && first == last) { /* a tile nothing reached (the sky, mostly) */
        write_flat_backdrop(f, bx, by, zg, ground, sky, out_color);
        return;
    }
#endif
    /* Per column of the block, its eight rows in lanes, the winning fragment: its depth, key
     * (as the visibility buffer keeps it: see CROWD_TEXEL_BITS), texel and character's pose
     * (for the shading, which then reads no character). */
    float8 best_z[8];
    uint8 best_key[8], best_pose[8];
    int8 best_texel[8];
    for (int c = 0; c < 8; ++c)
        best_z[c] = (float8)(INFINITY), best_key[c] = (uint8)(CROWD_NO_HIT), best_pose[c] = (uint8)(0u),
        best_texel[c] = (int8)(-1);
    /* Per column, the rows whose pixel held a fragment in the visibility buffer. When this
     * pass shades geometry it clears the buffer once read (for the next frame); else the
     * triangles' shade walk still needs the pixels near triangles won, and those are left. */
    int8 held[8];
    int held_any = 0, won_any = 0; /* whether the visibility buffer, or the walk, gave this block a fragment */
    for (int c = 0; c < 8; ++c) held[c] = (int8)(0);
    if (tile_marks[tile]) {
        /* Each column's eight entries gathered, the rows in lanes (rows past the frame's
         * foot read row 0 and are masked). */
        const int8 row_of = by + (int8)(0, 1, 2, 3, 4, 5, 6, 7);
        const int8 in_frame = row_of < f->height;
        const int8 first_word = 2 * (select((int8)(by), row_of, in_frame) * f->width + bx);
        for (int c = 0; c < 8 && bx + c < f->width; ++c) {
            const int8 w = first_word + 2 * c;
            const uint8 key = gather_uint8(visibility, w), z = gather_uint8(visibility, w + 1);
            held[c] = in_frame & (key != (uint8)(CROWD_NO_HIT));
            best_key[c] = select((uint8)(CROWD_NO_HIT), key, held[c]);
            best_z[c] = select((float8)(INFINITY), as_float8(z), held[c]);
            held_any |= lanes_any(held[c]);
        }
        if (shade_geometry)
            for (int r = 0; r < 8 && by + r < f->height; ++r)
                for (int c = 0; c < 8 && bx + c < f->width; ++c)
                    visibility_clear(visibility, (by + r) * f->width + bx + c);
    }
    /* The bin's entries eight at a time: their rectangles tested against the block in lanes
     * (most miss it, and a branch per entry mispredicted), then the ones that meet it walked. */
    for (uint e0 = first; e0 < last; e0 += 8) {
        const uint16 words = vload16(0, bin_rects + 2 * e0); /* (x0 | x1 << 16, y0 | y1 << 16) each */
        const uint8 rx = words.even, ry = words.odd;
        const int8 meets = ((rx & 0xffffu) <= (uint)(bx + 7)) & ((rx >> 16) >= (uint)bx) &
                           ((ry & 0xffffu) <= (uint)(by + 7)) & ((ry >> 16) >= (uint)by) &
                           ((uint8)(e0) + (uint8)(0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u) < (uint8)(last));
        for (uint lanes = lanes_bits(meets); lanes; lanes &= lanes - 1u) {
            const uint e = e0 + 31u - clz(lanes & (0u - lanes)); /* the lowest lane left */
            const CrowdBinned record = binned[bins[e]];
            won_any |= walk_binned(f, &record, unpack_rect(bin_rects[2 * e], bin_rects[2 * e + 1]), bx, rows, opaque,
                                   best_z, best_key, best_texel, best_pose);
        }
    }
    /* Every pixel of the block, column by column, its eight rows in lanes. */
#if FLAT_BACKDROP
    if (!won_any && !held_any) { /* nothing here but ground and sky after all */
        write_flat_backdrop(f, bx, by, zg, ground, sky, out_color);
        return;
    }
#endif
#if !CROWD_TEXEL_BITS
    CrowdSpansCache small;
    small.id = CROWD_NO_HIT;
#endif
    for (int c = 0; c < 8 && bx + c < f->width; ++c) {
        const int x = bx + c;
        const uint8 key = best_key[c];
        const int8 geometry = (key != (uint8)(CROWD_NO_HIT)) & ((key & CROWD_GEOMETRY_BIT) != 0u);
        const int8 billboard = (key != (uint8)(CROWD_NO_HIT)) & ~geometry;
#if CROWD_TEXEL_BITS
        resolve_small_billboards(f, characters, views, billboard & (best_texel[c] < 0), key, &best_texel[c],
                                 &best_pose[c]);
        const uint8 id = select(key, key >> CROWD_TEXEL_BITS, billboard); /* the characters' ids */
#else
        resolve_small_billboards(f, characters, views, stack_v, billboard & (best_texel[c] < 0), key, (float)x, rows,
                                 &best_texel[c], &best_pose[c], &small);
        const uint8 id = key;
#endif
        const int8 ahead = ~(zg[c] < best_z[c]); /* of the ground */
        const int8 lit_billboard = billboard & (best_texel[c] >= 0) & ahead;
        CrowdLanes3 color = {0.0f, 0.0f, 0.0f}, normal = color;
        if (lanes_any(lit_billboard))
            shade_billboard_lanes(f, atlas, lit_billboard, id, best_texel[c], best_pose[c], (float)x, rows, &color,
                                  &normal);
        write_column(f, x, by, id, best_z[c], zg[c], lit_billboard, geometry, ahead, color, normal, ground, sky,
                     held[c], shade_geometry, visibility, CROWD_MESH_ARGS, triangles, screen, CROWD_OUTPUT_ARGS);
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
