#include "bench/crowd_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/gtc/constants.hpp>

#include "bench/bench_stats.hpp"
#include "host/crowd_renderer.hpp"
#include "host/errors.hpp"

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

RasterCrowdFrame raster_crowd_frame() { return {}; }

int run_crowd_bench(ClContext& cl, const CrowdBenchOptions& options, std::ostream& out) {
  if (options.frames < 1) throw InputError("--frames: must be at least 1");
  for (long long count : options.counts)
    if (count < 0) throw InputError("--counts: must not be negative, got " + std::to_string(count));
  const RasterCrowdFrame raster = raster_crowd_frame();
  CsvTable csv({"count", "path", "width", "height", "frames", "min_fps", "median_fps", "max_fps", "median_ms",
                "impostors", "geometry", "bytes_per_character"});
  char line[256];
  std::snprintf(line, sizeof line, "crowd bench on %s, %dx%d, %d frames along the path after a warm-up\n",
                cl.info().name.c_str(), options.width, options.height, options.frames);
  out << line;
  out << "      count  path      min fps  median fps   max fps  median ms  impostors  geometry  target\n";
  // One atlas for every N: it depends on the model only.
  const Scene first = crowd_bench_scene(options.counts.empty() ? 0 : options.counts.front(), options);
  const CrowdAssets assets = load_crowd_assets(*first.crowd, "bench-crowd");
  for (long long count : options.counts) {
    const Scene scene = crowd_bench_scene(count, options);
    CrowdRenderer renderer(cl, scene, assets);
    std::vector<double> ms;
    CrowdCounts counts;
    for (int k = 0; k <= options.frames; ++k) {
      renderer.set_camera(crowd_bench_camera(scene, k, options.frames));
      const auto start = std::chrono::steady_clock::now();
      renderer.render(k);
      const double elapsed =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      if (k > 0) ms.push_back(elapsed);  // frame 0 is the warm-up (kernel builds)
      if (k == options.frames / 2) counts = renderer.select();
    }
    std::ranges::sort(ms);
    const double median =
        ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
    const double target = target_fps(count);
    const std::string verdict =
        target == 0 ? "" : (1000 / median >= target ? "met (" : "missed (") + format_fps(target) + " fps)";
    std::snprintf(line, sizeof line, "%11lld  compute %9.2f %11.2f %9.2f %10.1f %10u %9u  %s\n", count,
                  1000 / ms.back(), 1000 / median, 1000 / ms.front(), median, counts.impostors,
                  counts.geometry, verdict.c_str());
    out << line;
    csv.add_row({std::to_string(count), "compute", std::to_string(options.width),
                 std::to_string(options.height), std::to_string(options.frames), format_fps(1000 / ms.back()),
                 format_fps(1000 / median), format_fps(1000 / ms.front()), format_ms(median),
                 std::to_string(counts.impostors), std::to_string(counts.geometry),
                 format_fps(renderer.bytes_per_character())});
    if (!raster) {
      std::snprintf(line, sizeof line, "%11lld  raster   (the GL raster path is not part of this build)\n",
                    count);
      out << line;
    }
  }
  if (!options.csv.empty()) csv.write(options.csv);
  return kExitOk;
}

}  // namespace triview::bench
