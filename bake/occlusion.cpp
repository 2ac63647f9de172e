#include "bake/occlusion.hpp"

#include <cmath>

namespace triview {

float open_share(const MeshBvh& bvh, glm::vec3 point, glm::vec3 normal, float reach, float offset,
                 float turn) {
  // Any frame about the normal: the turn and the Hammersley set are what vary.
  const glm::vec3 helper = std::abs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 tangent = glm::normalize(glm::cross(helper, normal));
  const glm::vec3 bitangent = glm::cross(normal, tangent);
  const glm::vec3 origin = point + offset * normal;
  int open = 0;
  for (int k = 0; k < kOcclusionRays; ++k) {
    // Hammersley: k / n and the base-2 radical inverse of k; cosine-weighted by the square root.
    const float u = (k + 0.5f) / kOcclusionRays;
    std::uint32_t bits = std::uint32_t(k);
    bits = (bits << 16) | (bits >> 16);
    bits = ((bits & 0x55555555u) << 1) | ((bits & 0xAAAAAAAAu) >> 1);
    bits = ((bits & 0x33333333u) << 2) | ((bits & 0xCCCCCCCCu) >> 2);
    bits = ((bits & 0x0F0F0F0Fu) << 4) | ((bits & 0xF0F0F0F0u) >> 4);
    bits = ((bits & 0x00FF00FFu) << 8) | ((bits & 0xFF00FF00u) >> 8);
    const float phi = 6.28318530718f * (float(bits) * 2.3283064365386963e-10f + turn);
    const float r = std::sqrt(u), up = std::sqrt(1.0f - u);
    const glm::vec3 dir = r * std::cos(phi) * tangent + r * std::sin(phi) * bitangent + up * normal;
    open += !bvh.occluded(origin, dir, reach);
  }
  return float(open) / kOcclusionRays;
}

}  // namespace triview
