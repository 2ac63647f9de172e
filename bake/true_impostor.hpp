#pragma once
// The True Impostors baseline (Risser 2007), the representation the 3-view paper measures
// itself against: depth-peeled layers of a mesh along one axis (z), traced by a fixed number
// of linear steps and a binary refinement.
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "bake/mesh/mesh.hpp"
#include "host/cl/cl_devices.hpp"

namespace triview {

inline constexpr int kTrueImpostorFormatVersion = 1;

struct TrueImpostorParameters {
  int resolution = 256;  // texels along the box's longest side, as for the 3-view bake
  bool cube = false;
  int layers = 16;  // depth layers, a multiple of 4 (packed four to an RGBA texel)
};

// Texel (i, j) covers [box.min.x + i h, + h] x [box.min.y + j h, + h]; its layers sit at
// index (j * width + i) * layers + l. Layers 2k and 2k+1 are where the ray along +z through
// the texel centre enters and leaves the solid for the k-th time; an unused pair is
// (kEmptyEnter, kEmptyLeave), so enter > leave marks it empty.
struct TrueImpostor {
  static constexpr float kEmptyEnter = 3.0e38f, kEmptyLeave = -3.0e38f;

  int version = kTrueImpostorFormatVersion;
  Bounds box;
  float h = 0;
  TrueImpostorParameters parameters;
  int width = 0, height = 0;  // texels along x and y
  std::string source;
  std::uint64_t source_triangles = 0;
  std::vector<float> depth;       // z of each layer, object units
  std::vector<glm::vec3> normal;  // the surface's unit normal there ((0, 0, 1) when unused)
  std::vector<glm::vec4> albedo;  // and its albedo (0 when unused)

  std::size_t texels() const { return std::size_t(width) * height; }
  std::uint64_t memory_bytes() const { return std::uint64_t(depth.size()) * (1 + 3 + 4) * 4; }
};

// Throws InputError naming the flag for a layer count or resolution out of range.
void check_true_impostor_parameters(const TrueImpostorParameters& parameters);

// Exact depth peeling on the CPU: every triangle's crossings of the texel-centre rays, found
// with the same watertight test as the 3-view bake, sorted, and paired into solid intervals
// by their facing. Beyond layers / 2 intervals, the last one swallows the rest, so nothing
// solid is lost. Same input, same bytes.
TrueImpostor bake_true_impostor(const Mesh& mesh, const TrueImpostorParameters& parameters,
                                const DeviceInfo& device);

}  // namespace triview
