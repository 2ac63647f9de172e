#pragma once
// The crowd on the compute path: the six passes of the crowd paper as OpenCL kernels
// (kernels/crowd/crowd_*.cl), drawn into the same Framebuffer as the 3-view tracer. Built once per
// scene (characters placed, atlas and posed frames uploaded, kernel variants compiled); then
// render(frame) for any frame, in any order: the state of frame f is always the initial
// state advanced f times, so frames are the same however a sequence is split.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "crowd/crowd_shared.h"
#include "host/cl/cl_context.hpp"
#include "host/core/framebuffer.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene.hpp"

namespace triview {

struct CrowdPassTimes {
  double update_ms = 0, lod_ms = 0, detail_ms = 0, expand_ms = 0, billboards_ms = 0, geometry_ms = 0,
         tiles_ms = 0, read_ms = 0,
         total_ms = 0;  // the whole of render(), the passes and what lies between them
};

struct CrowdCounts {
  std::uint32_t impostors = 0, geometry = 0;
};

class CrowdRenderer {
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
  CrowdRenderer(ClContext& cl, const Scene& scene, CrowdAssets assets, Options options);
  CrowdRenderer(ClContext& cl, const Scene& scene, CrowdAssets assets)
      : CrowdRenderer(cl, scene, std::move(assets), Options{}) {}

  Framebuffer render(int frame, CrowdPassTimes* times = nullptr) {
    Framebuffer fb;
    render_into(frame, fb, times);
    return fb;
  }
  // The same into fb, reusing its storage: a sequence rendered into one Framebuffer
  // allocates (and the system zeroes) no new frame memory each frame.
  void render_into(int frame, Framebuffer& fb, CrowdPassTimes* times = nullptr);
  void set_camera(const Camera& camera) { scene_.camera = camera; }

  // The passes one at a time, for tests and the timed render.
  void advance_to(int frame);  // update passes (or a reset) until the state is frame's
  // LOD map (or `lod_map` when given, size lod_size^2), detail selection and compaction;
  // returns the two totals, the only numbers read back.
  CrowdCounts select(const std::vector<float>* lod_map = nullptr, CrowdPassTimes* times = nullptr);

  // Read-backs for tests.
  std::vector<CrowdCharacter> characters();
  std::vector<float> lod_map();
  std::vector<std::uint8_t> tiers();
  std::vector<std::int32_t> list();  // the shared impostor / geometry list, capacity entries
  std::vector<glm::ivec2> probe_views(const std::vector<glm::vec3>& model_directions);

  // The characters of frame 0, placed from the crowd's seed.
  static std::vector<CrowdCharacter> initial_characters(const CrowdSpec& crowd);
  static CrowdUpdateParams update_params(const CrowdSpec& crowd, const BillboardAtlas& atlas);
  CrowdFrame frame_params() const;

  // Bytes of every per-character buffer, over the character count.
  double bytes_per_character() const;
  // What this scene skips, one line each ("update: static crowd").
  const std::vector<std::string>& skipped() const { return skipped_; }
  const std::string& variant() const { return variant_; }
  bool uses_64bit_atomics() const { return atomics64_; }
  // How many batches the last frame's near geometry took: 1 when every near character's
  // projected vertices fit Options::screen_bytes at once (0 with none).
  std::uint32_t geometry_batches() const { return geometry_batches_; }
  // The last frame's entries in the tiles' bins (a billboard in each tile it covers), and
  // their bytes per character.
  std::uint32_t bin_entries() const { return bin_entries_; }
  std::uint32_t binned_billboards() const { return binned_count_; }
  // The bins' entries and the binned billboards' records, per character.
  double bin_bytes_per_character() const {
    return count_ ? (double(kBinEntryBytes) * bin_entries_ + double(sizeof(CrowdBinned)) * binned_count_) /
                        double(count_)
                  : 0;
  }
  const CrowdSpec& crowd() const { return crowd_; }
  const CrowdAssets& assets() const { return assets_; }
  int current_frame() const { return frame_; }

 private:
  ClContext& cl_;
  Scene scene_;
  CrowdSpec crowd_;
  CrowdAssets assets_;
  std::size_t count_ = 0;
  bool atomics64_ = false;
  std::string variant_;
  std::vector<std::string> skipped_;
  CrowdUpdateParams update_params_{};
  float center_y_ = 0, radius_ = 0;
  int triangles_ = 0, vertices_ = 0;

  cl::Kernel update_, lod_, detail_, counts_kernel_, scan_, expand_, probe_;
  cl::Kernel bin_offsets_, bin_fill_, tiles_;
  std::vector<cl::Kernel> billboards_, geometry_;  // one per depth pass
  std::array<cl::Buffer, 2> state_;
  int current_ = 0;  // which state_ holds frame_
  int frame_ = 0;
  cl::Buffer tier_, list_, block_counts_, totals_, lod_map_, stack_v_, atlas_, opaque_, cell_boxes_,
      positions_, normals_, colors_, triangles_buffer_;
  CrowdCounts last_counts_;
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
