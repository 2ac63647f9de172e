#include "bake/mesh/mesh.hpp"

#include <algorithm>
#include <cmath>

#include "bake/mesh/mesh_normals.hpp"
#include "host/core/errors.hpp"
#include "host/core/memory_budget.hpp"

namespace triview {

glm::vec4 Texture::sample(glm::vec2 uv) const {
  if (width <= 0 || height <= 0) return glm::vec4(1.0f);
  const float x = uv.x * width - 0.5f, y = uv.y * height - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  auto texel = [this](long i, long j) {
    i = ((i % width) + width) % width;
    j = ((j % height) + height) % height;
    return texels[std::size_t(j) * width + i];
  };
  const long i = long(fx), j = long(fy);
  return glm::mix(glm::mix(texel(i, j), texel(i + 1, j), ax),
                  glm::mix(texel(i, j + 1), texel(i + 1, j + 1), ax), ay);
}

glm::vec4 Mesh::albedo(std::size_t t, glm::vec3 b) const {
  const glm::uvec3 tri = triangles[t];
  const glm::vec4 color = b.x * colors[tri.x] + b.y * colors[tri.y] + b.z * colors[tri.z];
  const Material& material = materials[triangle_material[t]];
  glm::vec4 result = material.base_color * color;
  if (material.texture >= 0) {
    const glm::vec2 uv = b.x * uvs[tri.x] + b.y * uvs[tri.y] + b.z * uvs[tri.z];
    result *= textures[material.texture].sample(uv);
  }
  return result;
}

glm::vec3 Mesh::normal(std::size_t t, glm::vec3 b) const {
  const glm::uvec3 tri = triangles[t];
  const glm::vec3 n = b.x * normals[tri.x] + b.y * normals[tri.y] + b.z * normals[tri.z];
  const float length = glm::length(n);
  if (length > 1e-20f) return n / length;
  const glm::vec3 face = glm::cross(positions[tri.y] - positions[tri.x], positions[tri.z] - positions[tri.x]);
  const float face_length = glm::length(face);
  return face_length > 0 ? face / face_length : glm::vec3(0, 0, 1);
}

Bounds bounds_of(const Mesh& mesh) {
  Bounds bounds{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (const glm::uvec3& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      bounds.min = glm::min(bounds.min, mesh.positions[tri[k]]);
      bounds.max = glm::max(bounds.max, mesh.positions[tri[k]]);
    }
  return bounds;
}

void check_mesh_budget(const Mesh& mesh, std::uint64_t more_vertices, std::uint64_t more_triangles,
                       const std::string& file) {
  // Bytes a vertex and a triangle take in a Mesh.
  constexpr std::uint64_t kVertexBytes = sizeof(glm::vec3) * 2 + sizeof(glm::vec2) + sizeof(glm::vec4);
  constexpr std::uint64_t kTriangleBytes = sizeof(glm::uvec3) + sizeof(int);
  check_budget(std::uint64_t(mesh.positions.size()) + more_vertices, kVertexBytes,
               file + ": the mesh's vertices");
  check_budget(std::uint64_t(mesh.triangles.size()) + more_triangles, kTriangleBytes,
               file + ": the mesh's triangles");
  if (mesh.positions.size() + more_vertices > UINT32_MAX)
    throw InputError(file + ": more than 2^32 vertices");
}

void finish_and_validate(Mesh& mesh, std::vector<std::uint32_t>* copied_from) {
  const std::string& name = mesh.source;
  if (mesh.triangles.empty()) throw InputError(name + ": the mesh has no triangles");
  const std::size_t n = mesh.positions.size();
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const float c = mesh.positions[i][k];
      if (!std::isfinite(c))
        throw InputError(name + ": vertex " + std::to_string(i) +
                         " has a position that is not finite (NaN or Inf)");
      if (std::abs(c) > kMaxCoordinate)
        throw InputError(name + ": vertex " + std::to_string(i) + " has a coordinate of " +
                         std::to_string(c) +
                         ", beyond the 1e18 a mesh may use (squared distances would overflow)");
    }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] >= n)
        throw InputError(name + ": triangle " + std::to_string(t) + " uses vertex " +
                         std::to_string(mesh.triangles[t][k]) + " but there are " + std::to_string(n));

  // A mesh of degenerate triangles alone has no surface: nothing for a bake to see.
  const bool any_area = std::any_of(mesh.triangles.begin(), mesh.triangles.end(), [&](const glm::uvec3& t) {
    const glm::vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    return glm::cross(b - a, c - a) != glm::vec3(0.0f);
  });
  if (!any_area)
    throw InputError(name + ": every one of its " + std::to_string(mesh.triangles.size()) +
                     " triangles has zero area (no surface)");
  if (mesh.uvs.size() != n) mesh.uvs.assign(n, glm::vec2(0.0f));
  if (mesh.colors.size() != n) mesh.colors.assign(n, glm::vec4(1.0f));
  if (mesh.materials.empty()) mesh.materials.push_back(Material{});
  if (mesh.triangle_material.size() != mesh.triangles.size())
    mesh.triangle_material.assign(mesh.triangles.size(), 0);
  for (int& material : mesh.triangle_material)
    if (material < 0 || std::size_t(material) >= mesh.materials.size()) material = 0;
  for (Material& material : mesh.materials)
    if (material.texture >= int(mesh.textures.size())) material.texture = -1;

  fill_missing_normals(mesh, 60.0f, copied_from);
}

}  // namespace triview
