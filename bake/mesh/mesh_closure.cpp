#include "bake/mesh/mesh_closure.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <utility>

namespace triview {

int closed_orientation(const Mesh& mesh) {
  // Welded vertices: one id per position to within 1e-5 of the mesh's size (seams duplicate
  // vertices for their uvs, and the two copies may differ by rounding). Should a weld split
  // two copies across a cell boundary, the mesh reads as open, and nothing is culled.
  const Bounds box = bounds_of(mesh);
  const double cell =
      std::max(1e-5 * double(std::max({box.extent().x, box.extent().y, box.extent().z})), 1e-30);
  std::map<std::array<long long, 3>, std::uint32_t> ids;
  std::vector<std::uint32_t> weld(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::dvec3 q = glm::round(glm::dvec3(mesh.positions[v] - box.min) / cell);
    const std::array<long long, 3> key{(long long)q.x, (long long)q.y, (long long)q.z};
    weld[v] = ids.emplace(key, std::uint32_t(ids.size())).first->second;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;  // edge a -> b: how many times
  double volume = 0;
  for (const glm::uvec3& t : mesh.triangles) {
    const std::uint32_t a = weld[t.x], b = weld[t.y], c = weld[t.z];
    if (a == b || b == c || c == a) continue;  // collapsed (a pole's fan): shows nothing
    for (const auto& edge : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) ++directed[edge];
    const glm::dvec3 p0 = mesh.positions[t.x], p1 = mesh.positions[t.y], p2 = mesh.positions[t.z];
    volume += glm::dot(p0, glm::cross(p1, p2));
  }
  if (directed.empty()) return 0;
  for (const auto& [edge, count] : directed) {
    if (count != 1) return 0;
    const auto back = directed.find({edge.second, edge.first});
    if (back == directed.end() || back->second != 1) return 0;
  }
  return volume > 0 ? 1 : volume < 0 ? -1 : 0;
}

}  // namespace triview
