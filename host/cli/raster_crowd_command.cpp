#include "host/cli/raster_crowd_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <ostream>
#include <vector>

#include "display/gl/gl_context.hpp"
#include "display/gl/presenter.hpp"
#include "display/raster/raster_crowd.hpp"
#include "host/cli/crowd_render_command.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/core/image_io.hpp"
#include "host/core/median.hpp"
#include "host/render/crowd_renderer.hpp"

namespace triview {
namespace {

std::string number(double value, const char* format) {
  if (std::isinf(value)) return "inf";
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace

int run_crowd_render_raster(ClContext& cl, const Scene& scene, const RenderCommand& command,
                            const GlRenderOptions& options) {
  const std::optional<BatchOptions> batch = batch_options(command);
  CrowdRenderer passes(cl, scene, load_crowd_assets(*scene.crowd, scene.file.string()));
  GlContext context(options.backend);
  RasterCrowd renderer(passes, scene);
  std::optional<Presenter> presenter;
  if (options.present) presenter.emplace();
  auto draw = [&](int frame, RasterCrowdTimes* times) {
    Framebuffer fb = renderer.render(frame, times);
    return presenter ? presenter->round_trip(fb) : fb;
  };
  if (batch) return finish_batch(run_batch(*batch, [&](int frame) { return draw(frame, nullptr); }));

  std::vector<RasterCrowdTimes> times;
  Framebuffer frame = draw(command.frame, nullptr);
  if (command.stats) {
    for (int f = 1; f <= command.repeat; ++f) {  // as the compute path times: the frames after it
      RasterCrowdTimes t;
      draw(command.frame + f, &t);
      times.push_back(t);
    }
    frame = draw(command.frame, nullptr);
  }
  write_framebuffer(command.output, frame);
  std::printf("wrote %s (%dx%d) on the raster path\n", command.output.c_str(), frame.width, frame.height);
  if (!command.stats) return kExitOk;
  auto pick = [&](double RasterCrowdTimes::*field) {
    std::vector<double> v;
    for (const RasterCrowdTimes& t : times) v.push_back(t.*field);
    return median(v);
  };
  const CrowdCounts counts = renderer.last_counts();
  const CrowdSpec& crowd = passes.crowd();
  std::printf("gl          %s: %s\n", context.backend().c_str(), context.description().c_str());
  std::printf("variant     GL passes 5-6 | OpenCL passes 1-4 from the build %s\n", passes.variant().c_str());
  std::printf("crowd       %lld characters, %u impostors, %u geometry (%d triangles each), %lld culled\n",
              crowd.count, counts.impostors, counts.geometry,
              int(passes.assets().poses.front().triangle_count()),
              crowd.count - counts.impostors - counts.geometry);
  std::printf("passes      median of %d frames after a warm-up, ms:\n", command.repeat);
  std::printf("  1-4 OpenCL    %8.3f  (update, LOD map, detail, expansion)\n",
              pick(&RasterCrowdTimes::passes_ms));
  std::printf("    share       %8.3f  (characters and list read back, given to GL)\n",
              pick(&RasterCrowdTimes::share_ms));
  std::printf("  5-6 GL draw   %8.3f  (ground, billboards, near geometry, read back)\n",
              pick(&RasterCrowdTimes::draw_ms));
  for (const std::string& s : passes.skipped()) std::printf("skipped     %s\n", s.c_str());
  return kExitOk;
}

int run_crowd_compare(ClContext& cl, const Scene& scene_in, const CompareCommand& command,
                      std::ostream& out) {
  Scene scene = scene_in;
  scene.effects.outputs.depth = scene.effects.outputs.normal = scene.effects.outputs.instance_id = true;
  const CrowdAssets assets = load_crowd_assets(*scene.crowd, command.scene.string());
  GlContext context(command.backend);
  CrowdRenderer compute_renderer(cl, scene, assets);
  CrowdRenderer passes(cl, scene, assets);
  RasterCrowd raster_renderer(passes, scene);

  // Frame 0, then `repeat` timed frames after it, then frame 0 again for the pictures.
  auto timed = [&](const std::function<Framebuffer(int)>& render) {
    std::vector<double> ms;
    for (int f = 1; f <= command.repeat; ++f) {
      const auto start = std::chrono::steady_clock::now();
      render(f);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    return median(ms);
  };
  compute_renderer.render(0);
  const double compute_ms = timed([&](int f) { return compute_renderer.render(f); });
  const Framebuffer compute = compute_renderer.render(0);
  raster_renderer.render(0);
  const double raster_ms = timed([&](int f) { return raster_renderer.render(f); });
  const Framebuffer raster = raster_renderer.render(0);
  const CrowdCounts counts = raster_renderer.last_counts();

  out << "scene     " << command.scene.string() << " (" << scene.camera.width << "x" << scene.camera.height
      << ", crowd of " << scene.crowd->count << ": " << counts.impostors << " impostors, " << counts.geometry
      << " near geometry, frame 0)\n";
  out << "gl        " << context.backend() << ": " << context.description() << "\n";
  out << "opencl    " << cl.info().name << "\n\n";
  out << "path              median ms (" << command.repeat << " frames after a warm-up)\n";
  out << "compute crowd     " << number(compute_ms, "%.2f") << "\n";
  out << "raster crowd      " << number(raster_ms, "%.2f") << "\n\n";
  out << "pair                        silhouette  IoU     depth RMSE  depth max   colour PSNR  colour max\n";
  const FrameComparison c = compare_frames(compute, raster);
  char line[256];
  std::snprintf(line, sizeof line, "%-26s  %8.3f%%  %.4f  %10.3g  %10.3g  %8s dB  %10.4f\n",
                "compute vs raster crowd", c.silhouette_mismatch_percent, c.iou, c.depth_rmse, c.depth_max,
                number(c.color_psnr, "%.2f").c_str(), c.color_max_abs);
  out << line;
  // Both paths draw the near tier as the same posed meshes and the rest as the same atlas:
  // there is no independent geometry picture of a crowd to hold them against.
  out << "geometry pairs              skipped: a crowd's near tier is geometry on both paths, the rest "
         "is impostors by design\n";

  std::filesystem::create_directories(command.output_dir);
  const std::filesystem::path dir = command.output_dir;
  write_framebuffer(dir / "compute.png", compute);
  write_framebuffer(dir / "raster.png", raster);
  write_rgb8(dir / "diff_compute_raster.png", compute.width, compute.height,
             difference_image(compute, raster));
  out << "\nwrote " << dir.string() << "/{compute,raster,diff_compute_raster}.png"
      << " (diff: colour difference x4 where both cover, red only the first, blue only the second)\n";
  return kExitOk;
}

}  // namespace triview
