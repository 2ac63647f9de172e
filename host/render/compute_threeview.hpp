#pragma once
// The compute path's objects: a scene's impostors (3-view or True Impostors) traced by
// kernels/threeview/threeview_trace.cl into a Framebuffer. Built once per scene (impostors
// uploaded, kernel variant compiled). Each frame picks every instance's tier and bins the
// instances into screen tiles on the device (kernels/threeview/threeview_bins.cl).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "host/cl/cl_context.hpp"
#include "host/render/object_lod.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview {

class ComputeThreeView final : public Renderer {
 public:
  // `assets.impostors[i]` draws scene.objects[i].
  // `extra_defines`: more build options of the trace kernel (`bench trace`'s TRACE_STOP and
  // TRACE_COUNT_BYTES variants); empty in a render.
  ComputeThreeView(ClContext& cl, const Scene& scene, const TraceAssets& assets,
                   const std::vector<std::pair<std::string, long long>>& extra_defines = {});

  std::string name() const override { return "compute 3-view"; }
  // The build options of the trace kernel: what it computes and writes.
  std::string variant() const override { return variant_; }
  void set_camera(const Camera& camera) override { scene_.camera = camera; }
  // Passes: bin (instance bounds, tile binning, their upload), trace, read.
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override;
  using Renderer::render;
  // The last frame's tier counts and bins.
  std::vector<std::string> summary() const override;

  // For tests: every instance's tier, screen rectangle and nearest depth for the current
  // camera, and the tiles' bins (tile() pixels square, row by row), as the device makes them.
  struct Tiers {
    std::vector<std::uint8_t> tier;  // TRIVIEW_TIER_BYTE
    std::vector<glm::ivec4> rect;    // x0, y0, x1, y1; x0 > x1 when nothing is drawn
    std::vector<float> depth;
  };
  Tiers tiers();
  struct Bins {
    std::vector<std::uint32_t> offsets;  // tile t's entries are [offsets[t], offsets[t + 1])
    std::vector<std::int32_t> items;     // TRIVIEW_ITEM(instance, tier)
    std::vector<float> depths;
  };
  Bins bins();
  int tile() const { return cl_.parameters().trace_tile; }  // pixels per tile side

 private:
  ClContext& cl_;
  Scene scene_;
  Outputs outputs_;
  std::string variant_;
  ObjectLod lod_;
  // Level of detail and the tile bins for `lod` on the device; reads back two totals.
  void bin(const TraceLod& lod);

  cl::Kernel trace_, bin_offsets_, bin_fill_, bin_sort_;
  cl::Buffer texels_, attributes_, billboard_texels_;
  cl::Buffer tile_counts_, tile_offsets_;  // per tile: the fill's cursor, where its entries start
  cl::Buffer entry_items_, entry_depths_, entry_rects_;
  std::size_t tile_count_ = 0;
  std::uint32_t entry_capacity_ = 0, entries_ = 0;
};

}  // namespace triview
