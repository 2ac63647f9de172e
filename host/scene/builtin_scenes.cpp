#include "host/scene/builtin_scenes.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace triview
