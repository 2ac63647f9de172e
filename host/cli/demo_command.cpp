// `triview demo`: the built-in default jobs on the compute path. `crowd` (the default): the
// project's own walking figures as a crowd of billboards and near geometry; `impostors`: the
// project's own meshes as 3-view impostors.
#include <iostream>

#include "display/renderers.hpp"
#include "host/cli/cli.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"
#include "host/core/strprintf.hpp"
#include "host/scene/builtin_scenes.hpp"

namespace triview {
namespace {

int run_demo(CliContext& context, const std::string& which, int size, const std::filesystem::path& output,
             std::ostream& out) {
  if (size != 0 && (size < 16 || size > 8192))
    throw InputError("--size " + std::to_string(size) + ": must be in [16, 8192]");
  const bool crowd = which == "crowd";
  const Scene scene = crowd ? crowd_demo_scene(size) : demo_scene(size == 0 ? 512 : size);
  const Clock::time_point start = Clock::now();
  SceneRenderers renderers(context.cl(), scene);
  // Baking (or reading from the cache) what the scene draws, compiling, uploading.
  const std::unique_ptr<Renderer> renderer = renderers.make(RenderPath::compute);
  const double setup_ms = ms_since(start);
  const Clock::time_point render_start = Clock::now();
  const Framebuffer frame = renderer->render(0);
  const double render_ms = ms_since(render_start);
  write_framebuffer(output, frame);
  const std::string what =
      crowd ? "the built-in crowd: " + std::to_string(scene.crowd->count) + " walking figures"
            : std::string("the built-in interlocked tori, tree and aircraft as 3-view impostors");
  out << strprintf("wrote %s: %s, %dx%d; setup %.0f ms, frame %.1f ms on %s\n", output.c_str(), what.c_str(),
                   frame.width, frame.height, setup_ms, render_ms, context.cl().info().name.c_str());
  return kExitOk;
}

}  // namespace

void add_demo_command(CLI::App& app, CliContext& context) {
  CLI::App* demo = app.add_subcommand(
      "demo",
      "Render a built-in default scene to a picture: the crowd, or 3-view impostors of the project's meshes");
  auto output = std::make_shared<std::string>("triview-demo.png");
  auto scene = std::make_shared<std::string>("crowd");
  auto size = std::make_shared<int>(0);
  demo->add_option("--scene", *scene, "crowd (16,384 walking figures) or impostors")
      ->capture_default_str()
      ->check(CLI::IsMember({"crowd", "impostors"}));
  demo->add_option("-o,--output", *output, "Output image (png, exr, tif, jpg)")->capture_default_str();
  demo->add_option("--size", *size,
                   "Picture width in pixels, 16 to 8192 (default: crowd 1280x720, impostors 512x512)");
  demo->callback([&context, output, scene, size] {
    context.exit_code = run_demo(context, *scene, *size, *output, std::cout);
  });
}

}  // namespace triview
