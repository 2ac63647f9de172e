/* The crowd on the raster path: the pass buffers of the compute path (the characters and the
 * compacted impostor / geometry list, CrowdCharacter and int as the OpenCL passes wrote them)
 * and the crowd's constants, with the view, frame and tint written once in crowd_view.h. */
#define CROWD_HASH_FN
#include "crowd/crowd_character.h"
#include "crowd/crowd_view.h"

uniform int crowd_slices;
uniform int crowd_stacks;
uniform int crowd_frames;
uniform int crowd_cell;
uniform int crowd_vertices;      /* per posed frame */
uniform int crowd_list_capacity; /* the geometry list fills the shared list from this end down */
uniform int crowd_seed;          /* bits of the crowd's unsigned seed */
uniform int crowd_ground;
uniform float crowd_center_y;
uniform float crowd_half_width;
uniform float crowd_elevation_min;
uniform float crowd_elevation_step;
uniform float crowd_scale_min; /* CROWD_SCALE: per-character scale lo + range u */
uniform float crowd_scale_range;
uniform vec3 crowd_ground_color;

/* CrowdCharacter: x, z, pose (12 bytes). */
layout(std430, binding = 3) readonly buffer CrowdCharacters { float character_data[]; };
layout(std430, binding = 4) readonly buffer CrowdList { int list_data[]; };

vec2 character_xz(int id) { return vec2(character_data[3 * id], character_data[3 * id + 1]); }
uint character_pose(int id) { return floatBitsToUint(character_data[3 * id + 2]); }

/* The character's size relative to the model, as the compute path works it out. */
float character_scale(int id)
{
#if CROWD_SCALE
    return crowd_scale_lanes(uint(crowd_seed), uint(id), crowd_scale_min, crowd_scale_range);
#else
    return 1.0f;
#endif
}

int character_frame(uint pose)
{
#if ANIMATED
    return crowd_frame_index(CROWD_PHASE(pose), crowd_frames);
#else
    return 0;
#endif
}
