#pragma once
// `triview bench raster`: the three ways to draw a model, side by side in one run: real
// geometry on the GL raster path, the compute path's 3-view trace and the raster path's
// 3-view trace; one model alone and 100 of them in one frame (the paper's figure 17 setting).
#include <filesystem>
#include <ostream>
#include <vector>

#include "display/gl/gl_context.hpp"
#include "host/cl/cl_context.hpp"

namespace triview::bench {

struct RasterBenchOptions {
  std::vector<std::filesystem::path> meshes;  // empty: the shared bunny and F-16
  std::vector<int> counts = {1, 100};         // instances per frame, on a square grid
  int resolution = 256;                       // impostor texels along the longest side
  int size = 800;                             // frame width and height
  int repeats = 5;
  std::filesystem::path csv;
  GlBackend backend = GlBackend::automatic;
};

int run_raster_bench(ClContext& cl, const RasterBenchOptions& options, std::ostream& out);

}  // namespace triview::bench
