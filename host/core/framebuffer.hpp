#pragma once
// What a render produces, on any path: colour and the outputs the scene asked for.
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <vector>

#include "host/core/outputs.hpp"

namespace triview {

struct Framebuffer {
  int width = 0;
  int height = 0;
  Outputs outputs;
  std::vector<glm::vec4> color;           // linear RGBA
  std::vector<float> depth;               // linear: distance along the camera axis; far on a miss
  std::vector<float> gl_depth;            // window depth in [0, 1]; 1 on a miss
  std::vector<glm::vec3> normal;          // world space, unit; 0 on a miss
  std::vector<std::int32_t> iterations;   // march samples over every instance traced
  std::vector<std::int32_t> instance_id;  // TRIVIEW_NO_INSTANCE (-1) on a miss
  std::vector<std::uint8_t> lod;          // the tier that drew the pixel (TRIVIEW_TIER_*); 0 on a miss
};

// PNG (or any 8-bit format): colour, alpha kept. EXR: float colour (R G B A) plus every
// output as named channels (Z, gl_depth, N.X N.Y N.Z, iterations, instance_id, lod).
void write_framebuffer(const std::filesystem::path& path, const Framebuffer& frame);

// Fills fb.lod (when fb.outputs.lod) from the instance ids: `tier_of(id, x, y)` for a hit at
// pixel (x, y), 0 for a miss.
template <class TierOf>
void fill_lod(Framebuffer& fb, TierOf tier_of) {
  if (!fb.outputs.lod) return fb.lod.clear();
  fb.lod.assign(std::size_t(fb.width) * fb.height, 0);
  if (fb.instance_id.size() != fb.lod.size()) return;  // no ids, no tiers to tell
  for (int y = 0, i = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x, ++i)
      if (fb.instance_id[i] >= 0) fb.lod[i] = std::uint8_t(tier_of(fb.instance_id[i], x, y));
}

// The paper's figure 12: hits white to red as iterations grow, misses blue to black.
std::vector<std::uint8_t> iteration_heat_map(const Framebuffer& frame, int max_iterations);

}  // namespace triview
