/* The raster path's real geometry: a mesh's indexed triangles (vertex attributes: position,
 * normal, uv, albedo), instanced over the object's instances. */
#include "tv_prelude_glsl.h"
#include "raster_frame.glsl"

layout(location = 0) in vec3 vertex_position;
layout(location = 1) in vec3 vertex_normal;
layout(location = 2) in vec2 vertex_uv;
layout(location = 3) in vec4 vertex_albedo;

uniform int first_instance; /* the object's first instance among the scene's */

out vec3 world_position;
out vec3 world_normal;
out vec2 uv;
out vec4 albedo;
flat out int instance;

void main()
{
    instance = first_instance + gl_InstanceID;
    world_position = instance_point(instance, INSTANCE_TO_WORLD, vertex_position);
    world_normal = instance_normal(instance, vertex_normal);
    uv = vertex_uv;
    albedo = vertex_albedo;
    gl_Position = view_projection * vec4(world_position, 1.0);
}
