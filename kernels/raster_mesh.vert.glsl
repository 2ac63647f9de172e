/* The raster path's real geometry: a mesh's triangles (non-indexed, pulled from a buffer of
 * MeshVertex records: position, normal, uv, albedo), instanced over the object's instances. */
#include "tv_prelude_glsl.h"
#include "raster_frame.glsl"

struct MeshVertex {
    float position[3];
    float normal[3];
    float uv[2];
    float albedo[4];
};
layout(std430, binding = 4) readonly buffer Vertices { MeshVertex vertices[]; };

uniform int first_instance; /* the object's first instance among the scene's */

out vec3 world_position;
out vec3 world_normal;
out vec2 uv;
out vec4 albedo;
flat out int instance;

void main()
{
    MeshVertex v = vertices[gl_VertexID];
    instance = first_instance + gl_InstanceID;
    world_position = instance_point(instance, INSTANCE_TO_WORLD, vec3(v.position[0], v.position[1], v.position[2]));
    world_normal = instance_normal(instance, vec3(v.normal[0], v.normal[1], v.normal[2]));
    uv = vec2(v.uv[0], v.uv[1]);
    albedo = vec4(v.albedo[0], v.albedo[1], v.albedo[2], v.albedo[3]);
    gl_Position = view_projection * vec4(world_position, 1.0);
}
