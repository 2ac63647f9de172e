/* A billboard's pixel: the nearest atlas texel of its cell (colour and packed normal, RGBA8 as
 * the compute path holds them), the alpha test at 0.5, the tint, the shared shading. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "glsl/raster_pixel.glsl"
#include "glsl/raster_crowd.glsl"
#include "glsl/raster_crossfade.glsl"

layout(binding = 0) uniform usampler2D atlas_color;
layout(binding = 1) uniform usampler2D atlas_normal;

in vec3 world_position;
in vec2 quad_uv;
flat in ivec2 cell_origin;
flat in int character;
flat in vec2 heading_cs;

void main()
{
#if CROSSFADE
    if (!crossfade_keeps(character, TRIVIEW_TIER_BILLBOARD)) discard;
#endif
    ivec2 texel = clamp(ivec2(quad_uv * float(crowd_cell)), ivec2(0), ivec2(crowd_cell - 1));
    uvec4 c = texelFetch(atlas_color, cell_origin + texel, 0);
    if (c.a < 128u) discard;
    vec3 albedo = vec3(c.rgb) / 255.0f;
#if TINT
    albedo *= crowd_tint(uint(crowd_seed), uint(character));
#endif
    vec3 packed_normal = vec3(texelFetch(atlas_normal, cell_origin + texel, 0).rgb) / 255.0f;
    vec3 normal = crowd_to_world(heading_cs, normalize(packed_normal * 2.0f - 1.0f));
    float z = dot(world_position - camera_position, camera_forward);
    out_color = shade(albedo, normal, pixel_ray());
    out_depth = vec2(z, gl_FragCoord.z);
    out_normal = vec4(normal, 0.0f);
    out_ids = ivec2(0, character);
}
