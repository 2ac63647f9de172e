#pragma once
// `triview bench edt`: the OpenCL distance transform against OpenCV's exact one.
#include <filesystem>
#include <ostream>
#include <vector>

#include "host/cl/cl_context.hpp"

namespace triview::bench {

struct EdtBenchOptions {
  std::vector<int> sizes = {256, 1024, 4096};
  int repeats = 7;
  std::filesystem::path csv;  // empty: no CSV
};

// Prints one row per case and implementation; returns the exit code (1 when the two
// transforms disagree).
int run_edt_bench(ClContext& cl, const EdtBenchOptions& options, std::ostream& out);

}  // namespace triview::bench
