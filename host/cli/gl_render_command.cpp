#include "host/cli/gl_render_command.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "display/gl/presenter.hpp"
#include "display/raster/raster_threeview.hpp"
#include "host/cli/raster_crowd_command.hpp"
#include "host/core/errors.hpp"
#include "host/core/framebuffer.hpp"
#include "host/core/image_io.hpp"
#include "host/render/compute_renderer.hpp"
#include "host/render/iteration_stats.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/scene_assets.hpp"

namespace triview {

int run_render_gl(ClContext& cl, const RenderCommand& command, const GlRenderOptions& options) {
  Scene scene = read_scene(command.scene);
  if (command.width) scene.camera.width = *command.width;
  if (command.height) scene.camera.height = *command.height;
  if (options.raster && scene.crowd) return run_crowd_render_raster(cl, scene, command, options);
  if (command.stats || !command.heat_map.empty()) {
    scene.effects.outputs.iterations = true;
    scene.effects.outputs.instance_id = true;
  }
  if (options.raster) require_threeview(scene);
  const TraceAssets assets = load_scene_assets(cl, scene);
  GlContext context(options.backend);

  std::vector<double> times;
  Framebuffer frame;
  std::string variant;
  if (options.raster) {
    RasterThreeView renderer(scene, assets);
    for (int f = 0; f <= (command.stats ? command.repeat : 0); ++f) {
      double ms = 0;
      frame = renderer.render(&ms);
      if (f > 0) times.push_back(ms);
    }
    variant = "raster 3-view";
  } else {
    ComputeRenderer renderer(cl, scene, assets);
    frame = renderer.render();
    variant = renderer.variant();
  }
  if (options.present) {
    Presenter presenter;
    frame = presenter.round_trip(frame);
  }
  write_framebuffer(command.output, frame);
  if (!command.heat_map.empty())
    write_rgb8(command.heat_map, frame.width, frame.height,
               iteration_heat_map(frame, scene.render.max_iterations));
  std::printf("wrote %s (%dx%d)%s%s\n", command.output.c_str(), frame.width, frame.height,
              options.present ? " through the GL display layer" : "",
              options.raster ? " on the raster path" : "");
  if (!command.stats) return kExitOk;
  std::ranges::sort(times);
  const IterationStats s = iteration_stats(frame);
  std::printf("gl        %s: %s\n", context.backend().c_str(), context.description().c_str());
  std::printf("variant   %s\n", variant.c_str());
  if (!times.empty()) {
    const std::size_t n = times.size();
    const double median = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
    std::printf("passes    draw %.3f ms (median of %d frames after a warm-up)\n", median, command.repeat);
  }
  std::printf("pixels    %zu traced, %zu hit\n", s.traced, s.hits);
  std::printf("iterations  average %.2f  min %d  max %d  90th percentile %d\n", s.average, s.min, s.max,
              s.p90);
  return kExitOk;
}

}  // namespace triview
