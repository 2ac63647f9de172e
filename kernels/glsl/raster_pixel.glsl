/* Fragment-stage helpers of the raster path: the pixel's camera ray, exactly as the compute
 * path forms it, the shading of kernels/common/shading.h, and the outputs (the attachments of
 * display/gl/frame_target.hpp). */
#include "common/shading.h"

layout(location = 0) out vec4 out_color;
layout(location = 1) out vec2 out_depth; /* linear depth along the camera axis, window depth */
layout(location = 2) out vec4 out_normal;
layout(location = 3) out ivec2 out_ids; /* iterations, instance id */

/* Pixel (x, y), y down the image, has its centre at gl_FragCoord (x + 0.5, height - y - 0.5). */
vec3 pixel_ray()
{
    float xc = gl_FragCoord.x;                        /* x + 0.5 */
    float yc = float(image_height) - gl_FragCoord.y; /* y + 0.5 */
    float u = (2.0f * xc / float(image_width) - 1.0f) * tan_half_fov_y * aspect;
    float v = (1.0f - 2.0f * yc / float(image_height)) * tan_half_fov_y;
    return normalize(camera_forward + u * camera_right + v * camera_up);
}

/* `occlusion`: the baked open share that scales the ambient light under effects.occlusion
 * (OCCLUSION=1), as the compute path's trace does; ignored otherwise. */
vec4 shade_occluded(vec3 surface_albedo, vec3 normal, vec3 dir, float occlusion)
{
#if TEXTURE
    vec3 albedo = surface_albedo;
#else
    vec3 albedo = vec3(0.8f);
#endif
#if SHADING == 0
    vec3 lit = albedo;
#if OCCLUSION
    lit *= occlusion;
#endif
#else
    vec3 lit = albedo * ambient;
#if OCCLUSION
    lit *= occlusion;
#endif
    vec3 to_eye = -dir;
    vec3 n = tv_facing(normal, to_eye);
    for (int l = 0; l < light_count; ++l)
        lit += tv_light_term(albedo, n, to_eye, -light_direction[l], light_color[l], SHADING == 2 ? 1 : 0);
#endif
    return vec4(lit, 1.0f);
}

vec4 shade(vec3 surface_albedo, vec3 normal, vec3 dir) { return shade_occluded(surface_albedo, normal, dir, 1.0f); }
