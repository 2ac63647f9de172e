#ifndef TRIVIEW_CROWD_OPTIONS_H
#define TRIVIEW_CROWD_OPTIONS_H
/* The build options of the crowd's raster passes (crowd_billboards.cl, crowd_bins.cl,
 * crowd_geometry.cl, crowd_tiles.cl, crowd_view_probe.cl) and their defaults, where a build
 * sets none (host/render/compute_crowd.cpp sets every one): DEPTH_PASS 0/1/2 (see
 * crowd_visibility.h), ANIMATED 0/1, TINT 0/1, SHADING 0/1/2, OUT_DEPTH, OUT_NORMAL,
 * OUT_INSTANCE 0/1, CROWD_SCALE 0/1 (per-character scale, crowd.scale, which crowd_lod.cl
 * reads too; 0: every character at the model's size, no scale worked out), CROSSFADE 0/1
 * (effects.crossfade: characters in the band about the geometry bound drawn as geometry or
 * impostor pixel by pixel; crowd_lod.cl reads it too). CROWD_TEXEL_BITS
 * is crowd_visibility.h's, CROWD_SMALL_BILLBOARD crowd_shared.h's. Included first, by those
 * passes and by the headers that read them. */

#ifndef DEPTH_PASS
#define DEPTH_PASS 0
#endif
#ifndef ANIMATED
#define ANIMATED 1
#endif
#ifndef TINT
#define TINT 1
#endif
#ifndef SHADING
#define SHADING 1
#endif
#ifndef OUT_DEPTH
#define OUT_DEPTH 0
#endif
#ifndef OUT_NORMAL
#define OUT_NORMAL 0
#endif
#ifndef OUT_INSTANCE
#define OUT_INSTANCE 0
#endif
#ifndef CROWD_SCALE
#define CROWD_SCALE 0
#endif
#ifndef CROSSFADE
#define CROSSFADE 0
#endif

#endif
