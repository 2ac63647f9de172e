/* Per-frame uniforms and the scene's instances, shared by the raster-path shaders. The
 * instance records are TraceInstance (trace_shared.h) read as floats at the offsets the host
 * defines (INSTANCE_*), so GLSL and OpenCL read one layout. */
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

int instance_int(int instance, int field) { return floatBitsToInt(instance_data[instance * INSTANCE_STRIDE + field]); }

/* Row-major 3x4 affine transforms and 3x3 linear maps, as in the OpenCL kernel. */
vec3 instance_point(int instance, int field, vec3 p)
{
    int b = instance * INSTANCE_STRIDE + field;
    return vec3(instance_data[b + 0] * p.x + instance_data[b + 1] * p.y + instance_data[b + 2] * p.z + instance_data[b + 3],
                instance_data[b + 4] * p.x + instance_data[b + 5] * p.y + instance_data[b + 6] * p.z + instance_data[b + 7],
                instance_data[b + 8] * p.x + instance_data[b + 9] * p.y + instance_data[b + 10] * p.z + instance_data[b + 11]);
}

vec3 instance_vector(int instance, int field, vec3 v)
{
    int b = instance * INSTANCE_STRIDE + field;
    return vec3(instance_data[b + 0] * v.x + instance_data[b + 1] * v.y + instance_data[b + 2] * v.z,
                instance_data[b + 4] * v.x + instance_data[b + 5] * v.y + instance_data[b + 6] * v.z,
                instance_data[b + 8] * v.x + instance_data[b + 9] * v.y + instance_data[b + 10] * v.z);
}

vec3 instance_normal(int instance, vec3 v)
{
    int b = instance * INSTANCE_STRIDE + INSTANCE_NORMAL;
    return vec3(instance_data[b + 0] * v.x + instance_data[b + 1] * v.y + instance_data[b + 2] * v.z,
                instance_data[b + 3] * v.x + instance_data[b + 4] * v.y + instance_data[b + 5] * v.z,
                instance_data[b + 6] * v.x + instance_data[b + 7] * v.y + instance_data[b + 8] * v.z);
}
