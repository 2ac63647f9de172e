/* Per-frame uniforms and the scene's instances, shared by the raster-path shaders. The
 * instance and placement records are TraceInstance and TracePlacement (trace_shared.h) read as
 * floats at the offsets the host defines (INSTANCE_*, PLACEMENT_*), so GLSL and OpenCL read one
 * layout, and move points between spaces as kernels/threeview/affine.h does. */
uniform mat4 view_projection;
uniform vec3 camera_position;
uniform vec3 camera_forward;
uniform vec3 camera_right;
uniform vec3 camera_up;
uniform float tan_half_fov_y;
uniform float aspect;
uniform float near_plane;
uniform float far_plane;
uniform int image_width;
uniform int image_height;
uniform int light_count;
uniform vec3 light_direction[TRIVIEW_MAX_LIGHTS];
uniform vec3 light_color[TRIVIEW_MAX_LIGHTS];
uniform vec3 ambient;
uniform int max_iterations;
uniform float min_step;
uniform int mode;

layout(std430, binding = 2) readonly buffer Instances { float instance_data[]; };
layout(std430, binding = 4) readonly buffer Placements { float placement_data[]; };

/* Where the instance's placement record starts in placement_data. */
int instance_placement(int instance)
{
    return floatBitsToInt(instance_data[instance * INSTANCE_STRIDE + INSTANCE_PLACEMENT]) * PLACEMENT_STRIDE;
}

int instance_impostor(int instance)
{
    return floatBitsToInt(placement_data[instance_placement(instance) + PLACEMENT_IMPOSTOR]);
}

vec3 instance_position(int instance)
{
    int b = instance * INSTANCE_STRIDE + INSTANCE_POSITION;
    return vec3(instance_data[b], instance_data[b + 1], instance_data[b + 2]);
}

/* The row-major 3x3 `field` of the instance's placement. */
mat3 instance_linear(int instance, int field)
{
    int b = instance_placement(instance) + field;
    return mat3(placement_data[b + 0], placement_data[b + 3], placement_data[b + 6], placement_data[b + 1],
                placement_data[b + 4], placement_data[b + 7], placement_data[b + 2], placement_data[b + 5],
                placement_data[b + 8]);
}

vec3 instance_to_world(int instance, vec3 p)
{
    return instance_linear(instance, PLACEMENT_TO_WORLD) * p + instance_position(instance);
}

vec3 instance_to_object(int instance, vec3 p)
{
    return instance_linear(instance, PLACEMENT_TO_OBJECT) * (p - instance_position(instance));
}

vec3 instance_to_object_vector(int instance, vec3 v) { return instance_linear(instance, PLACEMENT_TO_OBJECT) * v; }

vec3 instance_normal(int instance, vec3 n) { return instance_linear(instance, PLACEMENT_NORMAL) * n; }
