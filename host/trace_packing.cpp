#include "host/trace_packing.hpp"

#include <cmath>

namespace triview {
namespace {

void store_affine(const glm::mat4& m, tv_float out[12]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = m[c][r];  // glm is column-major
}

}  // namespace

TraceImpostor pack_impostor(const Impostor& imp, std::vector<glm::vec4>& texels,
                            std::vector<glm::vec4>& attributes) {
  TraceImpostor t{};
  for (int k = 0; k < 3; ++k) {
    t.box_min[k] = imp.box.min[k];
    t.box_max[k] = imp.box.max[k];
    t.cells[k] = tv_int(std::lround(imp.box.extent()[k] / imp.h));
  }
  t.h = imp.h;
  t.bias = imp.parameters.epsilon * imp.h;
  t.cylinder_radius = imp.parameters.radius * imp.h;
  for (int v = 0; v < 3; ++v) {
    const ImpostorView& view = imp.views[v];
    t.texel_offset[v] = tv_int(texels.size());
    for (std::size_t i = 0; i < view.texels(); ++i) {
      // dist and cyl_front never both apply, so one channel serves.
      texels.emplace_back(view.near[i], view.far[i], view.covered(i) ? view.cyl_front[i] : view.dist[i],
                          view.cyl_back[i]);
      attributes.emplace_back(view.front.normal[i], 0.0f);
      attributes.push_back(view.front.albedo[i]);
      attributes.emplace_back(view.back.normal[i], 0.0f);
      attributes.push_back(view.back.albedo[i]);
    }
  }
  return t;
}

TraceInstance pack_instance(const glm::mat4& to_world, int impostor, int id) {
  TraceInstance instance{};
  store_affine(to_world, instance.to_world);
  store_affine(glm::inverse(to_world), instance.to_object);
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(to_world)));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) instance.normal_to_world[3 * r + c] = normal_matrix[c][r];
  instance.impostor = tv_int(impostor);
  instance.id = tv_int(id);
  return instance;
}

}  // namespace triview
