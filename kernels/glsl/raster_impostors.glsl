/* The scene's impostors as the raster shaders read them: TraceImpostor records (trace_shared.h)
 * as floats, fields at the offsets the host defines (IMPOSTOR_*). */
layout(std430, binding = 3) readonly buffer Impostors { float impostor_data[]; };

vec3 impostor_vec3(int base) { return vec3(impostor_data[base], impostor_data[base + 1], impostor_data[base + 2]); }

ivec3 impostor_ivec3(int base)
{
    return ivec3(floatBitsToInt(impostor_data[base]), floatBitsToInt(impostor_data[base + 1]),
                 floatBitsToInt(impostor_data[base + 2]));
}
