#pragma once
// The 3-view impostor: what a bake produces, what the file holds, what a trace reads.
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "bake/mesh/mesh.hpp"

namespace triview {

inline constexpr int kImpostorFormatVersion = 1;

// The view order of Impostor::views: depth axis and the two sampled axes.
inline constexpr int kViewAxes[3][3] = {{2, 0, 1}, {0, 2, 1}, {1, 0, 2}};  // {d, a, b}
inline const char* const kViewNames[3] = {"z", "x", "y"};

// The surface seen at texel centres from one side of a view, dilated outside the silhouette.
struct AttributeMap {
  std::vector<glm::vec3> normal;  // unit object-space normal
  std::vector<glm::vec4> albedo;  // RGBA in [0, 1]
  // The ambient light's open share in [0, 1] (bake/occlusion.hpp); empty when not baked.
  std::vector<float> occlusion;
};

// One of the three axis views. View along z samples (x, y), along x samples (z, y), along y
// samples (x, z). Texel (i, j) is element j * width + i and covers
// [box.min[axis_a] + i h, + h] x [box.min[axis_b] + j h, + h].
struct ImpostorView {
  int axis_d = 2;  // the depth axis: 2 (z), 0 (x) or 1 (y)
  int axis_a = 0;
  int axis_b = 1;
  int width = 0;
  int height = 0;
  // Object coordinates along axis_d bounding every surface point over the texel footprint.
  // An empty texel has near > far (near = box max, far = box min along axis_d).
  std::vector<float> near, far;
  // Outside the silhouette: a lower bound on the distance from any point of the texel to the
  // silhouette footprint (object units, in the view plane). 0 inside.
  std::vector<float> dist;
  // Inside the silhouette: the front (back) cylinder base lies cyl_front below near (cyl_back
  // beyond far); a cylinder of radius r texels there holds no surface. 0 outside.
  std::vector<float> cyl_front, cyl_back;
  AttributeMap front, back;

  std::size_t texels() const { return std::size_t(width) * height; }
  bool covered(std::size_t texel) const { return near[texel] <= far[texel]; }
};

struct BakeParameters {
  int resolution = 256;    // texels along the box's longest side
  float radius = 4.0f;     // cylinder radius r, in texels (the paper used 25; see README)
  float epsilon = 1e-3f;   // the paper's bias on interval tests, in units of h
  bool cube = false;       // the paper's cube instead of the tight box
  bool occlusion = false;  // bake ambient occlusion with the attributes
};

struct Impostor {
  int version = kImpostorFormatVersion;
  Bounds box;   // whole texels of size h on every axis
  float h = 0;  // texel size, object units
  BakeParameters parameters;
  std::string source;
  std::uint64_t source_triangles = 0;
  std::array<ImpostorView, 3> views;  // along z, x, y, with their axes set by the constructor

  Impostor() {
    for (int v = 0; v < 3; ++v) {
      views[v].axis_d = kViewAxes[v][0];
      views[v].axis_a = kViewAxes[v][1];
      views[v].axis_b = kViewAxes[v][2];
    }
  }
  std::uint64_t memory_bytes() const;
  // Whether the views hold ambient occlusion: what the arrays say, however the impostor was
  // made (parameters.occlusion is what a bake was asked for).
  bool has_occlusion() const { return !views[0].front.occlusion.empty(); }
};

}  // namespace triview
