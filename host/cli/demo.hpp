#pragma once
// `triview demo`: the built-in default jobs. `crowd` (the default): the project's own walking
// figures as a crowd of billboards and near geometry; `impostors`: the project's own meshes as
// 3-view impostors. Both on the compute path.
#include <filesystem>
#include <string>

#include "host/cl/cl_context.hpp"
#include "host/scene/scene.hpp"

namespace triview {

// The interlocked tori (figure 8a), the tree (8c) and the aircraft (6), side by side, lit.
Scene demo_scene(int size);

// 16,384 built-in walkers crossing between two regions, seen from behind one of them; the
// same scene as scenes/crowd.json. `width` 0 keeps its 1280x720, else the height follows 16:9.
Scene crowd_demo_scene(int width);

struct DemoReport {
  std::string what;  // for the summary line
  int width = 0, height = 0;
  double setup_ms = 0;   // baking (or reading from the cache) what the scene draws
  double render_ms = 0;  // the frame's kernels
  std::string device;
};

// `scene` is "crowd" or "impostors"; `size` 0 is the scene's own (crowd: the width).
DemoReport run_demo(ClContext& cl, const std::string& scene, int size, const std::filesystem::path& output);

}  // namespace triview
