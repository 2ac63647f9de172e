#ifndef TRIVIEW_CROWD_BILLBOARD_H
#define TRIVIEW_CROWD_BILLBOARD_H
/* A character's billboard, as both its rasterization and the resolve pass see it: the atlas
 * view chosen from its heading and the view direction, its animation frame, and the camera-
 * facing quad Qx = up x (camera - P), Qy = up. Needs crowd_shared.h and OpenCL C. */

#include "crowd_view.h"

inline float3 crowd_camera(__constant CrowdFrame* f) { return (float3)(f->position[0], f->position[1], f->position[2]); }
inline float3 crowd_forward(__constant CrowdFrame* f) { return (float3)(f->forward[0], f->forward[1], f->forward[2]); }

/* The atlas views nearest eight directions (x, y, z) in the character's frame, as stack *
 * slices + slice (see crowd_view_of). */
inline int8 crowd_select_views(__constant CrowdFrame* f, float8 x, float8 y, float8 z)
{
    return crowd_view_toward(f->slices, f->stacks, f->elevation_min, f->elevation_step, (uint8)(0u), x, y, z);
}

inline int crowd_frame_of(__constant CrowdFrame* f, tv_uint pose)
{
#if ANIMATED
    return crowd_frame_index(CROWD_PHASE(pose), f->frames);
#else
    return 0;
#endif
}

typedef struct {
    float3 base;   /* on the ground, below the character's centre */
    float3 qx;     /* unit, horizontal */
    float3 normal; /* unit, horizontal, towards the camera */
    float v0, v1;  /* heights of the quad's bottom and top (the stack's rows) */
    int cell_x, cell_y; /* the cell's first texel in the atlas */
    int cell;           /* the cell's index, (frame * stacks + stack) * slices + slice */
} CrowdBillboard;

/* The camera-facing normals (nx, 0, nz) of eight characters' quads at (x, z), in lanes, into
 * nx[0 .. 7] and nz[0 .. 7]: unit, horizontal, towards the camera, and the quad's axis is
 * qx = up x n = (nz, 0, -nx). A character straight below the camera faces along its
 * heading. */
inline void crowd_billboard_normals(__constant CrowdFrame* f, float8 x, float8 z, uint8 pose, float* nx, float* nz)
{
    const float8 fx = f->position[0] - x, fz = f->position[2] - z;
    const float8 horizontal = sqrt(fx * fx + fz * fz);
    const float8 inv = 1.0f / horizontal;
    vstore8(fx * inv, 0, nx);
    vstore8(fz * inv, 0, nz);
    const int8 level = horizontal > 1e-6f;
    if (all(level)) return;
    int levels[8];
    uint poses[8];
    vstore8(level, 0, levels);
    vstore8(pose, 0, poses);
    for (int i = 0; i < 8; ++i)
        if (!levels[i]) { /* the heading turns model +z, the quad's normal, to (sin, 0, cos) */
            const float2 cs = crowd_heading_cs(poses[i]);
            nx[i] = cs.y;
            nz[i] = cs.x;
        }
}

/* The quad's placement, which needs no view: its base and axes from its lane of
 * crowd_billboard_normals. */
inline CrowdBillboard crowd_billboard_at(float x, float z, float nx, float nz)
{
    CrowdBillboard b;
    b.base = (float3)(x, 0.0f, z);
    b.normal = (float3)(nx, 0.0f, nz);
    b.qx = (float3)(nz, 0.0f, -nx);
    return b;
}

/* One character's placement, as its lane of the eight-character passes finds it. */
inline CrowdBillboard crowd_billboard_place(__constant CrowdFrame* f, CrowdCharacter ch)
{
    float nx[8], nz[8];
    crowd_billboard_normals(f, (float8)(ch.x), (float8)(ch.z), (uint8)(ch.pose), nx, nz);
    return crowd_billboard_at(ch.x, ch.z, nx[0], nz[0]);
}

/* The billboard shows the atlas cell of view (slice, stack) in the cell row `row` (frame *
 * stacks + stack): its first texel, and the stack's rows as the quad's bottom and top. */
inline void crowd_billboard_cell(__constant CrowdFrame* f, __global const float2* stack_v, int slice, int stack,
                                 int row, CrowdBillboard* b)
{
    const float2 v = stack_v[stack];
    b->v0 = v.x;
    b->v1 = v.y;
    b->cell_x = slice * f->cell;
    b->cell_y = row * f->cell;
    b->cell = row * f->slices + slice;
}

/* The billboard's plane crossing as linear forms in pixel coordinates: with the pixel ray
 * d(x, y) = ray0 + x ray_dx + y ray_dy, the ray parameter is t = k / dot(d, normal), and the
 * crossing's offset along qx and its height are linear in t d: a division per pixel. */
typedef struct {
    float3 den;    /* dot(d, normal) = den.x + x den.y + y den.z */
    float3 along;  /* dot(d, qx) */
    float3 rise;   /* d.y */
    float k;       /* dot(base - o, normal) */
    float u0, h0;  /* the camera's own offset along qx and height, from the base */
    float v_scale; /* 1 / (v1 - v0): multiplications per pixel, not divisions */
} CrowdBillboardSpan;

/* dot(d(x, y), n) as a linear form, for a horizontal n (n.y = 0: the billboard's normal and
 * axis), so the ray's y terms drop out. */
inline float3 crowd_linear_form(__constant CrowdFrame* f, float3 n)
{
    return (float3)(f->ray0[0] * n.x + f->ray0[2] * n.z, f->ray_dx[0] * n.x + f->ray_dx[2] * n.z,
                    f->ray_dy[0] * n.x + f->ray_dy[2] * n.z);
}

inline CrowdBillboardSpan crowd_billboard_span(__constant CrowdFrame* f, const CrowdBillboard* b, float3 o)
{
    CrowdBillboardSpan s;
    s.den = crowd_linear_form(f, b->normal);
    s.along = crowd_linear_form(f, b->qx);
    s.rise = (float3)(f->ray0[1], f->ray_dx[1], f->ray_dy[1]); /* d.y */
    s.k = dot(b->base - o, b->normal);
    s.u0 = dot(o - b->base, b->qx);
    s.h0 = o.y - b->base.y;
    s.v_scale = 1.0f / (b->v1 - b->v0);
    return s;
}

/* Rows y .. y + 7 of the billboard's pixel column x at once (eight lanes: one vector
 * division and conversion for eight pixels, where a CPU compiler vectorizes none of a walk's
 * scalar code): the atlas texel each pixel sees, or -1 outside the quad, and in *t the ray
 * parameter (the depth along the camera axis). The depth pass, the shade walk and the resolve
 * pass all read texels from here, so a pixel's texel is the same in each; contraction is off
 * so that no compiler fuses the same expression differently in different callers. */
inline int8 crowd_billboard_texels(__constant CrowdFrame* f, const CrowdBillboard* b, const CrowdBillboardSpan* s,
                                   int x, int y, float8* t)
{
#pragma OPENCL FP_CONTRACT OFF
    const float fx = (float)x;
    const float8 fy = (float8)((float)y) + (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
    const float8 den = (float8)(s->den.x + fx * s->den.y) + fy * s->den.z;
    *t = (float8)(s->k) / den;
    const float8 along = (float8)(s->along.x + fx * s->along.y) + fy * s->along.z;
    const float8 rise = (float8)(s->rise.x + fx * s->rise.y) + fy * s->rise.z;
    const float8 u = ((float8)(s->u0) + *t * along + f->half_width) * f->u_scale;
    const float8 v = ((float8)(b->v1) - ((float8)(s->h0) + *t * rise)) * s->v_scale;
    const int8 inside = fabs(den) >= 1e-12f & u >= 0.0f & u < 1.0f & v >= 0.0f & v < 1.0f;
    /* Lanes outside are masked below: their conversions may be of anything. */
    const int8 tx = min(convert_int8(u * (float)f->cell), f->cell - 1);
    const int8 ty = min(convert_int8(v * (float)f->cell), f->cell - 1);
    return select((int8)(-1), (b->cell_y + ty) * f->atlas_width + b->cell_x + tx, inside);
}

/* The camera ray through pixel (x, y)'s centre (y grows downwards), scaled to one unit along
 * the camera axis, so a ray parameter is the distance along that axis (z). Linear in x, y. */
inline float3 crowd_pixel_ray(__constant CrowdFrame* f, int x, int y)
{
    return (float3)(f->ray0[0], f->ray0[1], f->ray0[2]) + (float)x * (float3)(f->ray_dx[0], f->ray_dx[1], f->ray_dx[2]) +
           (float)y * (float3)(f->ray_dy[0], f->ray_dy[1], f->ray_dy[2]);
}

/* Whether a billboard's pixels are shaded by walking it again (large on screen: one setup
 * for many pixels) or one by one in the resolve pass (a setup per pixel, but only for the
 * pixels it won: far billboards cover a pixel or two). */
inline int crowd_billboard_walked(__constant CrowdFrame* f, CrowdCharacter ch)
{
    const float3 rel = (float3)(ch.x, f->center_y, ch.z) - crowd_camera(f);
    return dot(rel, crowd_forward(f)) < f->walk_depth;
}

/* A world point in camera space: along right, up and forward (z, the depth). */
inline float3 crowd_view_space(__constant CrowdFrame* f, float3 p)
{
    const float3 rel = p - crowd_camera(f);
    return (float3)(dot(rel, (float3)(f->right[0], f->right[1], f->right[2])),
                    dot(rel, (float3)(f->up[0], f->up[1], f->up[2])), dot(rel, crowd_forward(f)));
}

/* A camera-space point in front of the camera on the screen: pixel coordinates and z. */
inline float3 crowd_project_view(__constant CrowdFrame* f, float3 c)
{
    const float iz = 1.0f / c.z; /* one division per point: paid per vertex */
    return (float3)(0.5f * f->width + c.x * iz * f->focal[0], 0.5f * f->height - c.y * iz * f->focal[1], c.z);
}

/* A vertex as the triangle pass reads it: on the screen with w = 0, or, nearer than the near
 * plane (where it has no usable screen position), its camera-space position with w = 1. */
inline float4 crowd_screen_vertex(__constant CrowdFrame* f, float3 c)
{
    return c.z < f->near_plane ? (float4)(c, 1.0f) : (float4)(crowd_project_view(f, c), 0.0f);
}

#endif
