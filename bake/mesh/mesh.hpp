#pragma once
// A triangle mesh in object space: what every loader produces and every bake consumes.
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace triview {

// The largest coordinate magnitude a mesh may have: the bake and the tracers square
// coordinates and their differences, which stay finite in float below about 1.8e19.
inline constexpr float kMaxCoordinate = 1e18f;

// An RGBA image in [0, 1], row-major, top row first; sampled with wrapping texture coordinates.
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> texels;
  glm::vec4 sample(glm::vec2 uv) const;  // bilinear, repeat
};

struct Material {
  glm::vec4 base_color{1.0f};  // multiplied with the texture, if any
  int texture = -1;            // index into Mesh::textures
};

struct Mesh {
  std::string source;  // file name or procedural name, for messages and metadata
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // per vertex, unit length
  std::vector<glm::vec2> uvs;      // per vertex; (0, 0) where the source has none
  std::vector<glm::vec4> colors;   // per vertex; 1 where the source has none
  std::vector<glm::uvec3> triangles;
  std::vector<int> triangle_material;  // per triangle, index into materials
  std::vector<Material> materials;
  std::vector<Texture> textures;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  // Albedo (material x texture x vertex colour) at barycentric `b` of triangle `t`.
  glm::vec4 albedo(std::size_t t, glm::vec3 b) const;
  // Interpolated, normalized vertex normal at barycentric `b` of triangle `t`.
  glm::vec3 normal(std::size_t t, glm::vec3 b) const;
};

struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  glm::vec3 extent() const { return max - min; }
};

Bounds bounds_of(const Mesh& mesh);

// Refuses a mesh about to grow past the memory budget, before it grows: InputError naming
// `file` when `mesh` with `more_vertices` and `more_triangles` added would not fit it, or
// would pass 2^32 vertices. A small file can name many (glTF nodes share meshes, PLY faces
// are polygons), so loaders ask before they allocate.
void check_mesh_budget(const Mesh& mesh, std::uint64_t more_vertices, std::uint64_t more_triangles,
                       const std::string& file);

// Fills in what a source may omit: uvs, colours, materials, and area-weighted vertex normals
// when there are none. Then checks the mesh: at least one triangle, indices in range, finite
// positions no larger than kMaxCoordinate. Throws InputError naming `mesh.source`. Computed
// normals may split vertices at creases: the copies are appended, and `copied_from`, when
// given, receives for each vertex past the original count the vertex it copies, so that data
// kept beside the mesh per vertex (joints and weights) can follow.
void finish_and_validate(Mesh& mesh, std::vector<std::uint32_t>* copied_from = nullptr);

}  // namespace triview
