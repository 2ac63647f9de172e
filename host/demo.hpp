#pragma once
// `triview demo`: the built-in default job, a scene of the project's own meshes as 3-view
// impostors, traced on the compute path. It grows into the default crowd as crowds land.
#include <filesystem>

#include "host/cl_context.hpp"
#include "host/scene.hpp"

namespace triview {

// The interlocked tori (figure 8a), the tree (8c) and the aircraft (6), side by side, lit.
Scene demo_scene(int size);

struct DemoReport {
  int size = 0;
  double bake_ms = 0;   // baking (or reading from the cache) the three impostors
  double trace_ms = 0;  // the trace kernel
  std::string device;
};

DemoReport run_demo(ClContext& cl, int size, const std::filesystem::path& output);

}  // namespace triview
