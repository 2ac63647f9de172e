#pragma once
// `triview render`.
#include <filesystem>
#include <optional>
#include <string>

#include "host/cl/cl_context.hpp"

namespace triview {

struct RenderCommand {
  std::filesystem::path scene;
  std::filesystem::path output;
  std::optional<int> width, height;  // override the camera's
  int repeat = 1;                    // frames timed for --stats, after one warm-up
  bool stats = false;
  std::filesystem::path heat_map;  // empty: none
  int frame = 0;                   // the scene time rendered (crowds move with it)
  std::string frames;              // batch: "A-B"; output is then a %04d pattern
  std::string shard;               // batch: "i/n"
  bool overwrite = false;          // batch: render frames already on disk
};

int run_render(ClContext& cl, const RenderCommand& command);

}  // namespace triview
