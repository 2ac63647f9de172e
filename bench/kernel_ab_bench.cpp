#include "bench/kernel_ab_bench.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

#include "bench/bench_stats.hpp"
#include "host/cl/cl_context.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"
#include "host/core/median.hpp"
#include "host/core/strprintf.hpp"
#include "host/render/compute_crowd.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene.hpp"

namespace triview::bench {
namespace {

// TRIVIEW_KERNEL_DIR set for as long as one side builds its kernels (they are read from it
// then), and put back as it was.
class KernelDirScope {
 public:
  explicit KernelDirScope(const std::filesystem::path& dir) {
    if (const char* value = std::getenv(kName)) previous_ = value;
    ::setenv(kName, dir.c_str(), 1);
  }
  ~KernelDirScope() {
    if (previous_)
      ::setenv(kName, previous_->c_str(), 1);
    else
      ::unsetenv(kName);
  }
  KernelDirScope(const KernelDirScope&) = delete;
  KernelDirScope& operator=(const KernelDirScope&) = delete;

 private:
  static constexpr const char* kName = "TRIVIEW_KERNEL_DIR";
  std::optional<std::string> previous_;
};

struct Side {
  std::unique_ptr<ClContext> cl;
  std::unique_ptr<ComputeCrowd> renderer;
  Framebuffer frame;
  std::vector<PassTimes> times;
  std::vector<double> frame_ms;
};

}  // namespace

int run_kernel_ab_bench(const KernelAbOptions& options, std::ostream& out) {
  if (options.frames < 1) throw InputError("--frames: must be at least 1");
  for (const auto& dir : {options.a, options.b})
    if (!std::filesystem::is_directory(dir))
      throw InputError(dir.string() + ": not a directory (a kernel directory, as TRIVIEW_KERNEL_DIR)");
  const Scene scene = read_scene(options.scene);
  if (!scene.crowd)
    throw InputError(options.scene.string() + ": has no crowd (bench kernels times the crowd's passes)");
  const CrowdAssets assets = load_crowd_assets(*scene.crowd, scene.file.string());
  std::array<Side, 2> sides;
  for (int s = 0; s < 2; ++s) {
    const KernelDirScope dir(s == 0 ? options.a : options.b);
    sides[s].cl = std::make_unique<ClContext>(options.device);
    sides[s].renderer = std::make_unique<ComputeCrowd>(*sides[s].cl, scene, assets);
  }
  out << "kernels A " << options.a.string() << " against B " << options.b.string() << " on "
      << options.scene.string() << " (" << sides[0].cl->info().name << "), " << options.frames
      << " frames each in turn after a warm-up\n";
  int b_faster = 0, differing_frames = 0, first_difference = -1;
  for (int k = 0; k <= options.frames; ++k) {
    for (int turn = 0; turn < 2; ++turn) {
      Side& side = sides[k % 2 == 0 ? turn : 1 - turn];  // A B, then B A
      PassTimes times;
      const Clock::time_point start = Clock::now();
      side.renderer->render(k, side.frame, &times);
      if (k > 0) side.times.push_back(times), side.frame_ms.push_back(ms_since(start));
    }
    if (k == 0) continue;
    b_faster += sides[1].frame_ms.back() < sides[0].frame_ms.back();
    if (sides[0].frame.color != sides[1].frame.color) {
      ++differing_frames;
      if (first_difference < 0) first_difference = k;
    }
  }
  CsvTable csv({"pass", "a_median_ms", "b_median_ms", "b_over_a"});
  out << "pass            A median ms  B median ms    B / A\n";
  std::array<PassTimes, 2> medians = {median_passes(sides[0].times), median_passes(sides[1].times)};
  for (int s = 0; s < 2; ++s) medians[s].push_back({"frame", median(sides[s].frame_ms), ""});
  for (std::size_t p = 0; p < medians[0].size(); ++p) {
    const std::string& name = medians[0][p].name;
    const std::array<double, 2> ms = {medians[0][p].ms, medians[1][p].ms};
    const double ratio = ms[0] > 0 ? ms[1] / ms[0] : 0;
    out << strprintf("%-14s %12.3f %12.3f %8.3f\n", name.c_str(), ms[0], ms[1], ratio);
    csv.add_row({name, format_ms(ms[0]), format_ms(ms[1]), format_ms(ratio)});
  }
  out << "B's frame the faster in " << b_faster << " of " << options.frames << " frames\n";
  if (differing_frames == 0)
    out << "images: the same colour in every frame\n";
  else
    out << "images: the colour differs in " << differing_frames << " of " << options.frames
        << " frames (first frame " << first_difference << ")\n";
  if (!options.csv.empty()) csv.write(options.csv);
  return kExitOk;
}

}  // namespace triview::bench
