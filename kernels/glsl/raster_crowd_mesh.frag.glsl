/* A near character's pixel: vertex colour, times its texture's nearest texel (wrapping) when
 * the triangle has one, times the tint; the shared shading. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "glsl/raster_pixel.glsl"
#include "glsl/raster_crowd.glsl"
#include "glsl/raster_crossfade.glsl"

layout(binding = 0) uniform sampler2D albedo_texture; /* nearest, repeating */
uniform int textured;

in vec3 world_position;
in vec3 world_normal;
in vec2 uv;
in vec3 albedo;
flat in int character;

void main()
{
#if CROSSFADE
    if (!crossfade_keeps(character, TRIVIEW_TIER_GEOMETRY)) discard;
#endif
    vec3 surface = albedo;
    if (textured != 0) surface *= texture(albedo_texture, uv).rgb;
#if TINT
    surface *= crowd_tint(uint(crowd_seed), uint(character));
#endif
    vec3 normal = dot(world_normal, world_normal) > 0.0f ? normalize(world_normal) : vec3(0.0f, 1.0f, 0.0f);
    float z = dot(world_position - camera_position, camera_forward);
    out_color = shade(surface, normal, pixel_ray());
    out_depth = vec2(z, gl_FragCoord.z);
    out_normal = vec4(normal, 0.0f);
    out_ids = ivec2(0, character);
}
