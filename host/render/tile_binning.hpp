#pragma once
// Screen tiles and the 3-view instances whose screen rectangles touch them, each tile's list
// sorted nearest first so a pixel can stop early.
#include <array>
#include <cstdint>
#include <vector>

namespace triview {

struct ScreenRect {
  int x0, y0, x1, y1;  // inclusive pixel bounds, already clipped to the screen
  float depth;         // no point of the item is nearer the camera than this
  std::int32_t id;     // what the tile lists hold
};

struct TileBins {
  int tile = 16;  // pixels per tile side
  int tiles_x = 0, tiles_y = 0;
  std::vector<std::int32_t> offsets;  // tiles_x * tiles_y + 1: tile t's items are [offsets[t], offsets[t+1])
  std::vector<std::int32_t> items;
  std::vector<float> depths;  // per item entry, its rect's depth
  // Per item entry, its rect (x0, y0, x1, y1), so that a pixel outside it skips the item
  // without reading it.
  std::vector<std::array<std::int32_t, 4>> rects;
};

// Counting sort into tiles, then (depth, id) order within each: deterministic.
TileBins bin_rects(const std::vector<ScreenRect>& rects, int width, int height, int tile = 16);

}  // namespace triview
