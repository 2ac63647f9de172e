#include "tests/trace_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace triview::test {
namespace {

glm::dvec3 world_direction(const Scene& scene, int x, int y) {
  const Camera& c = scene.camera;
  const glm::dvec3 forward = glm::normalize(glm::dvec3(c.target) - glm::dvec3(c.position));
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(c.up)));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tan_half = std::tan(glm::radians(double(c.fov_y_deg)) / 2),
               aspect = double(c.width) / c.height;
  const double u = (2.0 * (x + 0.5) / c.width - 1.0) * tan_half * aspect;
  const double v = (1.0 - 2.0 * (y + 0.5) / c.height) * tan_half;
  return glm::normalize(forward + u * right + v * up);
}

}  // namespace

Scene one_object_scene(glm::vec3 eye, glm::vec3 target, int width, int height, float fov) {
  Scene scene;
  scene.camera.position = eye;
  scene.camera.target = target;
  scene.camera.up =
      std::abs(glm::normalize(target - eye).y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  scene.camera.width = width;
  scene.camera.height = height;
  scene.camera.fov_y_deg = fov;
  scene.camera.near_plane = 1e-3f;
  scene.camera.far_plane = 1e6f;
  scene.lights.push_back(DirectionalLight{glm::normalize(glm::vec3(-1, -2, -1.5f)), glm::vec3(1)});
  scene.effects.outputs = Outputs{true, true, true, true, true};
  scene.objects.resize(1);
  scene.objects[0].name = "object";
  scene.objects[0].instances.push_back(glm::mat4(1.0f));
  return scene;
}

std::pair<double, double> box_span(const Bounds& box, const OracleRay& ray) {
  double t0 = 0, t1 = 1e30;
  for (int a = 0; a < 3; ++a) {
    if (ray.dir[a] == 0) {
      if (ray.origin[a] < box.min[a] || ray.origin[a] > box.max[a]) return {1, 0};
      continue;
    }
    double lo = (box.min[a] - ray.origin[a]) / ray.dir[a], hi = (box.max[a] - ray.origin[a]) / ray.dir[a];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo), t1 = std::min(t1, hi);
  }
  return {t0, t1};
}

OracleRay pixel_ray(const Scene& scene, int x, int y, const glm::dmat4& to_object) {
  const glm::dvec3 world_dir = world_direction(scene, x, y);
  OracleRay ray;
  ray.origin = glm::dvec3(to_object * glm::dvec4(glm::dvec3(scene.camera.position), 1.0));
  ray.dir = glm::normalize(glm::dvec3(to_object * glm::dvec4(world_dir, 0.0)));
  return ray;
}

double object_distance(const Scene& scene, int x, int y, double depth, const glm::dmat4& to_object) {
  const Camera& c = scene.camera;
  const glm::dvec3 forward = glm::normalize(glm::dvec3(c.target) - glm::dvec3(c.position));
  const glm::dvec3 world_dir = world_direction(scene, x, y);
  const double t_world = depth / glm::dot(world_dir, forward);
  return t_world * glm::length(glm::dvec3(to_object * glm::dvec4(world_dir, 0.0)));
}

void expect_finite(const Framebuffer& fb) {
  for (const glm::vec4& c : fb.color)
    ASSERT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && std::isfinite(c.a));
  for (float d : fb.depth) ASSERT_TRUE(std::isfinite(d));
  for (float d : fb.gl_depth) ASSERT_TRUE(std::isfinite(d));
  for (const glm::vec3& n : fb.normal)
    ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
}

void expect_finite_within_cap(const Framebuffer& fb, const Scene& scene) {
  const std::size_t n = std::size_t(fb.width) * fb.height;
  ASSERT_EQ(fb.color.size(), n);
  std::size_t instances = 0;
  for (const SceneObject& o : scene.objects) instances += o.instances.size();
  const std::size_t cap = scene.render.technique == Technique::true_impostor
                              ? std::size_t(scene.render.linear_steps + scene.render.binary_steps)
                              : std::size_t(scene.render.max_iterations);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(std::isfinite(fb.color[i][k])) << "colour of pixel " << i;
    ASSERT_TRUE(std::isfinite(fb.depth[i]) && std::isfinite(fb.gl_depth[i])) << "depth of pixel " << i;
    ASSERT_TRUE(fb.gl_depth[i] >= 0 && fb.gl_depth[i] <= 1) << "gl depth of pixel " << i;
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(fb.normal[i][k])) << "normal of pixel " << i;
    ASSERT_GE(fb.iterations[i], 0);
    ASSERT_LE(std::size_t(fb.iterations[i]), instances * cap);
  }
}

}  // namespace triview::test
