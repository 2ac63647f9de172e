#pragma once
// A bounding volume hierarchy over a mesh's triangles, for the rays the bake casts on the
// host: whether any triangle lies along a segment (ambient occlusion, bake/occlusion.hpp).
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "bake/mesh/mesh.hpp"

namespace triview {

class MeshBvh {
 public:
  explicit MeshBvh(const Mesh& mesh);
  // True when a triangle crosses origin + t dir for some t in (0, t_max]; either side counts.
  bool occluded(glm::vec3 origin, glm::vec3 dir, float t_max) const;

 private:
  // A leaf holds triangles [first, first + count); an inner node (count 0) has its first child
  // right after it and its second at `first`.
  struct Node {
    glm::vec3 lo, hi;
    std::uint32_t first = 0, count = 0;
  };
  std::uint32_t build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                      const std::vector<glm::vec3>& centroids, const Mesh& mesh);

  std::vector<Node> nodes_;
  std::vector<glm::vec3> corners_;  // three a triangle, in the leaves' order
};

}  // namespace triview
