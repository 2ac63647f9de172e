#include "host/demo.hpp"

#include <chrono>

#include "host/compute_renderer.hpp"
#include "host/errors.hpp"
#include "host/scene_assets.hpp"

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

DemoReport run_demo(ClContext& cl, int size, const std::filesystem::path& output) {
  if (size < 16 || size > 8192)
    throw InputError("--size " + std::to_string(size) + ": must be in [16, 8192]");
  const Scene scene = demo_scene(size);
  const auto start = std::chrono::steady_clock::now();
  const TraceAssets assets = load_scene_assets(cl, scene);
  DemoReport report;
  report.size = size;
  report.device = cl.info().name;
  report.bake_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ComputeRenderer renderer(cl, scene, assets);
  PassTimes times;
  write_framebuffer(output, renderer.render(&times));
  report.trace_ms = times.trace_ms;
  return report;
}

}  // namespace triview
