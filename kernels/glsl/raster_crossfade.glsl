/* The dithered crossfade on the raster path (scene effects.crossfade): a crossfading object
 * instance or character is in both of its tiers' draw lists, and each fragment is kept only
 * where common/crossfade.h gives its pixel this tier, as the compute path picks it. The far
 * tier is the billboard; the near one the 3-view or the geometry. */
#if CROSSFADE
#include "common/crossfade.h"
layout(std430, binding = 9) readonly buffer Tiers { uint tier_words[]; }; /* TRIVIEW_TIER_BYTE, 4 a word */
uniform int frame_index;

/* Whether `tier` draws this fragment's pixel of `instance`. */
bool crossfade_keeps(int instance, int tier)
{
    uint tier_byte = (tier_words[instance >> 2] >> (8 * (instance & 3))) & 255u;
    if (int(tier_byte & 7u) != TRIVIEW_TIER_CROSSFADE) return true;
    uint x = uint(gl_FragCoord.x), y = uint(image_height - 1 - int(gl_FragCoord.y));
    int far = tv_fade_far(x, y, uint(instance), uint(frame_index), tier_byte >> 3);
    return (far == 1) == (tier == TRIVIEW_TIER_BILLBOARD);
}
#endif
