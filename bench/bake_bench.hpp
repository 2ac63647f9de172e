#pragma once
// `triview bench bake`: bake times of one mesh at several resolutions, split by stage.
#include <filesystem>
#include <ostream>
#include <vector>

#include "host/cl/cl_context.hpp"

namespace triview::bench {

struct BakeBenchOptions {
  std::filesystem::path mesh;  // empty: the shared Stanford bunny
  std::vector<int> resolutions = {128, 256, 512, 1024};
  int repeats = 5;
  std::filesystem::path csv;
};

int run_bake_bench(ClContext& cl, const BakeBenchOptions& options, std::ostream& out);

}  // namespace triview::bench
