#pragma once
// `triview bench kernels`: two kernel directories against each other on one crowd scene, in
// one process, frame by frame in turn (A B, then B A), so that both see the same phases of a
// machine whose speed drifts: per-pass medians, how often B was the faster, and whether the
// two render the same image.
#include <filesystem>
#include <ostream>
#include <string>

namespace triview::bench {

struct KernelAbOptions {
  std::filesystem::path scene;  // a scene file with a crowd
  std::filesystem::path a, b;   // kernel directories (as TRIVIEW_KERNEL_DIR)
  int frames = 60;              // timed frames each, after one warm-up
  std::string device;           // as --device
  std::filesystem::path csv;
};

int run_kernel_ab_bench(const KernelAbOptions& options, std::ostream& out);

}  // namespace triview::bench
