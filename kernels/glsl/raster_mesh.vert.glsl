/* The raster path's real geometry: a mesh's indexed triangles (vertex attributes: position,
 * normal, uv, albedo), instanced over the object's instances. The instance's transforms come
 * as per-instance attributes (rows of the row-major matrices; display/raster/raster_geometry.cpp),
 * which llvmpipe fetches far faster per vertex than shader storage. */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"

layout(location = 0) in vec3 vertex_position;
layout(location = 1) in vec3 vertex_normal;
layout(location = 2) in vec2 vertex_uv;
layout(location = 3) in vec4 vertex_albedo;
layout(location = 4) in vec4 to_world_row0;
layout(location = 5) in vec4 to_world_row1;
layout(location = 6) in vec4 to_world_row2;
layout(location = 7) in vec3 normal_row0;
layout(location = 8) in vec3 normal_row1;
layout(location = 9) in vec3 normal_row2;
layout(location = 10) in int instance_id;

out vec3 world_position;
out vec3 world_normal;
out vec2 uv;
out vec4 albedo;
flat out int instance;

void main()
{
    instance = instance_id;
    vec4 p = vec4(vertex_position, 1.0);
    world_position = vec3(dot(to_world_row0, p), dot(to_world_row1, p), dot(to_world_row2, p));
    world_normal = vec3(dot(normal_row0, vertex_normal), dot(normal_row1, vertex_normal), dot(normal_row2, vertex_normal));
    uv = vertex_uv;
    albedo = vertex_albedo;
    gl_Position = view_projection * vec4(world_position, 1.0);
}
