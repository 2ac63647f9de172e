#include "bake/true_impostor.hpp"

#include <algorithm>
#include <cmath>

#include "bake/bake.hpp"
#include "common/edge_function.h"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"

namespace triview {
namespace {

// Where the ray along +z through a texel centre crosses one triangle.
struct Crossing {
  std::uint32_t texel;
  float z;
  int sign;  // +1 entering the solid (the triangle faces -z), -1 leaving
  std::uint32_t triangle;
  glm::vec3 weights;  // barycentric
};

bool before(const Crossing& p, const Crossing& q) {
  if (p.texel != q.texel) return p.texel < q.texel;
  if (p.z != q.z) return p.z < q.z;
  // At one depth, entering first: a silhouette fold then gives an empty interval, not an
  // open one.
  if (p.sign != q.sign) return p.sign > q.sign;
  return p.triangle < q.triangle;
}

std::vector<Crossing> crossings(const Mesh& mesh, const Bounds& box, float h, int width, int height) {
  std::vector<Crossing> out;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    float a[3], b[3], z[3];
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = mesh.positions[mesh.triangles[t][k]];
      a[k] = (p.x - box.min.x) / h;
      b[k] = (p.y - box.min.y) / h;
      z[k] = p.z;
    }
    const float a_lo = std::min({a[0], a[1], a[2]}), a_hi = std::max({a[0], a[1], a[2]});
    const float b_lo = std::min({b[0], b[1], b[2]}), b_hi = std::max({b[0], b[1], b[2]});
    const int i0 = std::max(0, int(std::ceil(a_lo - 0.5f))),
              i1 = std::min(width - 1, int(std::floor(a_hi - 0.5f)));
    const int j0 = std::max(0, int(std::ceil(b_lo - 0.5f))),
              j1 = std::min(height - 1, int(std::floor(b_hi - 0.5f)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const float pa = i + 0.5f, pb = j + 0.5f;
        const float w0 = tv_edge_function(a[1], b[1], a[2], b[2], pa, pb);
        const float w1 = tv_edge_function(a[2], b[2], a[0], b[0], pa, pb);
        const float w2 = tv_edge_function(a[0], b[0], a[1], b[1], pa, pb);
        if (!tv_covers(w0, w1, w2)) continue;
        const float total = w0 + w1 + w2;
        const glm::vec3 w = glm::vec3(w0, w1, w2) / total;
        // Counter-clockwise in (x, y) means a normal along +z: the ray leaves there.
        out.push_back({std::uint32_t(j * width + i), w.x * z[0] + w.y * z[1] + w.z * z[2], total > 0 ? -1 : 1,
                       std::uint32_t(t), w});
      }
  }
  std::sort(out.begin(), out.end(), before);
  return out;
}

}  // namespace

void check_true_impostor_parameters(const TrueImpostorParameters& parameters) {
  if (parameters.layers < 4 || parameters.layers > 64 || parameters.layers % 4 != 0)
    throw InputError("--layers " + std::to_string(parameters.layers) +
                     ": must be a multiple of 4 from 4 to 64 (layers are packed four to a texel)");
  BakeParameters as_3view;
  as_3view.resolution = parameters.resolution;
  check_bake_parameters(as_3view);
}

TrueImpostor bake_true_impostor(const Mesh& mesh, const TrueImpostorParameters& parameters,
                                const DeviceInfo& device) {
  check_true_impostor_parameters(parameters);
  BakeParameters as_3view;  // the same box and texels as a 3-view bake of the mesh
  as_3view.resolution = parameters.resolution;
  as_3view.cube = parameters.cube;
  const BakeLayout layout = plan_bake(bounds_of(mesh), as_3view, device);

  TrueImpostor out;
  out.box = layout.box;
  out.h = layout.h;
  out.parameters = parameters;
  out.width = layout.sizes[0].x;
  out.height = layout.sizes[0].y;
  out.source = mesh.source;
  out.source_triangles = mesh.triangle_count();
  const int layers = parameters.layers;
  const std::uint64_t bytes = std::uint64_t(out.texels()) * layers * (1 + 3 + 4) * 4;
  if (bytes > device.global_memory || bytes / 8 > device.max_allocation)
    throw InputError("--layers " + std::to_string(layers) + " at --res " +
                     std::to_string(parameters.resolution) + ": the layers need " + mebibytes(bytes) +
                     ", device '" + device.name + "' has " + mebibytes(device.global_memory));
  out.depth.resize(out.texels() * layers);
  for (std::size_t k = 0; k < out.depth.size(); ++k)
    out.depth[k] = k % 2 == 0 ? TrueImpostor::kEmptyEnter : TrueImpostor::kEmptyLeave;
  out.normal.assign(out.depth.size(), glm::vec3(0, 0, 1));
  out.albedo.assign(out.depth.size(), glm::vec4(0.0f));

  const std::vector<Crossing> all = crossings(mesh, out.box, out.h, out.width, out.height);
  // Two triangles sharing an edge may both claim a centre on it: the same crossing, twice.
  const float duplicate = 1e-3f * out.h;
  auto store = [&](std::size_t slot, const Crossing& c) {
    out.depth[slot] = c.z;
    out.normal[slot] = mesh.normal(c.triangle, c.weights);
    out.albedo[slot] = glm::clamp(mesh.albedo(c.triangle, c.weights), glm::vec4(0.0f), glm::vec4(1.0f));
  };
  for (std::size_t begin = 0, end = 0; begin < all.size(); begin = end) {
    const std::uint32_t texel = all[begin].texel;
    for (end = begin; end < all.size() && all[end].texel == texel; ++end) {
    }
    // Pair crossings into solid intervals by a winding count that cannot go negative, so a
    // stray crossing of an open mesh costs one interval, not every later one.
    std::vector<std::pair<const Crossing*, const Crossing*>> intervals;
    int winding = 0;
    const Crossing* enter = nullptr;
    const Crossing* previous = nullptr;
    for (std::size_t k = begin; k < end; ++k) {
      const Crossing& c = all[k];
      if (previous && previous->sign == c.sign && c.z - previous->z <= duplicate) continue;
      previous = &c;
      if (c.sign > 0) {
        if (winding++ == 0) enter = &c;
      } else if (winding > 0 && --winding == 0) {
        intervals.emplace_back(enter, &c);
      }
    }
    // Entered and never left (a hole in an open mesh): the surface alone, as a sheet, rather
    // than solid all the way to the box.
    if (winding > 0) intervals.emplace_back(enter, enter);
    if (intervals.size() > std::size_t(layers / 2)) {
      intervals[layers / 2 - 1].second = intervals.back().second;
      intervals.resize(layers / 2);
    }
    const std::size_t base = std::size_t(texel) * layers;
    for (std::size_t k = 0; k < intervals.size(); ++k) {
      store(base + 2 * k, *intervals[k].first);
      store(base + 2 * k + 1, *intervals[k].second);
    }
  }
  return out;
}

}  // namespace triview
