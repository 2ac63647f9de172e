/* The raster path's 3-view proxy: each listed instance's impostor box as 12 triangles, wound
 * counter-clockwise seen from outside. The renderer culls the front faces and draws the back
 * ones: the same pixels as the front faces from outside, and still every pixel when the
 * camera is inside the box (where the front faces lie behind it). */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"

#include "glsl/raster_impostors.glsl"
layout(std430, binding = 8) readonly buffer DrawList { int draw_list[]; }; /* the 3-view tier's instances */

flat out int instance;

/* Corner k of the box: bit 0 x, bit 1 y, bit 2 z. */
const int kCorners[36] = int[36](0, 2, 3, 0, 3, 1,  /* -z */
                                 4, 5, 7, 4, 7, 6,  /* +z */
                                 0, 4, 6, 0, 6, 2,  /* -x */
                                 1, 3, 7, 1, 7, 5,  /* +x */
                                 0, 1, 5, 0, 5, 4,  /* -y */
                                 2, 6, 7, 2, 7, 3); /* +y */

void main()
{
    instance = draw_list[gl_InstanceID];
    int imp = instance_impostor(instance) * IMPOSTOR_STRIDE;
    vec3 lo = impostor_vec3(imp + IMPOSTOR_BOX_MIN), hi = impostor_vec3(imp + IMPOSTOR_BOX_MAX);
    /* A mirroring transform turns the winding around; so does reading the corners backwards. */
    mat3 linear = instance_linear(instance, PLACEMENT_TO_WORLD);
    int k = kCorners[determinant(linear) < 0.0 ? 35 - gl_VertexID : gl_VertexID];
    vec3 corner = vec3((k & 1) != 0 ? hi.x : lo.x, (k & 2) != 0 ? hi.y : lo.y, (k & 4) != 0 ? hi.z : lo.z);
    gl_Position = view_projection * vec4(instance_to_world(instance, corner), 1.0);
}
