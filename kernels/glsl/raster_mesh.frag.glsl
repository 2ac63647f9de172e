/* Shading of the real geometry with the model every path shares (shading.h); the albedo is
 * the vertex colour times the material's, times its texture when it has one. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "glsl/raster_pixel.glsl"

layout(binding = 0) uniform sampler2D albedo_texture; /* 1x1 white when the material has none */

in vec3 world_position;
in vec3 world_normal;
in vec2 uv;
in vec4 albedo;
flat in int instance;

void main()
{
    vec3 dir = pixel_ray();
    vec3 normal = normalize(world_normal);
    vec4 surface = albedo * texture(albedo_texture, uv);
    out_color = shade(surface.xyz, normal, dir);
    out_depth = vec2(dot(world_position - camera_position, camera_forward), gl_FragCoord.z);
    out_normal = vec4(normal, 0.0f);
    out_ids = ivec2(0, instance);
}
