/* Level of detail and binning for the 3-view tracer, on the device: each instance's screen
 * rectangle, nearest depth and tier (culled, splat, billboard or 3-view, by its projected
 * size); then the screen tiles' bins, each tile's entries sorted
 * nearest first (depth, then instance), so that a pixel visits only the instances whose
 * rectangles hold it and stops at the first hit nearer than the next entry. The host reads
 * back two totals and nothing per instance. */
#include "common/tv_prelude_cl.h"
#include "threeview/affine.h"
#include "threeview/billboard_hit.h"
#include "threeview/trace_shared.h"
/* after trace_shared.h, which declares tv_uint */
#include "common/crossfade.h"

/* Instance i's rectangle (x0, y0, x1, y1; x0 > x1 when it draws nothing), the camera depth no
 * point of it is nearer than, and its tier. Counts the tiles' entries and each tier. */
__kernel void threeview_instance_bounds(const TraceLod lod, __global const TraceInstance* instances,
                                        __global const TracePlacement* placements,
                                        __global const TraceImpostor* impostors,
                                        __global const TraceBillboard* billboards,
                                        __global const float4* billboard_cells, __global ushort* views,
                                        __global short4* rects, __global float* depths, __global uchar* tiers,
                                        __global volatile uint* tile_counts,
                                        __global volatile uint* tier_counts) {
  const int i = get_global_id(0);
  if (i >= lod.count) return;
  const TraceInstance instance = instances[i];
  const TracePlacement placement = placements[instance.placement];
  const TraceImpostor imp = impostors[placement.impostor];
  const float3 eye = load3(lod.position), forward = load3(lod.forward), right = load3(lod.right),
               up = load3(lod.up);
  const float tx = lod.tan_half_fov_y * lod.aspect, ty = lod.tan_half_fov_y;
  const float3 box_lo = load3(imp.box_min), box_hi = load3(imp.box_max);
  const float3 center = instance_to_world(&placement, &instance, 0.5f * (box_lo + box_hi));
  /* The box's corners in world space: the bounding sphere's diameter in pixels at its centre's
   * depth picks the tier, and what is drawn of a 3-view or splat instance lies within them. */
  float3 corners[12];
  float radius = 0.0f;
  for (int k = 0; k < 8; ++k) {
    corners[k] = instance_to_world(
        &placement, &instance,
        (float3)(k & 1 ? box_hi.x : box_lo.x, k & 2 ? box_hi.y : box_lo.y, k & 4 ? box_hi.z : box_lo.z));
    radius = fmax(radius, length(corners[k] - center));
  }
  const float3 to_center = center - eye;
  const float zc = dot(to_center, forward);
  /* What the bounds measure: pixels, or the crowd paper's weight (above 1 behind the eye). */
  const float measure = lod.weight_metric ? (lod.far_plane - zc) / lod.far_plane
                        : zc > 0.0f       ? 2.0f * radius * lod.focal / zc
                                          : INFINITY;
  uchar tier = TRIVIEW_TIER_THREEVIEW;
  int share = 0; /* of TV_FADE_LEVELS, the billboard's, while crossfading */
  if (measure < lod.splat_below) {
    tier = TRIVIEW_TIER_SPLAT;
  } else if (imp.billboard >= 0) {
    /* Below the band the billboard, above it the 3-view, within it the billboard's share
     * falling from all to none across it; no band: the bound itself. */
    const float lo = lod.billboard_below * (1.0f - 0.5f * lod.fade_band),
                hi = lod.billboard_below * (1.0f + 0.5f * lod.fade_band);
    if (measure < lo) {
      tier = TRIVIEW_TIER_BILLBOARD;
    } else if (measure < hi) {
      share = (int)rint(TV_FADE_LEVELS * (hi - measure) / (hi - lo));
      tier = share <= 0                     ? TRIVIEW_TIER_THREEVIEW
             : share >= (int)TV_FADE_LEVELS ? TRIVIEW_TIER_BILLBOARD
                                            : TRIVIEW_TIER_CROSSFADE;
    }
  }
  /* A billboard is drawn within the opaque part of its quad facing the eye; a crossfading
   * instance within its box and that part. */
  int corner_count = 8;
  if (tier == TRIVIEW_TIER_BILLBOARD || tier == TRIVIEW_TIER_CROSSFADE) {
    __global const TraceBillboard* b = &billboards[imp.billboard];
    const int cell = tv_billboard_cell(b, &placement, &instance, eye);
    views[i] = (ushort)cell;
    const int first = tier == TRIVIEW_TIER_CROSSFADE ? 8 : 0; /* after the box's, or alone */
    int quad_corners;
    tv_billboard_quad(b, billboard_cells, &placement, &instance, cell, corners + first, &quad_corners);
    corner_count = first + quad_corners;
  }
  float nearest = INFINITY;
  float2 ndc_lo = (float2)(INFINITY), ndc_hi = (float2)(-INFINITY);
  int behind = 0;
  for (int k = 0; k < corner_count; ++k) {
    const float3 rel = corners[k] - eye;
    const float z = dot(rel, forward);
    nearest = fmin(nearest, z);
    if (z <= lod.near_plane) {
      behind = 1;
      continue;
    }
    const float2 ndc = (float2)(dot(rel, right) / (z * tx), dot(rel, up) / (z * ty));
    ndc_lo = fmin(ndc_lo, ndc);
    ndc_hi = fmax(ndc_hi, ndc);
  }
  int4 rect = (int4)(1, 0, 0, 0); /* nothing */
  const int w = lod.width, h = lod.height;
  if (nearest <= lod.far_plane) {
    rect = (int4)(0, 0, w - 1, h - 1);
    if (!behind) {
      /* Pixel x covers ndc [2x/W - 1, 2(x+1)/W - 1]; a pixel is traced if its centre may hit. */
      const float x0 = (ndc_lo.x + 1) * 0.5f * w - 0.5f, x1 = (ndc_hi.x + 1) * 0.5f * w - 0.5f;
      const float y0 = (1 - ndc_hi.y) * 0.5f * h - 0.5f, y1 = (1 - ndc_lo.y) * 0.5f * h - 0.5f;
      if (x1 < 0 || y1 < 0 || x0 > w - 1 || y0 > h - 1)
        rect = (int4)(1, 0, 0, 0);
      else
        rect = (int4)(max(0, (int)floor(x0)), max(0, (int)floor(y0)), min(w - 1, (int)ceil(x1)),
                      min(h - 1, (int)ceil(y1)));
    }
  }
  if (rect.x > rect.z) tier = TRIVIEW_TIER_CULLED;
  /* A splat is one pixel, where its centre projects, or nothing. */
  if (tier == TRIVIEW_TIER_SPLAT) {
    tier = TRIVIEW_TIER_CULLED;
    rect = (int4)(1, 0, 0, 0);
    const float px = (dot(to_center, right) / (zc * tx) + 1) * 0.5f * w,
                py = (1 - dot(to_center, up) / (zc * ty)) * 0.5f * h;
    if (lod.splats && zc > lod.near_plane && px >= 0 && py >= 0 && px < w && py < h) {
      tier = TRIVIEW_TIER_SPLAT;
      rect = (int4)((int)px, (int)py, (int)px, (int)py);
      nearest = zc;
    }
  }
  rects[i] = convert_short4(rect); /* frames are at most 16384 pixels a side */
  depths[i] = fmax(0.0f, nearest);
  tiers[i] = TRIVIEW_TIER_BYTE(tier, tier == TRIVIEW_TIER_CROSSFADE ? share : 0);
  atomic_inc(&tier_counts[tier]);
  if (tier == TRIVIEW_TIER_CULLED) return;
  for (int ty0 = rect.y / lod.tile_size; ty0 <= rect.w / lod.tile_size; ++ty0)
    for (int tx0 = rect.x / lod.tile_size; tx0 <= rect.z / lod.tile_size; ++tx0)
      atomic_inc(&tile_counts[ty0 * lod.tiles_x + tx0]);
}

/* Where each tile's entries start (offsets[tiles] is the total), and the fill's cursors
 * (tile_counts reset to 0): a few thousand tiles, one work-item. */
__kernel void threeview_bin_offsets(const int tiles, __global uint* tile_counts, __global uint* offsets) {
  if (get_global_id(0) != 0) return;
  uint entries = 0;
  for (int t = 0; t < tiles; ++t) {
    offsets[t] = entries;
    entries += tile_counts[t];
    tile_counts[t] = 0;
  }
  offsets[tiles] = entries;
}

/* Instance i into the bin of every tile its rectangle touches, in whatever order the atomics
 * run: the sort below gives each bin its one order. */
__kernel void threeview_bin_fill(const TraceLod lod, __global const short4* rects,
                                 __global const float* depths, __global const uchar* tiers,
                                 __global const uint* offsets, __global volatile uint* cursors,
                                 __global int* items, __global float* entry_depths,
                                 __global short4* entry_rects) {
  const int i = get_global_id(0);
  if (i >= lod.count) return;
  const int tier = TRIVIEW_TIER_OF(tiers[i]);
  if (tier == TRIVIEW_TIER_CULLED) return;
  const int4 rect = convert_int4(rects[i]);
  const float depth = depths[i];
  const int item = TRIVIEW_ITEM(i, tier);
  for (int ty0 = rect.y / lod.tile_size; ty0 <= rect.w / lod.tile_size; ++ty0)
    for (int tx0 = rect.x / lod.tile_size; tx0 <= rect.z / lod.tile_size; ++tx0) {
      const int tile = ty0 * lod.tiles_x + tx0;
      const uint at = offsets[tile] + atomic_inc(&cursors[tile]);
      items[at] = item;
      entry_depths[at] = depth;
      entry_rects[at] = convert_short4(rect);
    }
}

/* Entry a before entry b: nearer, or as near and the lower instance. */
inline int entry_before(const float da, const int ia, const float db, const int ib) {
  return da < db || (da == db && TRIVIEW_ITEM_INDEX(ia) < TRIVIEW_ITEM_INDEX(ib));
}

/* Each tile's entries sorted nearest first, by one work-item: a shell sort in place (Ciura's
 * gaps), as a bin may hold thousands where the instances crowd the horizon. */
__kernel void threeview_bin_sort(const int tiles, __global const uint* offsets, __global int* items,
                                 __global float* entry_depths, __global short4* entry_rects) {
  const int t = get_global_id(0);
  if (t >= tiles) return;
  const int first = offsets[t], n = offsets[t + 1] - first;
  const int gaps[8] = {701, 301, 132, 57, 23, 10, 4, 1};
  for (int g = 0; g < 8; ++g) {
    const int gap = gaps[g];
    for (int k = gap; k < n; ++k) {
      const int item = items[first + k];
      const float depth = entry_depths[first + k];
      const short4 rect = entry_rects[first + k];
      int j = k;
      while (j >= gap && entry_before(depth, item, entry_depths[first + j - gap], items[first + j - gap])) {
        items[first + j] = items[first + j - gap];
        entry_depths[first + j] = entry_depths[first + j - gap];
        entry_rects[first + j] = entry_rects[first + j - gap];
        j -= gap;
      }
      items[first + j] = item;
      entry_depths[first + j] = depth;
      entry_rects[first + j] = rect;
    }
  }
}
