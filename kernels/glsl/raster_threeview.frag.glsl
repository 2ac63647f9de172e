/* The raster path's 3-view trace: per fragment of an instance's proxy box, the pixel's ray
 * in object space, the march of threeview_step.h (the very header the OpenCL kernel
 * compiles), the stored surface, shading.h's shading, and gl_FragDepth at the hit. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"

layout(std430, binding = 0) readonly buffer Texels { vec4 texels[]; };
layout(std430, binding = 1) readonly buffer Attributes { vec4 attributes[]; };
#include "glsl/raster_impostors.glsl"

#define TV_DATA_DECL ivec3 tv_offsets, ivec3 tv_widths
#define TV_DATA tv_offsets, tv_widths
#define TV_FETCH(view, i, j) \
    texels[((view) == 0 ? tv_offsets.x : (view) == 1 ? tv_offsets.y : tv_offsets.z) + \
           (j) * ((view) == 0 ? tv_widths.x : (view) == 1 ? tv_widths.y : tv_widths.z) + (i)]
#include "threeview/threeview_step.h"
#include "glsl/raster_pixel.glsl"
#include "glsl/raster_crossfade.glsl"

flat in int instance;

void main()
{
#if CROSSFADE
    if (!crossfade_keeps(instance, TRIVIEW_TIER_THREEVIEW)) discard;
#endif
    vec3 dir = pixel_ray();
    vec3 o = instance_to_object(instance, camera_position);
    vec3 d_scaled = instance_to_object_vector(instance, dir);
    float scale = length(d_scaled); /* object units per world unit along this ray */
    vec3 d = d_scaled / scale;

    int imp = instance_impostor(instance) * IMPOSTOR_STRIDE;
    TvBox box;
    box.lo = impostor_vec3(imp + IMPOSTOR_BOX_MIN);
    box.hi = impostor_vec3(imp + IMPOSTOR_BOX_MAX);
    box.h = impostor_data[imp + IMPOSTOR_H];
    box.bias = impostor_data[imp + IMPOSTOR_BIAS];
    box.radius = impostor_data[imp + IMPOSTOR_RADIUS];
    box.cells = impostor_ivec3(imp + IMPOSTOR_CELLS);
    vec2 span = tv_box_range(o, d, box.lo, box.hi, vec2(near_plane * scale, TV_FAR * scale));
    if (!(span.x <= span.y)) discard;

    ivec3 offsets = impostor_ivec3(imp + IMPOSTOR_TEXEL_OFFSET);
    ivec3 widths = ivec3(box.cells.x, box.cells.z, box.cells.x);
    TvMarch m = tv_march(o, d, span, box, mode, min_step, max_iterations, offsets, widths);
    if (m.hit == 0) discard;
    float t_world = m.t / scale;

    vec3 p = o + m.t * d;
    TvSurface surface = tv_select_surface(p, d, m.cell, offsets, widths);
    int i = surface.view == 1 ? m.cell.z : m.cell.x;
    int j = surface.view == 2 ? m.cell.z : m.cell.y;
    int view_offset = surface.view == 0 ? offsets.x : surface.view == 1 ? offsets.y : offsets.z;
    int view_width = surface.view == 0 ? widths.x : surface.view == 1 ? widths.y : widths.z;
    int attribute_index = 4 * (view_offset + j * view_width + i) + 2 * surface.back;
    vec3 normal = normalize(instance_normal(instance, attributes[attribute_index].xyz));
    vec4 albedo = attributes[attribute_index + 1];

    float z_eye = t_world * dot(dir, camera_forward);
    float window_depth = tv_gl_depth(z_eye, near_plane, far_plane);
    gl_FragDepth = window_depth;
    out_color = shade_occluded(albedo.xyz, normal, dir, attributes[attribute_index].w);
    out_depth = vec2(z_eye, window_depth);
    out_normal = vec4(normal, 0.0f);
    out_ids = ivec2(m.iterations, instance);
}
