#include "host/cli/render_command.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "host/cli/crowd_render_command.hpp"
#include "host/core/errors.hpp"
#include "host/core/framebuffer.hpp"
#include "host/core/image_io.hpp"
#include "host/core/median.hpp"
#include "host/render/batch.hpp"
#include "host/render/compute_renderer.hpp"
#include "host/render/iteration_stats.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/scene_assets.hpp"

namespace triview {

int run_render(ClContext& cl, const RenderCommand& command) {
  // Flags first: a bad frame range or shard fails before the scene is read.
  (void)batch_options(command);
  Scene scene = read_scene(command.scene);
  if (command.width) scene.camera.width = *command.width;
  if (command.height) scene.camera.height = *command.height;
  const std::optional<BatchOptions> batch = batch_options(command);
  if (scene.crowd) {
    if (!command.heat_map.empty())
      throw InputError("--heat-map: " + command.scene.string() +
                       " is a crowd scene, and only the 3-view march has iterations to map");
    return run_crowd_render(cl, scene, command, batch);
  }
  if (command.stats || !command.heat_map.empty()) {
    // The march's statistics and the heat map are read from these two buffers.
    scene.effects.outputs.iterations = true;
    scene.effects.outputs.instance_id = true;
  }
  ComputeRenderer renderer(cl, scene, load_scene_assets(cl, scene));
  if (batch) return finish_batch(run_batch(*batch, [&](int) { return renderer.render(); }));

  std::vector<PassTimes> times;
  Framebuffer frame;
  for (int f = 0; f <= (command.stats ? command.repeat : 0); ++f) {
    PassTimes t;
    frame = renderer.render(&t);
    if (f > 0) times.push_back(t);  // frame 0 is the warm-up
  }
  write_framebuffer(command.output, frame);
  if (!command.heat_map.empty())
    write_rgb8(command.heat_map, frame.width, frame.height,
               iteration_heat_map(frame, scene.render.max_iterations));
  std::printf("wrote %s (%dx%d)\n", command.output.c_str(), frame.width, frame.height);
  if (!command.stats) return kExitOk;

  auto pick = [&](double PassTimes::*field) {
    std::vector<double> v;
    for (const PassTimes& t : times) v.push_back(t.*field);
    return median(v);
  };
  const IterationStats s = iteration_stats(frame);
  std::printf("variant   %s\n", renderer.variant().c_str());
  std::printf("passes    bin %.3f ms, trace %.3f ms, read %.3f ms (median of %d frames after a warm-up)\n",
              pick(&PassTimes::bin_ms), pick(&PassTimes::trace_ms), pick(&PassTimes::read_ms),
              command.repeat);
  std::printf("pixels    %zu traced, %zu hit\n", s.traced, s.hits);
  std::printf("iterations  average %.2f  min %d  max %d  90th percentile %d\n", s.average, s.min, s.max,
              s.p90);
  return kExitOk;
}

}  // namespace triview
