#pragma once
// `triview bench crowd`: the crowd paper's figure 5. N spinning characters at 1280x1024
// along a fixed camera path, min / median / max fps per N (each frame's time the fastest of a
// few laps), on the compute path and on the raster path (the same passes 1-4 on OpenCL, passes
// 5-6 drawn by GL) side by side.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "host/cl/cl_context.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene.hpp"

namespace triview::bench {

struct CrowdBenchOptions {
  std::vector<long long> counts = {16384, 65536, 262144, 524288, 1048576};
  int width = 1280, height = 1024;
  int frames = 24;  // timed frames along the path, after one warm-up
  int laps = 3;     // times along the path; each frame's time is its fastest lap's
  std::string model = "builtin:walker";
  float magnification = CrowdSpec{}.magnification;  // 0: the paper's LOD threshold alone
  std::filesystem::path csv;
  bool progress = false;  // which lap of which N runs, on stderr (a terminal's)
};

// The scene and the camera of frame k of n for N characters, shared by both paths.
Scene crowd_bench_scene(long long count, const CrowdBenchOptions& options);
Camera crowd_bench_camera(const Scene& scene, int k, int n);

int run_crowd_bench(ClContext& cl, const CrowdBenchOptions& options, std::ostream& out);

}  // namespace triview::bench
