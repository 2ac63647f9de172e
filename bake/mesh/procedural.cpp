#include "bake/mesh/procedural.hpp"

#include <cmath>
#include <functional>
#include <glm/gtc/constants.hpp>

#include "bake/mesh/mesh_loader.hpp"
#include "host/core/errors.hpp"

namespace triview {
namespace {

constexpr float kPi = glm::pi<float>();

// Appends a (u, v) grid in [0, 1]^2 mapped through `surface`, as triangles that face along
// cross(dP/du, dP/dv): a surface faces out when that does.
void append_grid(Mesh& mesh, int nu, int nv, glm::vec4 color,
                 const std::function<glm::vec3(float, float)>& surface) {
  const auto base = std::uint32_t(mesh.positions.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const float u = float(i) / nu, v = float(j) / nv;
      mesh.positions.push_back(surface(u, v));
      // The surface's own normal, so vertices duplicated along a seam agree. Where the
      // parametrization degenerates (a pole) it is the limit from just inside; where it has no
      // derivative at all (a crease) it is left to finish_and_validate.
      constexpr float e = 1e-3f;
      glm::vec3 normal(0.0f);
      for (float at : {v, v < 0.5f ? v + 4 * e : v - 4 * e}) {
        normal = glm::cross(surface(u + e, at) - surface(u - e, at), surface(u, at + e) - surface(u, at - e));
        if (glm::length(normal) > 1e-9f) break;
      }
      mesh.normals.push_back(glm::length(normal) > 1e-9f ? glm::normalize(normal) : glm::vec3(0.0f));
      mesh.uvs.emplace_back(u, v);
      mesh.colors.push_back(color);
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = base + j * (nu + 1) + i, b = a + 1, c = a + nu + 1, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
}

void append_sphere(Mesh& mesh, glm::vec3 center, float radius, glm::vec4 color) {
  append_grid(mesh, 48, 24, color, [=](float u, float v) {
    const float phi = 2 * kPi * u, theta = kPi * v;
    return center + radius * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                                       std::sin(theta) * std::sin(phi));
  });
}

// A torus of major radius R and minor radius r around `axis` (0 x, 1 y, 2 z) through `center`.
void append_torus(Mesh& mesh, glm::vec3 center, float R, float r, int axis, glm::vec4 color) {
  append_grid(mesh, 64, 24, color, [=](float u, float v) {
    const float a = 2 * kPi * u, b = -2 * kPi * v;  // b runs so that the grid faces out
    const glm::vec3 p((R + r * std::cos(b)) * std::cos(a), r * std::sin(b),
                      (R + r * std::cos(b)) * std::sin(a));
    // p has its axis along y; a cyclic permutation (a rotation, so the winding survives) puts
    // it along `axis`.
    if (axis == 0) return center + glm::vec3(p.y, p.z, p.x);
    if (axis == 2) return center + glm::vec3(p.z, p.x, p.y);
    return center + p;
  });
}

// A closed cylinder from a to b.
void append_cylinder(Mesh& mesh, glm::vec3 a, glm::vec3 b, float radius_a, float radius_b, glm::vec4 color) {
  const glm::vec3 axis = glm::normalize(b - a);
  const glm::vec3 helper = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 e1 = glm::normalize(glm::cross(axis, helper)), e2 = glm::cross(axis, e1);
  // v in [0, 1]: bottom cap centre, bottom rim, top rim, top cap centre.
  append_grid(mesh, 16, 3, color, [=](float u, float v) {
    const float angle = 2 * kPi * u;
    const glm::vec3 ring = std::cos(angle) * e1 + std::sin(angle) * e2;
    const int step = int(std::lround(v * 3));
    if (step == 0) return a;
    if (step == 1) return a + radius_a * ring;
    if (step == 2) return b + radius_b * ring;
    return b;
  });
}

// An axis-aligned box, each face with its own vertices so its normals stay flat.
void append_box(Mesh& mesh, glm::vec3 lo, glm::vec3 hi, glm::vec4 color) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = std::uint32_t(mesh.positions.size());
      for (int corner = 0; corner < 4; ++corner) {
        glm::vec3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = corner & 1 ? hi[u] : lo[u];
        p[v] = corner & 2 ? hi[v] : lo[v];
        mesh.positions.push_back(p);
        glm::vec3 n(0.0f);
        n[axis] = side ? 1.0f : -1.0f;
        mesh.normals.push_back(n);
        mesh.uvs.emplace_back(corner & 1, corner >> 1);
        mesh.colors.push_back(color);
      }
      // Counter-clockwise seen from outside.
      if (side) {
        mesh.triangles.emplace_back(base, base + 1, base + 3);
        mesh.triangles.emplace_back(base, base + 3, base + 2);
      } else {
        mesh.triangles.emplace_back(base, base + 3, base + 1);
        mesh.triangles.emplace_back(base, base + 2, base + 3);
      }
    }
}

void append_branch(Mesh& mesh, glm::vec3 start, glm::vec3 direction, float length, float radius, int depth) {
  const glm::vec3 end = start + length * direction;
  const float t = float(depth) / 3;
  append_cylinder(mesh, start, end, radius, 0.7f * radius,
                  glm::vec4(0.45f - 0.2f * t, 0.3f + 0.4f * t, 0.15f, 1));
  if (depth == 0) {
    append_sphere(mesh, end, 2.2f * radius + 0.05f, glm::vec4(0.2f, 0.6f, 0.2f, 1));
    return;
  }
  const glm::vec3 side = std::abs(direction.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 e1 = glm::normalize(glm::cross(direction, side)), e2 = glm::cross(direction, e1);
  for (int k = 0; k < 3; ++k) {
    const float angle = 2 * kPi * k / 3 + 0.6f * depth;
    const glm::vec3 child = glm::normalize(direction + 0.9f * (std::cos(angle) * e1 + std::sin(angle) * e2));
    append_branch(mesh, end, child, 0.62f * length, 0.6f * radius, depth - 1);
  }
}

Mesh named(std::string name) {
  Mesh mesh;
  mesh.source = std::move(name);
  return mesh;
}

}  // namespace

const std::vector<std::string>& procedural_names() {
  static const std::vector<std::string> names = {
      "sphere", "torus", "interlocked_tori", "truncated_sphere", "thin_plate", "aircraft", "tree"};
  return names;
}

Mesh load_mesh_or_builtin(const std::string& source) {
  return is_builtin(source) ? procedural_mesh(source.substr(kBuiltinPrefix.size())) : load_mesh(source);
}

Mesh procedural_mesh(const std::string& name) {
  Mesh mesh = named(name);
  if (name == "sphere") {
    append_sphere(mesh, glm::vec3(0), 1.0f, glm::vec4(0.8f, 0.3f, 0.2f, 1));
  } else if (name == "torus") {
    append_torus(mesh, glm::vec3(0), 0.7f, 0.3f, 1, glm::vec4(0.2f, 0.5f, 0.8f, 1));
  } else if (name == "interlocked_tori") {
    // Each ring passes through the other's hole.
    append_torus(mesh, glm::vec3(-0.35f, 0, 0), 0.6f, 0.18f, 2, glm::vec4(0.9f, 0.6f, 0.1f, 1));
    append_torus(mesh, glm::vec3(0.35f, 0, 0), 0.6f, 0.18f, 1, glm::vec4(0.2f, 0.7f, 0.4f, 1));
  } else if (name == "truncated_sphere") {
    // A sphere cut by the plane y = 0.4 and capped: a flat face no view sees edge-on but one.
    constexpr float cut = 0.4f;
    const float theta_cut = std::acos(cut);
    append_grid(mesh, 48, 24, glm::vec4(0.7f, 0.7f, 0.75f, 1), [=](float u, float v) {
      const float phi = 2 * kPi * u, theta = theta_cut + (kPi - theta_cut) * v;
      return glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    });
    const float rim = std::sin(theta_cut);
    append_grid(mesh, 48, 1, glm::vec4(0.9f, 0.2f, 0.2f, 1), [=](float u, float v) {
      const float phi = -2 * kPi * u;
      return glm::vec3(rim * (1 - v) * std::cos(phi), cut, rim * (1 - v) * std::sin(phi));
    });
  } else if (name == "thin_plate") {
    // 2 wide and deep, 2/256 thick: one texel at the default resolution.
    append_box(mesh, glm::vec3(-1, -1.0f / 256, -1), glm::vec3(1, 1.0f / 256, 1),
               glm::vec4(0.6f, 0.6f, 0.2f, 1));
  } else if (name == "aircraft") {
    const glm::vec4 body(0.55f, 0.6f, 0.65f, 1), wing(0.4f, 0.45f, 0.5f, 1);
    append_grid(mesh, 32, 16, body, [](float u, float v) {  // fuselage along z
      const float phi = 2 * kPi * u, theta = kPi * v;
      return glm::vec3(0.12f * std::sin(theta) * std::cos(phi), 0.12f * std::sin(theta) * std::sin(phi),
                       -std::cos(theta));
    });
    append_box(mesh, glm::vec3(-0.95f, -0.008f, -0.1f), glm::vec3(0.95f, 0.008f, 0.25f), wing);  // wings
    append_box(mesh, glm::vec3(-0.35f, -0.006f, 0.75f), glm::vec3(0.35f, 0.006f, 0.92f), wing);  // tailplane
    append_box(mesh, glm::vec3(-0.006f, 0.05f, 0.7f), glm::vec3(0.006f, 0.45f, 0.95f), wing);    // fin
  } else if (name == "tree") {
    append_branch(mesh, glm::vec3(0, -1, 0), glm::vec3(0, 1, 0), 0.8f, 0.09f, 3);
  } else {
    std::string known;
    for (const std::string& n : procedural_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown built-in mesh '" + name + "' (known: " + known + ")");
  }
  finish_and_validate(mesh);
  return mesh;
}

}  // namespace triview
