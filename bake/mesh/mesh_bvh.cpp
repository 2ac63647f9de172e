#include "bake/mesh/mesh_bvh.hpp"

#include <algorithm>
#include <numeric>

namespace triview {
namespace {

constexpr std::uint32_t kLeafTriangles = 4;

// Möller and Trumbore's test: the hit's t along dir, or a negative number for none.
float hit(glm::vec3 origin, glm::vec3 dir, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 e1 = b - a, e2 = c - a, p = glm::cross(dir, e2);
  const float det = glm::dot(e1, p);
  if (std::abs(det) < 1e-30f) return -1.0f;  // the ray runs along the triangle's plane
  const float inverse = 1.0f / det;
  const glm::vec3 s = origin - a;
  const float u = glm::dot(s, p) * inverse;
  if (u < 0.0f || u > 1.0f) return -1.0f;
  const glm::vec3 q = glm::cross(s, e1);
  const float v = glm::dot(dir, q) * inverse;
  if (v < 0.0f || u + v > 1.0f) return -1.0f;
  return glm::dot(e2, q) * inverse;
}

// Whether the ray meets the box within (0, t_max].
bool crosses(glm::vec3 origin, glm::vec3 inverse_dir, float t_max, glm::vec3 lo, glm::vec3 hi) {
  const glm::vec3 t0 = (lo - origin) * inverse_dir, t1 = (hi - origin) * inverse_dir;
  const glm::vec3 near = glm::min(t0, t1), far = glm::max(t0, t1);
  const float enter = std::max({near.x, near.y, near.z, 0.0f});
  const float leave = std::min({far.x, far.y, far.z, t_max});
  return enter <= leave;
}

}  // namespace

MeshBvh::MeshBvh(const Mesh& mesh) {
  const auto triangles = std::uint32_t(mesh.triangles.size());
  std::vector<glm::vec3> centroids(triangles);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    centroids[t] = (mesh.positions[tri.x] + mesh.positions[tri.y] + mesh.positions[tri.z]) / 3.0f;
  }
  std::vector<std::uint32_t> order(triangles);
  std::iota(order.begin(), order.end(), 0u);
  nodes_.reserve(2 * (triangles / kLeafTriangles + 1));
  corners_.reserve(3 * std::size_t(triangles));
  if (triangles > 0) build(order, 0, triangles, centroids, mesh);
}

std::uint32_t MeshBvh::build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                             const std::vector<glm::vec3>& centroids, const Mesh& mesh) {
  const auto index = std::uint32_t(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.lo = glm::vec3(INFINITY), node.hi = glm::vec3(-INFINITY);
  glm::vec3 centre_lo(INFINITY), centre_hi(-INFINITY);
  for (std::uint32_t k = begin; k < end; ++k) {
    const glm::uvec3 tri = mesh.triangles[order[k]];
    for (int c = 0; c < 3; ++c) {
      node.lo = glm::min(node.lo, mesh.positions[tri[c]]);
      node.hi = glm::max(node.hi, mesh.positions[tri[c]]);
    }
    centre_lo = glm::min(centre_lo, centroids[order[k]]);
    centre_hi = glm::max(centre_hi, centroids[order[k]]);
  }
  if (end - begin <= kLeafTriangles) {
    node.first = std::uint32_t(corners_.size() / 3);
    node.count = end - begin;
    for (std::uint32_t k = begin; k < end; ++k)
      for (int c = 0; c < 3; ++c) corners_.push_back(mesh.positions[mesh.triangles[order[k]][c]]);
  } else {
    // The median along the centroids' longest axis: balanced, so the depth stays near log2 n.
    const glm::vec3 extent = centre_hi - centre_lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return centroids[a][axis] < centroids[b][axis] ||
                              (centroids[a][axis] == centroids[b][axis] && a < b);
                     });
    build(order, begin, middle, centroids, mesh);
    node.first = build(order, middle, end, centroids, mesh);
    node.count = 0;
  }
  nodes_[index] = node;
  return index;
}

bool MeshBvh::occluded(glm::vec3 origin, glm::vec3 dir, float t_max) const {
  if (nodes_.empty()) return false;
  glm::vec3 d = dir;  // no zero component: 0 * infinity would make the box test NaN
  for (int k = 0; k < 3; ++k)
    if (d[k] == 0.0f) d[k] = 1e-30f;
  const glm::vec3 inverse_dir = 1.0f / d;
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const Node& node = nodes_[index];
    if (!crosses(origin, inverse_dir, t_max, node.lo, node.hi)) continue;
    if (node.count == 0) {
      stack[top++] = node.first;
      stack[top++] = index + 1;
      continue;
    }
    for (std::uint32_t t = node.first; t < node.first + node.count; ++t) {
      const float at = hit(origin, dir, corners_[3 * t], corners_[3 * t + 1], corners_[3 * t + 2]);
      if (at > 0.0f && at <= t_max) return true;
    }
  }
  return false;
}

}  // namespace triview
