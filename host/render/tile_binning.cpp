#include "host/render/tile_binning.hpp"

#include <algorithm>
#include <numeric>

namespace triview {

TileBins bin_rects(const std::vector<ScreenRect>& rects, int width, int height, int tile) {
  TileBins bins;
  bins.tile = tile;
  bins.tiles_x = (width + tile - 1) / tile;
  bins.tiles_y = (height + tile - 1) / tile;
  const std::size_t tiles = std::size_t(bins.tiles_x) * bins.tiles_y;
  std::vector<std::int32_t> count(tiles + 1, 0);
  auto each_tile = [&](const ScreenRect& r, auto&& visit) {
    for (int ty = r.y0 / tile; ty <= r.y1 / tile; ++ty)
      for (int tx = r.x0 / tile; tx <= r.x1 / tile; ++tx) visit(std::size_t(ty) * bins.tiles_x + tx);
  };
  for (const ScreenRect& r : rects) each_tile(r, [&](std::size_t t) { ++count[t + 1]; });
  std::partial_sum(count.begin(), count.end(), count.begin());
  bins.offsets = count;
  bins.items.resize(count.back());
  bins.depths.resize(count.back());
  bins.rects.resize(count.back());
  std::vector<std::int32_t> cursor(count.begin(), count.end() - 1);
  // Rects are visited in order, so each tile's entries come in a fixed order before sorting.
  std::vector<std::int32_t> rect_of(count.back());
  for (std::size_t k = 0; k < rects.size(); ++k)
    each_tile(rects[k], [&](std::size_t t) { rect_of[cursor[t]++] = std::int32_t(k); });
  for (std::size_t t = 0; t < tiles; ++t) {
    const auto first = rect_of.begin() + bins.offsets[t], last = rect_of.begin() + bins.offsets[t + 1];
    std::sort(first, last, [&](std::int32_t a, std::int32_t b) {
      return rects[a].depth != rects[b].depth ? rects[a].depth < rects[b].depth : rects[a].id < rects[b].id;
    });
  }
  for (std::size_t k = 0; k < rect_of.size(); ++k) {
    bins.items[k] = rects[rect_of[k]].id;
    const ScreenRect& r = rects[rect_of[k]];
    bins.depths[k] = r.depth;
    bins.rects[k] = {r.x0, r.y0, r.x1, r.y1};
  }
  return bins;
}

}  // namespace triview
