#include "bake/mesh/mesh_normals.hpp"

#include <algorithm>
#include <cmath>

namespace triview {

void fill_missing_normals(Mesh& mesh, float crease_degrees, std::vector<std::uint32_t>* copied_from) {
  const std::size_t vertices = mesh.positions.size(), triangles = mesh.triangles.size();
  if (copied_from) copied_from->clear();
  mesh.normals.resize(vertices, glm::vec3(0.0f));
  std::vector<bool> missing(vertices);
  bool any = false;
  for (std::size_t v = 0; v < vertices; ++v) {
    const glm::vec3& n = mesh.normals[v];
    missing[v] = !(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && glm::length(n) > 0.0f);
    any = any || missing[v];
  }
  if (any) {
    // The cross product's length is twice the area: area-weighted by construction.
    std::vector<glm::vec3> face(triangles), unit(triangles, glm::vec3(0.0f));
    for (std::size_t t = 0; t < triangles; ++t) {
      const glm::uvec3 tri = mesh.triangles[t];
      face[t] = glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x],
                           mesh.positions[tri.z] - mesh.positions[tri.x]);
      if (glm::length(face[t]) > 0.0f) unit[t] = glm::normalize(face[t]);
    }
    // Corners (3 t + k) grouped by the position of their vertex, whatever copy it is.
    std::vector<std::uint32_t> corners(3 * triangles);
    for (std::uint32_t c = 0; c < corners.size(); ++c) corners[c] = c;
    auto position = [&](std::uint32_t c) -> const glm::vec3& {
      return mesh.positions[mesh.triangles[c / 3][c % 3]];
    };
    std::ranges::sort(corners, [&](std::uint32_t x, std::uint32_t y) {
      const glm::vec3 &p = position(x), &q = position(y);
      return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z != q.z ? p.z < q.z : x < y;
    });
    const float crease = std::cos(glm::radians(crease_degrees));
    std::vector<glm::vec3> corner_normal(corners.size(), glm::vec3(0.0f));
    for (std::size_t first = 0; first < corners.size();) {
      std::size_t last = first + 1;
      while (last < corners.size() && position(corners[last]) == position(corners[first])) ++last;
      for (std::size_t i = first; i < last; ++i) {
        const std::uint32_t c = corners[i], t = c / 3;
        if (!missing[mesh.triangles[t][c % 3]]) continue;
        glm::vec3 sum(0.0f);
        for (std::size_t j = first; j < last; ++j) {
          const std::uint32_t f = corners[j] / 3;
          // A sliver has no direction of its own: it takes the smooth sum of its neighbours.
          if (glm::length(unit[t]) == 0.0f || glm::dot(unit[f], unit[t]) >= crease) sum += face[f];
        }
        corner_normal[c] = sum;
      }
      first = last;
    }
    // Each missing vertex takes its first corner's normal; corners that disagree get copies.
    std::vector<std::vector<std::uint32_t>> copies(vertices);  // per original vertex, its versions
    for (std::uint32_t c = 0; c < corner_normal.size(); ++c) {
      const std::uint32_t v = mesh.triangles[c / 3][c % 3];
      if (!missing[v]) continue;
      const glm::vec3 n = corner_normal[c];
      std::uint32_t chosen = UINT32_MAX;
      for (std::uint32_t copy : copies[v])
        if (mesh.normals[copy] == n) chosen = copy;
      if (chosen == UINT32_MAX) {
        if (copies[v].empty()) {
          chosen = v;
        } else {
          chosen = std::uint32_t(mesh.positions.size());
          mesh.positions.push_back(mesh.positions[v]);
          mesh.uvs.push_back(mesh.uvs[v]);
          mesh.colors.push_back(mesh.colors[v]);
          mesh.normals.emplace_back();
          if (copied_from) copied_from->push_back(v);
        }
        mesh.normals[chosen] = n;
        copies[v].push_back(chosen);
      }
      mesh.triangles[c / 3][c % 3] = chosen;
    }
  }
  for (glm::vec3& normal : mesh.normals) {
    const float length = glm::length(normal);
    normal = length > 0 && std::isfinite(length) ? normal / length : glm::vec3(0, 0, 1);
  }
}

}  // namespace triview
