/* Crowd pass 5 on the raster path: one instance per entry of the impostor list, a camera-
 * facing quad (Qx = up x (camera - P), Qy = up) as a four-vertex strip, its atlas cell chosen
 * by crowd_view_of from the heading and the view direction, as the compute path chooses it. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "glsl/raster_crowd.glsl"

layout(std430, binding = 5) readonly buffer CrowdStackRows { vec2 stack_v[]; }; /* bottom, top per stack */

out vec3 world_position;
out vec2 quad_uv; /* across from -Qx, down from the top row */
flat out ivec2 cell_origin;
flat out int character;
flat out vec2 heading_cs;

void main()
{
    character = list_data[gl_InstanceID];
    vec2 xz = character_xz(character);
    uint pose = character_pose(character);
    vec3 base = vec3(xz.x, 0.0f, xz.y);
    float scale = character_scale(character); /* about the base: centre, quad and rows */
    vec3 to_camera = camera_position - vec3(xz.x, crowd_center_y * scale, xz.y);
    vec2 level = to_camera.xz;
    float horizontal = length(level);
    int slice_stack = crowd_view_toward(crowd_slices, crowd_stacks, crowd_elevation_min, crowd_elevation_step, pose,
                                        to_camera.x, to_camera.y, to_camera.z);
    ivec2 view = ivec2(slice_stack % crowd_slices, slice_stack / crowd_slices);
    heading_cs = crowd_heading_cs(pose);
    vec3 qx;
    if (horizontal > 1e-6f) {
        vec2 n = level / horizontal;
        qx = vec3(n.y, 0.0f, -n.x); /* up x n */
    } else {                        /* straight above: face along the heading */
        qx = crowd_to_world(heading_cs, vec3(1.0f, 0.0f, 0.0f));
    }
    vec2 rows = stack_v[view.y];
    cell_origin = ivec2(view.x * crowd_cell, (character_frame(pose) * crowd_stacks + view.y) * crowd_cell);
    int corner = gl_VertexID;
    world_position = base + scale * (((corner & 1) != 0 ? crowd_half_width : -crowd_half_width) * qx +
                                     vec3(0.0f, (corner & 2) != 0 ? rows.y : rows.x, 0.0f));
    quad_uv = vec2((corner & 1) != 0 ? 1.0f : 0.0f, (corner & 2) != 0 ? 0.0f : 1.0f);
    /* GL clips a quad the near plane cuts; the compute path leaves out the same pixels. */
    gl_Position = view_projection * vec4(world_position, 1.0f);
}
