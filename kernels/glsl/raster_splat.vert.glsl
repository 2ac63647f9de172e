/* The raster path's splat tier: each listed instance as one point at its box's centre, the
 * pixel the compute path gives it. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"

#include "glsl/raster_impostors.glsl"
layout(std430, binding = 8) readonly buffer DrawList { int draw_list[]; };

flat out int instance;
flat out vec3 center;
flat out vec4 average_albedo;
flat out float average_occlusion;

void main()
{
    instance = draw_list[gl_VertexID];
    int imp = instance_impostor(instance) * IMPOSTOR_STRIDE;
    vec3 lo = impostor_vec3(imp + IMPOSTOR_BOX_MIN), hi = impostor_vec3(imp + IMPOSTOR_BOX_MAX);
    center = instance_to_world(instance, 0.5f * (lo + hi));
    average_albedo = vec4(impostor_vec3(imp + IMPOSTOR_AVERAGE_ALBEDO), impostor_data[imp + IMPOSTOR_AVERAGE_ALBEDO + 3]);
    average_occlusion = impostor_data[imp + IMPOSTOR_AVERAGE_OCCLUSION];
    gl_Position = view_projection * vec4(center, 1.0);
    gl_PointSize = 1.0;
}
