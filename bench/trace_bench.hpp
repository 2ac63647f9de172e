#pragma once
// `triview bench trace`: the compute-path tracer on real models, by impostor resolution and
// safe-step mode, with its iteration statistics, beside Embree casting the same camera's rays
// at the original mesh.
#include <filesystem>
#include <ostream>
#include <vector>

#include "bake/impostor.hpp"
#include "host/cl/cl_context.hpp"

namespace triview::bench {

struct TraceBenchOptions {
  std::vector<std::filesystem::path> meshes;  // empty: the shared bunny and F-16
  std::vector<int> resolutions = {128, 256, 512};
  float radius = BakeParameters{}.radius;                   // the 3-view bakes' cylinder radius, texels
  std::vector<int> linear_steps = {10, 50, 100, 250, 500};  // True Impostors rows
  int size = 512;                                           // frame width and height
  int repeats = 5;
  std::filesystem::path csv;
};

int run_trace_bench(ClContext& cl, const TraceBenchOptions& options, std::ostream& out);

}  // namespace triview::bench
