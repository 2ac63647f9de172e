#include "host/cli/demo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "host/core/errors.hpp"
#include "host/render/compute_renderer.hpp"
#include "host/render/crowd_renderer.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene_assets.hpp"

namespace triview {

Scene demo_scene(int size) {
  Scene scene;
  scene.file = "builtin:demo";
  scene.camera.position = {0.3f, 1.5f, 6.6f};
  scene.camera.target = {0.0f, 0.0f, 0.0f};
  scene.camera.fov_y_deg = 40;
  scene.camera.width = size;
  scene.camera.height = size;
  scene.lights = {{glm::normalize(glm::vec3(-0.5f, -1.0f, -0.6f)), glm::vec3(0.9f)},
                  {glm::normalize(glm::vec3(0.8f, -0.2f, 0.3f)), glm::vec3(0.25f, 0.3f, 0.4f)}};
  scene.effects.shading = Shading::phong;
  scene.render.background = {0.08f, 0.09f, 0.12f, 1.0f};
  const std::pair<const char*, Transform> objects[] = {
      {"interlocked_tori", Transform{{-1.55f, 0.0f, 0.0f}, {20, 30, 0}, glm::vec3(0.7f)}},
      {"tree", Transform{{0.0f, 0.1f, -0.4f}, {0, 0, 0}, glm::vec3(1.0f)}},
      {"aircraft", Transform{{1.6f, 0.1f, 0.2f}, {25, -35, 10}, glm::vec3(0.8f)}}};
  for (const auto& [mesh, transform] : objects) {
    SceneObject object;
    object.name = mesh;
    object.mesh = std::string("builtin:") + mesh;
    object.bake.resolution = 192;
    object.instances.push_back(transform.matrix());
    scene.objects.push_back(object);
  }
  return scene;
}

Scene crowd_demo_scene(int width) {
  // Kept equal to scenes/crowd.json (a test renders both).
  Scene scene = parse_scene(R"({
    "camera": {"position": [0, 7, 46], "target": [0, 0.5, 0], "fov_y": 50, "width": 1280, "height": 720, "far": 300},
    "crowd": {"count": 16384, "area": {"min": [-64, -64], "max": [64, 40]}, "behavior": "walk", "seed": 1},
    "render": {"background": [0.55, 0.65, 0.8, 1]}
  })",
                            "builtin:crowd");
  if (width > 0) {
    scene.camera.width = width;
    scene.camera.height = std::max(1, int(std::lround(width * 9.0 / 16.0)));
  }
  return scene;
}

DemoReport run_demo(ClContext& cl, const std::string& which, int size, const std::filesystem::path& output) {
  if (size != 0 && (size < 16 || size > 8192))
    throw InputError("--size " + std::to_string(size) + ": must be in [16, 8192]");
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  };
  DemoReport report;
  report.device = cl.info().name;
  const auto start = Clock::now();
  Framebuffer frame;
  if (which == "crowd") {
    const Scene scene = crowd_demo_scene(size);
    CrowdRenderer renderer(cl, scene, load_crowd_assets(*scene.crowd, scene.file.string()));
    report.setup_ms = ms_since(start);
    const auto render_start = Clock::now();
    frame = renderer.render(0);
    report.render_ms = ms_since(render_start);
    report.what = "the built-in crowd: " + std::to_string(scene.crowd->count) + " walking figures";
  } else {
    const Scene scene = demo_scene(size == 0 ? 512 : size);
    const TraceAssets assets = load_scene_assets(cl, scene);
    report.setup_ms = ms_since(start);
    ComputeRenderer renderer(cl, scene, assets);
    PassTimes times;
    frame = renderer.render(&times);
    report.render_ms = times.trace_ms;
    report.what = "the built-in interlocked tori, tree and aircraft as 3-view impostors";
  }
  write_framebuffer(output, frame);
  report.width = frame.width;
  report.height = frame.height;
  return report;
}

}  // namespace triview
