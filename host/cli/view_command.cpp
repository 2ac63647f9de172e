// `triview view`: a window on a scene (see display/viewer.hpp).
#include <iostream>

#include "display/viewer.hpp"
#include "host/cli/cli.hpp"
#include "host/core/errors.hpp"
#include "host/core/strprintf.hpp"

namespace triview {

void add_view_command(CLI::App& app, CliContext& context) {
  CLI::App* view = app.add_subcommand("view",
                                      "Open a window on a scene (or a playing crowd): orbit, switch compute "
                                      "/ raster / geometry (keys 1 2 3), timings");
  auto command = std::make_shared<ViewCommand>();
  auto no_hud = std::make_shared<bool>(false);
  view->add_option("scene", command->scene, "Scene file (.json)")->required();
  view->add_option("--path", command->path, "The first frame's path: compute, raster or geometry")
      ->capture_default_str()
      ->check(CLI::IsMember({"compute", "raster", "geometry"}));
  view->add_option("--frames", command->frames, "Close after this many frames (0: when the window closes)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  view->add_option("--orbit", command->orbit_deg, "Turn the camera this many degrees each frame")
      ->capture_default_str();
  view->add_option("--screenshot", command->screenshot,
                   "Write the last frame's window contents (with --frames)");
  view->add_flag("--no-hud", *no_hud, "No path and frame time in the top-left corner");
  view->callback([&context, command, no_hud] {
    command->hud = !*no_hud;
    if (!command->screenshot.empty() && command->frames == 0)
      throw InputError("--screenshot needs --frames N (the window's last frame is what it writes)");
    const ViewReport report = run_view(context.cl(), *command);
    if (!report.screenshot_path.empty())
      std::cout << strprintf("wrote %s (%s, %.1f ms)\n", command->screenshot.c_str(),
                             report.screenshot_path.c_str(), report.screenshot_ms);
    context.exit_code = kExitOk;
  });
}

}  // namespace triview
