/* Crowd pass 6 on the raster path: one instance per entry of the geometry list, the bind
 * mesh's triangles with each vertex taken from the character's posed frame (the paper's
 * display lists, as one buffer of frames), turned by its heading and placed. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "glsl/raster_crowd.glsl"

layout(std430, binding = 6) readonly buffer CrowdPosedPositions { vec4 posed_position[]; };
layout(std430, binding = 7) readonly buffer CrowdPosedNormals { vec4 posed_normal[]; };

layout(location = 0) in vec2 vertex_uv;
layout(location = 1) in vec3 vertex_albedo;

out vec3 world_position;
out vec3 world_normal;
out vec2 uv;
out vec3 albedo;
flat out int character;

void main()
{
    character = list_data[crowd_list_capacity - 1 - gl_InstanceID];
    vec2 xz = character_xz(character);
    uint pose = character_pose(character);
    vec2 cs = crowd_heading_cs(pose);
    int v = character_frame(pose) * crowd_vertices + gl_VertexID;
    world_position = vec3(xz.x, 0.0f, xz.y) + character_scale(character) * crowd_to_world(cs, posed_position[v].xyz);
    world_normal = crowd_to_world(cs, posed_normal[v].xyz);
    uv = vertex_uv;
    albedo = vertex_albedo;
    gl_Position = view_projection * vec4(world_position, 1.0f);
}
