/* The raster path's billboard tier, per fragment: where the pixel's ray meets the cell's quad,
 * the texel there if opaque (else nothing), its colour and normal, shading.h's shading, and
 * gl_FragDepth at the crossing: what the compute path's tv_billboard_hit finds. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "threeview/billboard_quad.h"
#include "glsl/raster_pixel.glsl"
#include "glsl/raster_crossfade.glsl"

layout(std430, binding = 7) readonly buffer BillboardTexels { vec4 billboard_texels[]; };

flat in int instance;
flat in vec3 quad_corner;
flat in vec3 quad_u;
flat in vec3 quad_v;
flat in ivec3 quad_texels;
flat in float average_occlusion;

void main()
{
#if CROSSFADE
    if (!crossfade_keeps(instance, TRIVIEW_TIER_BILLBOARD)) discard;
#endif
    vec3 dir = pixel_ray();
    TvQuadEdges q;
    q.corner = quad_corner;
    q.u = quad_u;
    q.v = quad_v;
    vec3 c = tv_quad_crossing(q, camera_position, dir);
    if (!(c.x > near_plane && c.x < TV_FAR)) discard;
    if (!(c.y >= 0.0f && c.y < 1.0f && c.z >= 0.0f && c.z < 1.0f)) discard;
    int texel = tv_cell_texel(c.y, c.z, quad_texels.y, quad_texels.x, quad_texels.z);
    vec4 colour = billboard_texels[2 * texel];
    if (colour.w < 0.5f) discard;
    vec3 normal = normalize(instance_normal(instance, billboard_texels[2 * texel + 1].xyz));
    float z_eye = c.x * dot(dir, camera_forward);
    float window_depth = tv_gl_depth(z_eye, near_plane, far_plane);
    gl_FragDepth = window_depth;
    out_color = shade_occluded(colour.xyz, normal, dir, average_occlusion);
    out_depth = vec2(z_eye, window_depth);
    out_normal = vec4(normal, 0.0f);
    out_ids = ivec2(0, instance);
}
