// `triview render`: a scene on any path, one frame (with --stats, its passes timed) or a
// batch of frames (--frames, --shard) for job arrays.
#include <unistd.h>

#include <iostream>
#include <optional>

#include "display/renderers.hpp"
#include "host/cli/cli.hpp"
#include "host/cli/frame_stats.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/framebuffer.hpp"
#include "host/core/image_io.hpp"
#include "host/render/batch.hpp"
#include "host/scene/scene.hpp"
#include "host/study/error_budget.hpp"

namespace triview {
namespace {

struct RenderCommand {
  std::string scene;
  std::filesystem::path output;
  std::string path = "compute";
  bool present = false;
  int width = 0, height = 0;  // 0: the camera's
  int repeat = 1;             // frames timed for --stats, after one warm-up
  bool stats = false;
  std::filesystem::path heat_map;  // empty: none
  int frame = 0;                   // the scene time rendered (crowds move with it)
  std::string frames;              // batch: "A-B"; output is then a %04d pattern
  double error_budget = 0;         // FLIP mean; 0: the scene's render.error_budget
  std::filesystem::path study;     // the study table; empty: the scene's, or SCENE.study.csv
  bool batch = false;              // --frames given (an empty one is an error, not "no batch")
  std::string shard;               // batch: "i/n"
  bool overwrite = false;          // batch: render frames already on disk
};

std::optional<BatchOptions> batch_options(const RenderCommand& command) {
  if (!command.batch) {
    if (!command.shard.empty()) throw InputError("--shard: needs --frames");
    return std::nullopt;
  }
  BatchOptions batch;
  batch.range = parse_frame_range(command.frames);
  if (!command.shard.empty()) batch.shard = parse_shard(command.shard);
  batch.pattern = command.output.string();
  check_frame_pattern(batch.pattern);
  batch.overwrite = command.overwrite;
  batch.progress = ::isatty(STDERR_FILENO);
  return batch;
}

int run_render(CliContext& context, const RenderCommand& command, std::ostream& out) {
  // Flags first: a bad frame range or shard fails before the scene is read.
  const std::optional<BatchOptions> batch = batch_options(command);
  const RenderPath path = parse_render_path(command.path);
  check_image_output(command.output);
  if (!command.heat_map.empty()) check_image_output(command.heat_map);
  Scene scene = read_scene(command.scene);
  if (command.width) scene.camera.width = command.width;
  if (command.height) scene.camera.height = command.height;
  if (const double budget = command.error_budget ? command.error_budget : scene.render.error_budget;
      budget > 0) {
    const std::string what =
        command.error_budget ? "--error-budget" : command.scene + ": render.error_budget";
    std::filesystem::path table = !command.study.empty() ? command.study : scene.render.study;
    if (table.empty()) table = std::filesystem::path(command.scene).replace_extension(".study.csv");
    const BudgetChoice choice = choose_within_budget(read_study_csv(table), path, budget, what);
    const int width = scene.camera.width, height = scene.camera.height;
    scene = apply_setting(scene, choice.row.setting);
    scene.camera.width = width, scene.camera.height = height;
    out << "error budget: " << technique_name(choice.row.setting.technique) << ", "
        << choice.row.setting.label() << " (from " << table.string() << "): " << choice.why << "\n";
  }
  SceneRenderers renderers(context.cl(), scene,
                           {.backend = context.gl_backend(),
                            .gl_current = false,
                            .march_statistics = command.stats || !command.heat_map.empty()});
  if (!command.heat_map.empty() && !renderers.marches())
    throw InputError("--heat-map: " + command.scene +
                     " is a crowd scene, and only the 3-view march has iterations to map");
  const std::unique_ptr<Renderer> renderer = renderers.make(path, command.present);

  if (batch) {
    const BatchReport report = run_batch(*batch, [&](int frame) { return renderer->render(frame); });
    out << report.rendered << " frames rendered, " << report.skipped << " already there"
        << (report.interrupted ? ", stopped by a signal" : "") << "\n";
    return report.interrupted ? 128 + report.signal : kExitOk;
  }

  Framebuffer frame = renderer->render(command.frame);
  std::optional<TimedFrames> timed;
  if (command.stats) {
    Framebuffer scratch;
    timed = time_frames(*renderer, command.frame, command.repeat, scratch);
  }
  // Both files or neither: each is written under a temporary name, and renamed only once both
  // are, so a heat map that cannot be written leaves no image behind either.
  AtomicOutput image(command.output);
  std::optional<AtomicOutput> heat_map;
  write_framebuffer(image.temp_path(), frame);
  if (!command.heat_map.empty()) {
    heat_map.emplace(command.heat_map);
    write_rgb8(heat_map->temp_path(), frame.width, frame.height,
               iteration_heat_map(frame, scene.render.max_iterations));
  }
  image.commit();
  if (heat_map) heat_map->commit();
  out << "wrote " << command.output.string() << " (" << frame.width << "x" << frame.height << ") on the "
      << path_name(path) << " path" << (command.present ? " through the GL display layer" : "") << "\n";
  if (timed) print_stats(out, scene, *renderer, *timed, renderers.gl(), frame);
  return kExitOk;
}

}  // namespace

void add_render_command(CLI::App& app, CliContext& context) {
  CLI::App* render = app.add_subcommand("render", "Render a scene file on the compute or the raster path");
  auto command = std::make_shared<RenderCommand>();
  render->add_option("scene", command->scene, "Scene file (.json)")->required();
  render
      ->add_option("-o,--output", command->output,
                   "Image to write: .png (8-bit colour) or .exr (float, all outputs)")
      ->required();
  render->add_option("--path", command->path, "compute (OpenCL) or raster (OpenGL)")
      ->capture_default_str()
      ->check(CLI::IsMember({"compute", "raster"}));
  render->add_flag("--present", command->present,
                   "Route the frame through the GL display layer (texture, full-screen pass, read back)");
  render->add_option("--width", command->width, "Override the camera's width")->check(CLI::Range(1, 16384));
  render->add_option("--height", command->height, "Override the camera's height")
      ->check(CLI::Range(1, 16384));
  render->add_flag("--stats", command->stats, "Print pass times, the kernel variant and what the frame held");
  render->add_option("--repeat", command->repeat, "Frames timed for --stats, after one warm-up")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  render->add_option("--heat-map", command->heat_map,
                     "Also write the iteration heat map (the paper's figure 12)");
  render
      ->add_option("--error-budget", command->error_budget,
                   "Render with the fastest setting of the study table whose FLIP mean is at most this")
      ->check(CLI::PositiveNumber)
      ->check(CLI::Range(0.0, 1.0));
  render->add_option(
      "--study", command->study,
      "The `triview study` table --error-budget picks from (default: the scene's render.study, "
      "else SCENE.study.csv)");
  render->add_option("--frame", command->frame, "Scene time as a frame number (crowds move with it)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 30));
  CLI::Option* frames = render->add_option(
      "--frames", command->frames, "Batch: render frames A-B (or A) to -o, a name with a %04d-style number");
  render->add_option("--shard", command->shard,
                     "Batch: render part i of n (0-based) of the frames, for job arrays");
  render->add_flag("--overwrite", command->overwrite, "Batch: render frames that already exist");
  render->callback([&context, command, frames] {
    command->batch = frames->count() > 0;
    context.exit_code = run_render(context, *command, std::cout);
  });
}

}  // namespace triview
