/* The raster path's splat tier, per point: the object's mean albedo at the distance of its
 * centre, shaded facing the eye, as the compute path draws a splat. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "glsl/raster_pixel.glsl"

flat in int instance;
flat in vec3 center;
flat in vec4 average_albedo;
flat in float average_occlusion;

void main()
{
    vec3 dir = pixel_ray();
    float z_eye = length(center - camera_position) * dot(dir, camera_forward);
    float window_depth = tv_gl_depth(z_eye, near_plane, far_plane);
    gl_FragDepth = window_depth;
    out_color = shade_occluded(average_albedo.xyz, -dir, dir, average_occlusion);
    out_depth = vec2(z_eye, window_depth);
    out_normal = vec4(-dir, 0.0f);
    out_ids = ivec2(0, instance);
}
