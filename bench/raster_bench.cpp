#include "bench/raster_bench.hpp"

#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>

#include "bake/bake.hpp"
#include "bake/mesh/procedural.hpp"
#include "bench/bench_stats.hpp"
#include "display/raster/raster_geometry.hpp"
#include "display/raster/raster_threeview.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview::bench {
namespace {

// `count` copies of the model on a square grid facing the camera, the whole grid framed.
Scene grid_scene(const Bounds& box, int count, int size) {
  Scene scene;
  const glm::vec3 centre = 0.5f * (box.min + box.max);
  const float radius = 0.5f * glm::length(box.extent());
  const int side = int(std::ceil(std::sqrt(double(count))));
  const float spacing = 2.1f * radius;
  scene.objects.resize(1);
  scene.objects[0].name = "model";
  for (int i = 0; i < count; ++i) {
    const glm::vec3 offset((float(i % side) - 0.5f * float(side - 1)) * spacing,
                           (float(i / side) - 0.5f * float(side - 1)) * spacing, 0);
    // Each copy turned a little, so the frame is not one view repeated.
    glm::mat4 m = glm::translate(glm::mat4(1), offset);
    m = glm::rotate(m, 0.37f * float(i), glm::vec3(0, 1, 0));
    scene.objects[0].instances.push_back(glm::translate(m, -centre));
  }
  const float half = 0.5f * float(side) * spacing;
  scene.camera.fov_y_deg = 40;
  const float distance = half / std::tan(glm::radians(20.0f)) + radius;
  scene.camera.position = glm::vec3(0.25f * half, 0.3f * half, distance);
  scene.camera.target = glm::vec3(0);
  scene.camera.width = scene.camera.height = size;
  scene.camera.near_plane = 1e-3f * distance;
  scene.camera.far_plane = 10 * distance;
  scene.lights.push_back(DirectionalLight{glm::normalize(glm::vec3(-1, -2, -1.5f)), glm::vec3(1)});
  scene.effects.outputs = Outputs{true, true, false, false, true};
  return scene;
}

}  // namespace

int run_raster_bench(ClContext& cl, const RasterBenchOptions& options, std::ostream& out) {
  const std::vector<std::filesystem::path> meshes =
      options.meshes.empty() ? shared_bench_models(out) : options.meshes;
  if (meshes.empty()) throw InputError("no meshes to draw: give one with --mesh");
  GlContext context(options.backend);
  out << "gl: " << context.backend() << ", " << context.description() << "\nopencl: " << cl.info().name
      << "\nframe " << options.size << "x" << options.size << ", impostors at res " << options.resolution
      << ", median of " << options.repeats
      << " frames after a warm-up (end to end: draw or trace, read back)\n";
  CsvTable csv({"case", "impl", "median_ms", "min_ms", "max_ms", "repeats", "ratio_vs_geometry",
                "silhouette_iou_vs_geometry"});
  char line[320];
  std::snprintf(line, sizeof line, "%-22s %9s %-16s %10s %10s %8s\n", "model", "instances", "path", "ms",
                "vs geom", "IoU");
  out << line;
  for (const std::filesystem::path& file : meshes) {
    const Mesh mesh = load_mesh_or_builtin(file.string());
    BakeParameters parameters;
    parameters.resolution = options.resolution;
    const Impostor impostor = bake_impostor(cl, mesh, parameters);
    const TraceAssets assets = pack_assets({impostor});
    for (int count : options.counts) {
      const Scene scene = grid_scene(impostor.box, count, options.size);
      Framebuffer geometry_frame, compute_frame, raster_frame;
      RasterGeometry geometry(scene, {mesh});
      const Timing geometry_time = time_runs(options.repeats, [&] { geometry_frame = geometry.render(0); });
      ComputeThreeView compute(cl, scene, assets);
      const Timing compute_time = time_runs(options.repeats, [&] { compute_frame = compute.render(0); });
      RasterThreeView raster(scene, assets);
      const Timing raster_time = time_runs(options.repeats, [&] { raster_frame = raster.render(0); });
      const struct {
        const char* impl;
        const Timing& timing;
        const Framebuffer& frame;
      } rows[] = {{"raster_geometry", geometry_time, geometry_frame},
                  {"compute_threeview", compute_time, compute_frame},
                  {"raster_threeview", raster_time, raster_frame}};
      const std::string name = file.filename().string();
      for (const auto& row : rows) {
        const double ratio = row.timing.median_ms / geometry_time.median_ms;
        const double iou = compare_frames(row.frame, geometry_frame).iou;
        std::snprintf(line, sizeof line, "%-22s %9d %-16s %10s %9.2fx %8.4f\n", name.c_str(), count, row.impl,
                      format_ms(row.timing.median_ms).c_str(), ratio, iou);
        out << line;
        csv.add_row({name + " x" + std::to_string(count), row.impl, format_ms(row.timing.median_ms),
                     format_ms(row.timing.min_ms), format_ms(row.timing.max_ms),
                     std::to_string(row.timing.repeats), std::to_string(ratio), std::to_string(iou)});
      }
    }
  }
  if (!options.csv.empty()) csv.write(options.csv);
  return kExitOk;
}

}  // namespace triview::bench
