#ifndef TRIVIEW_CROWD_TILING_H
#define TRIVIEW_CROWD_TILING_H
/* The screen tiles (CROWD_TILE, crowd_shared.h) that the billboard pass counts and marks, the
 * triangles mark, the bins fill and the tile pass walks: how many across the frame, a screen
 * rectangle's first tile, and which billboards are small enough to skip the bins. Included by
 * crowd_billboards.cl, crowd_bins.cl, crowd_geometry.cl and crowd_tiles.cl. */
#include "crowd/crowd_shared.h"

/* Screen tiles across the frame. */
inline int crowd_tiles_x(__constant CrowdFrame* f) { return (f->width + CROWD_TILE - 1) / CROWD_TILE; }
inline int crowd_tile_count(__constant CrowdFrame* f) {
  return crowd_tiles_x(f) * ((f->height + CROWD_TILE - 1) / CROWD_TILE);
}

/* The tile of a screen rectangle's first pixel (x0, y0), whose records hold its billboard's. */
inline int first_tile(int4 rect, int tiles_x) {
  return (rect.z / CROWD_TILE) * tiles_x + rect.x / CROWD_TILE;
}

/* Whether a billboard's screen rectangle (x0, x1, y0, y1; not empty) is small: see
 * CROWD_SMALL_BILLBOARD. */
inline int small_billboard(int4 rect) {
  return (rect.y - rect.x + 1) * (rect.w - rect.z + 1) <= CROWD_SMALL_BILLBOARD;
}

#endif
