#pragma once
// Level of detail for a scene's objects on the device (kernels/threeview/threeview_bins.cl,
// threeview_instance_bounds): each frame every instance's tier by its projected size, its
// screen rectangle and nearest depth, the atlas cell a billboard shows, and each screen
// tile's count of entries. Shared by the compute path, which bins and traces what it
// selects, and the raster path, which draws each tier with GL.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/cl/cl_context.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview {

class ObjectLod {
 public:
  // Uploads the instances, placements, impostors and billboard tables of `assets`, which
  // draw scene.objects in order.
  ObjectLod(ClContext& cl, const Scene& scene, const TraceAssets& assets);

  // What the selection reads for `camera` with screen tiles of `tile` pixels a side.
  TraceLod params(const Camera& camera, int tile) const;
  // Enqueues the selection; `tile_counts` holds a zeroed count per tile, and gains each
  // instance's entries. The tiers' totals are read back by read_tier_counts().
  void select(const TraceLod& lod, cl::Buffer& tile_counts);
  void read_tier_counts(bool blocking);
  const std::array<std::uint32_t, TRIVIEW_TIERS>& tier_counts() const { return tier_counts_host_; }

  // This frame's tier byte (TRIVIEW_TIER_BYTE) of every instance, read back, and its atlas
  // cell when `view` is given (the raster path's lists; the lod output needs the tiers only).
  void read_tiers(std::vector<std::uint8_t>& tier, std::vector<std::uint16_t>* view = nullptr);
  // The tier that draws pixel (x, y) of instance `id` in frame `frame`, of its tier byte: a
  // crossfading instance's 3-view or billboard there (kernels/common/crossfade.h).
  static int pixel_tier(std::uint8_t tier_byte, std::int32_t id, int x, int y, int frame);

  std::size_t instance_count() const { return instance_count_; }
  bool has_billboards() const { return has_billboards_; }
  // Per-instance bytes: what stays, and what each frame adds.
  static constexpr std::size_t kFrameBytes = 8 + 4 + 1;  // rectangle, depth, tier
  std::size_t bytes_per_instance() const {
    return sizeof(TraceInstance) + kFrameBytes + (has_billboards_ ? 2 : 0);
  }
  // The last frame's count of each tier, "memory ..." and, for each object with no billboard
  // tier while the scene asks for one, a line saying so.
  std::vector<std::string> summary() const;

  // Device buffers: per instance, and the tables they index.
  cl::Buffer instances, placements, impostors, billboards, billboard_cells;
  cl::Buffer rects, depths, tiers, views;

 private:
  ClContext& cl_;
  LevelOfDetail lod_;
  float fade_band_ = 0;  // effects.crossfade
  cl::Kernel bounds_;
  cl::Buffer tier_counts_;
  std::size_t instance_count_ = 0, placement_count_ = 0;
  bool has_billboards_ = false;
  std::array<std::uint32_t, TRIVIEW_TIERS> tier_counts_host_{};
  std::vector<std::string> without_billboard_;  // objects that have no billboard tier
};

}  // namespace triview
