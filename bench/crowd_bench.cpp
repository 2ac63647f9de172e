#include "bench/crowd_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <glm/gtc/constants.hpp>
#include <memory>
#include <optional>
#include <vector>

#include "bench/bench_stats.hpp"
#include "display/gl/gl_context.hpp"
#include "display/raster/raster_crowd.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"
#include "host/core/median.hpp"
#include "host/render/compute_crowd.hpp"

namespace triview::bench {
namespace {

// Targets of the issue on a 2-core machine, compute path.
double target_fps(long long count) { return count >= 1000000 ? 10 : count <= 65536 ? 60 : 0; }

std::string format_fps(double fps) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", fps);
  return text;
}

}  // namespace

Scene crowd_bench_scene(long long count, const CrowdBenchOptions& options) {
  // The same density at every N (one character per 4 square units), so larger crowds fill a
  // larger field and the camera path scales with it.
  const float side = 2.0f * std::sqrt(float(std::max(1ll, count)));
  Scene scene;
  scene.file = "bench-crowd";
  scene.lights.push_back(DirectionalLight{glm::normalize(glm::vec3(-0.4f, -1.0f, -0.6f)), glm::vec3(1)});
  scene.render.background = glm::vec4(0.55f, 0.65f, 0.8f, 1);
  CrowdSpec crowd;
  crowd.count = count;
  crowd.area_min = glm::vec2(-side / 2);
  crowd.area_max = glm::vec2(side / 2);
  crowd.behavior = CrowdBehavior::spin;
  crowd.model = options.model;
  crowd.magnification = options.magnification;
  scene.crowd = crowd;
  scene.camera.width = options.width;
  scene.camera.height = options.height;
  scene.camera.fov_y_deg = 60;
  scene.camera.near_plane = 0.5f;
  scene.camera.far_plane = 1.2f * side;
  scene.camera = crowd_bench_camera(scene, 0, 1);
  return scene;
}

Camera crowd_bench_camera(const Scene& scene, int k, int n) {
  // A quarter orbit at the field's edge, from above the heads, looking across the centre.
  const float side = scene.crowd->area_max.x - scene.crowd->area_min.x;
  const float angle = glm::half_pi<float>() * float(k) / float(std::max(1, n));
  Camera camera = scene.camera;
  camera.position =
      glm::vec3(0.55f * side * std::sin(angle), 8 + 0.02f * side, 0.55f * side * std::cos(angle));
  camera.target = glm::vec3(0, 0, 0);
  return camera;
}

int run_crowd_bench(ClContext& cl, const CrowdBenchOptions& options, std::ostream& out) {
  if (options.frames < 1) throw InputError("--frames: must be at least 1");
  if (options.laps < 1) throw InputError("--laps: must be at least 1");
  for (long long count : options.counts)
    if (count < 0) throw InputError("--counts: must not be negative, got " + std::to_string(count));
  CsvTable csv({"count", "path", "width", "height", "frames", "laps", "min_fps", "median_fps", "max_fps",
                "median_ms", "impostors", "geometry", "bytes_per_character"});
  char line[256];
  std::snprintf(line, sizeof line,
                "crowd bench on %s, %dx%d, %d frames along the path after a warm-up, each the fastest of %d "
                "lap%s, lod magnification %g\n",
                cl.info().name.c_str(), options.width, options.height, options.frames, options.laps,
                options.laps == 1 ? "" : "s", options.magnification);
  out << line;
  out << "      count  path      min fps  median fps   max fps  median ms  impostors  geometry  target\n";
  // One atlas for every N: it depends on the model only.
  const Scene first = crowd_bench_scene(options.counts.empty() ? 0 : options.counts.front(), options);
  const CrowdAssets assets = load_crowd_assets(*first.crowd, "bench-crowd");
  // One GL context for every N, as a viewer would keep it.
  std::optional<GlContext> gl;
  std::string no_raster;
  try {
    gl.emplace();
  } catch (const RuntimeError& error) {
    no_raster = error.what();
  }
  for (long long count : options.counts) {
    const Scene scene = crowd_bench_scene(count, options);
    // Both paths draw what one set of passes 1-4 selects.
    auto passes = std::make_shared<CrowdPasses>(cl, scene, assets);
    ComputeCrowd renderer(cl, scene, passes);
    std::optional<RasterCrowd> raster;
    if (gl) raster.emplace(passes, scene);
    // The counts of the middle of the path, the same passes on both paths.
    const CrowdCounts counts = passes->select(crowd_bench_camera(scene, options.frames / 2, options.frames));
    const double bytes_per_character = passes->bytes_per_character();
    Framebuffer frame;  // one for the whole path, as a viewer or a batch would keep it
    // Each path renders camera position k (0 the warm-up, 1 to `frames` timed) at scene frame
    // `number`, and returns its milliseconds.
    using PathFrame = std::function<double(int k, int number)>;
    const PathFrame compute = [&](int k, int number) {
      renderer.set_camera(crowd_bench_camera(scene, k, options.frames));
      const Clock::time_point start = Clock::now();
      renderer.render(number, frame);
      return ms_since(start);
    };
    PathFrame raster_path;
    if (raster)
      raster_path = [&](int k, int number) {
        raster->set_camera(crowd_bench_camera(scene, k, options.frames));
        const Clock::time_point start = Clock::now();
        raster->render(number, frame);
        return ms_since(start);
      };
    // The warm-up (kernel and shader builds), then the laps, the paths in turn, so that a slow
    // phase of the machine (its speed moves by up to 2x, and only ever adds time) lands on few
    // of a position's laps. The scene's frame goes on one step a frame through the laps.
    std::vector<double> compute_ms(options.frames, INFINITY), raster_ms(options.frames, INFINITY);
    compute(0, 0);
    if (raster_path) raster_path(0, 0);
    auto run_lap = [&](const PathFrame& path, int lap, std::vector<double>& ms) {
      for (int k = 1; k <= options.frames; ++k)
        ms[k - 1] = std::min(ms[k - 1], path(k, lap * options.frames + k));
    };
    auto show = [&](const char* path, int lap) {
      if (options.progress)
        std::fprintf(stderr, "\r%11lld  %-7s lap %d of %d ", count, path, lap + 1, options.laps);
    };
    for (int lap = 0; lap < options.laps; ++lap) {
      show("compute", lap);
      run_lap(compute, lap, compute_ms);
      if (!raster_path) continue;
      show("raster", lap);
      run_lap(raster_path, lap, raster_ms);
    }
    if (options.progress) std::fprintf(stderr, "\r%40s\r", "");
    auto row = [&](const char* path, const std::vector<double>& ms) {
      const auto [fastest, slowest] = std::ranges::minmax(ms);
      const double median_ms = median(ms);
      const double target = std::string(path) == "compute" ? target_fps(count) : 0;
      const std::string verdict =
          target == 0 ? ""
                      : (1000 / median_ms >= target ? "met (" : "missed (") + format_fps(target) + " fps)";
      std::snprintf(line, sizeof line, "%11lld  %-7s %9.2f %11.2f %9.2f %10.1f %10u %9u  %s\n", count, path,
                    1000 / slowest, 1000 / median_ms, 1000 / fastest, median_ms, counts.impostors,
                    counts.geometry, verdict.c_str());
      out << line << std::flush;
      csv.add_row({std::to_string(count), path, std::to_string(options.width), std::to_string(options.height),
                   std::to_string(options.frames), std::to_string(options.laps), format_fps(1000 / slowest),
                   format_fps(1000 / median_ms), format_fps(1000 / fastest), format_ms(median_ms),
                   std::to_string(counts.impostors), std::to_string(counts.geometry),
                   format_fps(bytes_per_character)});
    };
    row("compute", compute_ms);
    if (raster_path)
      row("raster", raster_ms);
    else
      out << "           " << count << "  raster   (no GL context: " << no_raster << ")\n";
  }
  if (!options.csv.empty()) csv.write(options.csv);
  return kExitOk;
}

}  // namespace triview::bench
