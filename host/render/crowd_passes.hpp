#pragma once
// Passes 1-4 of the crowd paper on the device: character update, LOD map, detail selection
// and compaction into the impostor and geometry lists. One object per crowd, shared by the
// compute path and the raster path, which draw what it selects (so a crowd is on the device
// once however many paths show it). The state of frame f is always the initial state advanced
// f times, so frames are the same however a sequence is split.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "crowd/crowd_shared.h"
#include "host/cl/cl_context.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene.hpp"

namespace triview {

// One work-group size for every launch of a crowd pass, whatever its item count: a driver that
// specializes kernels per work-group size (PoCL does) then builds each pass once.
std::size_t crowd_group(const ClContext& cl);

struct CrowdCounts {
  // In each list; a crossfading character is in both (effects.crossfade).
  std::uint32_t impostors = 0, geometry = 0, fading = 0;
};

class CrowdPasses {
 public:
  // InputError naming crowd.count when the device cannot hold the crowd.
  CrowdPasses(ClContext& cl, const Scene& scene, CrowdAssets assets);

  // One update pass (after a reset to frame 0 when going back) to frame's state: O(count) work
  // whatever the distance, walkers included (crowd_walk.h).
  void advance_to(int frame);
  // LOD map (or `lod_map` when given, size lod_size^2), detail selection and compaction for
  // `camera`; returns the two totals, the only numbers read back. With `times`, appends the
  // three passes' times.
  CrowdCounts select(const Camera& camera, const std::vector<float>* lod_map = nullptr,
                     PassTimes* times = nullptr);
  CrowdCounts last_counts() const { return last_counts_; }
  // The last selection for --stats: characters, impostors, geometry and culled.
  std::string counts_line() const;
  int current_frame() const { return frame_; }

  // Everything per frame the kernels read, for `camera`.
  CrowdFrame frame_params(const Camera& camera) const;

  // This frame's buffers, for the passes that draw them.
  const cl::Buffer& characters_buffer() const { return state_[current_]; }
  // The state buffer this frame's update did not write: free until the next update.
  cl::Buffer& spare_buffer() { return state_[1 - current_]; }
  const cl::Buffer& list_buffer() const { return list_; }
  const cl::Buffer& tier_buffer() const { return tier_; }
  // Entries of the shared list: the crowd, twice over where characters may crossfade.
  std::size_t list_capacity() const { return list_capacity_; }

  // Read-backs, for the raster path and tests.
  std::vector<CrowdCharacter> characters();
  std::vector<float> lod_map();
  std::vector<std::uint8_t> tiers();
  std::vector<std::int32_t> list();  // the shared impostor / geometry list, capacity entries

  // fb.lod from fb's ids and the last selection's tiers: billboard or geometry (a
  // crossfading character's as the pattern picks each pixel).
  void fill_lod(Framebuffer& fb);

  // The characters of frame 0, placed from the crowd's seed.
  static std::vector<CrowdCharacter> initial_characters(const CrowdSpec& crowd);
  static CrowdUpdateParams update_params(const CrowdSpec& crowd, const BillboardAtlas& atlas);

  // Bytes of every per-character buffer, over the character count.
  double bytes_per_character() const;
  // What these passes skip for this crowd, one line each ("update: static crowd").
  const std::vector<std::string>& skipped() const { return skipped_; }
  // The LOD passes' build options.
  const std::string& variant() const { return variant_; }
  const Scene& scene() const { return scene_; }
  const CrowdSpec& crowd() const { return crowd_; }
  const CrowdAssets& assets() const { return assets_; }
  std::size_t count() const { return count_; }
  bool animated() const { return animated_; }

 private:
  ClContext& cl_;
  Scene scene_;
  CrowdSpec crowd_;
  CrowdAssets assets_;
  std::size_t count_ = 0, list_capacity_ = 0;
  float fade_band_ = 0;  // effects.crossfade, where the crowd has near geometry
  bool animated_ = false;
  std::string variant_;
  std::vector<std::string> skipped_;
  CrowdUpdateParams update_params_{};
  float center_y_ = 0, radius_ = 0;
  float reach_ = 0;  // radius_, widened to hold every scaled character's sphere
  int triangles_ = 0, vertices_ = 0;

  cl::Kernel update_, lod_, detail_, counts_kernel_, scan_, expand_;
  std::array<cl::Buffer, 2> state_;
  int current_ = 0;  // which state_ holds frame_
  int frame_ = 0;
  cl::Buffer tier_, list_, block_counts_, totals_, lod_map_;
  CrowdCounts last_counts_;
};

}  // namespace triview
