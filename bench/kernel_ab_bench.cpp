#include "bench/kernel_ab_bench.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

#include "bench/bench_stats.hpp"
#include "host/cl/cl_context.hpp"
#include "host/core/errors.hpp"
#include "host/core/median.hpp"
#include "host/render/crowd_renderer.hpp"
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
  std::unique_ptr<CrowdRenderer> renderer;
  Framebuffer frame;
  std::vector<CrowdPassTimes> times;
};

// The passes as CrowdPassTimes keeps them, with their names.
using PassField = double CrowdPassTimes::*;
constexpr std::array<std::pair<const char*, PassField>, 9> kPasses = {{
    {"update", &CrowdPassTimes::update_ms},
    {"lod_map", &CrowdPassTimes::lod_ms},
    {"detail", &CrowdPassTimes::detail_ms},
    {"expansion", &CrowdPassTimes::expand_ms},
    {"billboards", &CrowdPassTimes::billboards_ms},
    {"geometry", &CrowdPassTimes::geometry_ms},
    {"tiles", &CrowdPassTimes::tiles_ms},
    {"read", &CrowdPassTimes::read_ms},
    {"frame", &CrowdPassTimes::total_ms},
}};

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
    sides[s].renderer = std::make_unique<CrowdRenderer>(*sides[s].cl, scene, assets);
  }
  out << "kernels A " << options.a.string() << " against B " << options.b.string() << " on "
      << options.scene.string() << " (" << sides[0].cl->info().name << "), " << options.frames
      << " frames each in turn after a warm-up\n";
  int b_faster = 0, differing_frames = 0, first_difference = -1;
  for (int k = 0; k <= options.frames; ++k) {
    for (int turn = 0; turn < 2; ++turn) {
      Side& side = sides[k % 2 == 0 ? turn : 1 - turn];  // A B, then B A
      CrowdPassTimes times;
      side.renderer->render_into(k, side.frame, &times);
      if (k > 0) side.times.push_back(times);
    }
    if (k == 0) continue;
    b_faster += sides[1].times.back().total_ms < sides[0].times.back().total_ms;
    if (sides[0].frame.color != sides[1].frame.color) {
      ++differing_frames;
      if (first_difference < 0) first_difference = k;
    }
  }
  CsvTable csv({"pass", "a_median_ms", "b_median_ms", "b_over_a"});
  out << "pass          A median ms  B median ms    B / A\n";
  for (const auto& [name, field] : kPasses) {
    std::array<double, 2> medians{};
    for (int s = 0; s < 2; ++s) {
      std::vector<double> ms;
      for (const CrowdPassTimes& t : sides[s].times) ms.push_back(t.*field);
      medians[s] = median(ms);
    }
    const double ratio = medians[0] > 0 ? medians[1] / medians[0] : 0;
    char line[128];
    std::snprintf(line, sizeof line, "%-12s %12.3f %12.3f %8.3f\n", name, medians[0], medians[1], ratio);
    out << line;
    csv.add_row({name, format_ms(medians[0]), format_ms(medians[1]), format_ms(ratio)});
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
