/* The crowd's ground plane y = 0, per pixel from its camera ray, with the depth it has on the
 * compute path, so that billboards and near geometry are hidden below it alike. Elsewhere the
 * target keeps its clear (the background). */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "glsl/raster_pixel.glsl"
#include "glsl/raster_crowd.glsl"

void main()
{
    vec3 dir = pixel_ray();
    if (crowd_ground == 0 || dir.y >= 0.0f || camera_position.y <= 0.0f) discard;
    /* The compute path's ray is one unit along the camera axis, so its parameter is z. */
    float z = -camera_position.y * dot(dir, camera_forward) / dir.y;
    if (z < near_plane || z > far_plane) discard;
    float window_depth = tv_gl_depth(z, near_plane, far_plane);
    out_color = shade(crowd_ground_color, vec3(0.0f, 1.0f, 0.0f), dir);
    out_depth = vec2(z, window_depth);
    out_normal = vec4(0.0f, 1.0f, 0.0f, 0.0f);
    out_ids = ivec2(0, TRIVIEW_NO_INSTANCE);
    gl_FragDepth = window_depth;
}
