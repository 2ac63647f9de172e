#pragma once
// The crowd on the compute path: passes 5 and 6 of the crowd paper (billboards and near
// geometry) and the screen tiles that shade them, as OpenCL kernels (kernels/crowd/), drawing
// what CrowdPasses selects into the same Framebuffer as the 3-view tracer.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "crowd/crowd_shared.h"
#include "host/cl/cl_context.hpp"
#include "host/render/crowd_passes.hpp"
#include "host/render/renderer.hpp"

namespace triview {

class ComputeCrowd final : public Renderer {
 public:
  struct Options {
    bool force_depth_fallback = false;  // the 32-bit two-pass depth test even with 64-bit atomics
    std::size_t screen_bytes = std::size_t(256) << 20;  // projected near vertices held at once
    // Billboards of at most this many pixels of screen rectangle go straight into the
    // visibility buffer, the others to the tiles' bins (0: every one binned).
    int small_billboard_pixels = CROWD_SMALL_BILLBOARD;
    // A small billboard's texel kept beside its id in the visibility buffer where both fit
    // (CROWD_TEXEL_BITS), so the tiles need not set the billboard up again (false: never).
    bool texel_keys = true;
  };
  // Draws what `passes` selects, sharing it with any other path.
  ComputeCrowd(ClContext& cl, const Scene& scene, std::shared_ptr<CrowdPasses> passes, Options options);
  ComputeCrowd(ClContext& cl, const Scene& scene, std::shared_ptr<CrowdPasses> passes)
      : ComputeCrowd(cl, scene, std::move(passes), Options{}) {}
  // With passes of its own.
  ComputeCrowd(ClContext& cl, const Scene& scene, CrowdAssets assets, Options options);
  ComputeCrowd(ClContext& cl, const Scene& scene, CrowdAssets assets)
      : ComputeCrowd(cl, scene, std::move(assets), Options{}) {}

  std::string name() const override { return "compute crowd"; }
  std::string variant() const override { return variant_; }
  void set_camera(const Camera& camera) override { scene_.camera = camera; }
  // Passes: 1 update, 2 LOD map, 3 detail, 4 expansion, 5 billboards, 6 geometry, tiles, read.
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override;
  using Renderer::render;
  std::vector<std::string> summary() const override;

  CrowdPasses& passes() { return *passes_; }
  const CrowdPasses& passes() const { return *passes_; }
  // Passes 2-4 for this renderer's camera, as render() runs them.
  CrowdCounts select(const std::vector<float>* lod_map = nullptr) {
    return passes_->select(scene_.camera, lod_map);
  }
  CrowdFrame frame_params() const { return passes_->frame_params(scene_.camera); }
  // The atlas view and stack the billboard passes pick for each direction (model space, from
  // the character toward the eye), for tests.
  std::vector<glm::ivec2> probe_views(const std::vector<glm::vec3>& model_directions);

  // What the passes and this renderer skip for this scene, one line each.
  std::vector<std::string> skipped() const;
  bool uses_64bit_atomics() const { return atomics64_; }
  // How many batches the last frame's near geometry took: 1 when every near character's
  // projected vertices fit Options::screen_bytes at once (0 with none).
  std::uint32_t geometry_batches() const { return geometry_batches_; }
  // The last frame's entries in the tiles' bins (a billboard in each tile it covers), and
  // their bytes per character.
  std::uint32_t bin_entries() const { return bin_entries_; }
  std::uint32_t binned_billboards() const { return binned_count_; }
  double bin_bytes_per_character() const;

 private:
  ClContext& cl_;
  Scene scene_;
  std::shared_ptr<CrowdPasses> passes_;
  bool atomics64_ = false;
  std::string variant_;
  std::vector<std::string> skipped_;
  int triangles_ = 0, vertices_ = 0;

  cl::Kernel probe_, bin_offsets_, bin_fill_, tiles_;
  std::vector<cl::Kernel> billboards_, geometry_;  // one per depth pass
  cl::Buffer stack_v_, atlas_, opaque_, cell_boxes_, positions_, normals_, colors_, triangles_buffer_;
  std::size_t screen_bytes_;
  std::uint32_t geometry_batches_ = 0;  // of the last frame
  std::size_t frame_pixels_ = 0;
  cl::Buffer visibility_, color_, depth_, normal_, instance_;
  bool visibility_cleared_ = false;  // every pixel of visibility_ holds no hit
  cl::Kernel geometry_vertices_;
  cl::Buffer screen_vertices_;               // projected vertices of the near characters (or of one batch)
  std::uint32_t screen_capacity_ = 0;        // characters screen_vertices_ holds
  cl::Buffer uvs_, texture_table_, texels_;  // the geometry's textures
  std::size_t tile_count_ = 0;               // screen tiles of the frame size
  // Per tile: its bin's entries and the binned billboards whose first tile it is, and where
  // each starts (see crowd_bin_offsets).
  cl::Buffer tile_counts_, tile_offsets_;
  cl::Buffer tile_marks_;  // per tile: whether the visibility buffer holds fragments in it
  cl::Buffer bins_;        // the records in binned_ of each tile, tile after tile
  cl::Buffer bin_rects_;   // beside each entry, its billboard's screen rectangle (two words)
  cl::Buffer binned_;      // CrowdBinned: each binned billboard set up once
  static constexpr int kBinEntryBytes = 12;  // bins_ and bin_rects_: a record's place and its rectangle
  std::uint32_t bin_capacity_ = 0, bin_entries_ = 0, binned_capacity_ = 0, binned_count_ = 0;
};

}  // namespace triview
