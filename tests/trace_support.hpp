#pragma once
// Shared by the renderer tests: a one-object scene, the exact camera ray of a pixel in double,
// and the checks every rendered frame must pass.
#include <glm/glm.hpp>
#include <utility>

#include "bake/mesh/mesh.hpp"
#include "host/core/framebuffer.hpp"
#include "host/scene/scene.hpp"

namespace triview::test {

// Looking from eye at target, one identity instance, every output on.
Scene one_object_scene(glm::vec3 eye, glm::vec3 target, int width = 64, int height = 64, float fov = 45);

struct OracleRay {
  glm::dvec3 origin, dir;  // object space, dir unit
};

// The ray's parameters [t0, t1] (t0 >= 0) inside the box; t0 > t1 when it misses.
std::pair<double, double> box_span(const Bounds& box, const OracleRay& ray);

// The ray through pixel (x, y)'s centre, in the object space of `to_object`.
OracleRay pixel_ray(const Scene& scene, int x, int y, const glm::dmat4& to_object);

// Object units along pixel (x, y)'s ray to the point at linear depth `depth`.
double object_distance(const Scene& scene, int x, int y, double depth, const glm::dmat4& to_object);

// Every colour, depth and normal the frame holds is finite.
void expect_finite(const Framebuffer& fb);

// Every output finite, GL depth in [0, 1], iterations within the technique's cap.
void expect_finite_within_cap(const Framebuffer& fb, const Scene& scene);

}  // namespace triview::test
