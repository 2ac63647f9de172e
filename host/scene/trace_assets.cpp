#include "host/scene/trace_assets.hpp"

#include <cmath>

namespace triview {
namespace {

TraceImpostor box_part(const Bounds& box, float h) {
  TraceImpostor t{};
  for (int k = 0; k < 3; ++k) {
    t.box_min[k] = box.min[k];
    t.box_max[k] = box.max[k];
    t.cells[k] = tv_int(std::lround(box.extent()[k] / h));
  }
  t.h = h;
  return t;
}

// After a view's texels, rows of its width (the first ceil(width / B) used) hold the blocks
// of B x B texels: the union of their intervals, empty (near > far) where none is covered.
// The attributes are padded alike, so one index serves both buffers.
void append_block_columns(const ImpostorView& view, const Bounds& box, TraceAssets& out) {
  const int b = TRIVIEW_BLOCK_TEXELS;
  const int blocks_high = (view.height + b - 1) / b;
  for (int bj = 0; bj < blocks_high; ++bj)
    for (int bi = 0; bi < view.width; ++bi) {  // past ceil(width / B) the loops below are empty
      float lo = box.max[view.axis_d], hi = box.min[view.axis_d];
      for (int j = bj * b; j < std::min(view.height, bj * b + b); ++j)
        for (int i = bi * b; i < std::min(view.width, bi * b + b); ++i) {
          const std::size_t k = std::size_t(j) * view.width + i;
          if (!view.covered(k)) continue;
          lo = std::min(lo, view.near[k]);
          hi = std::max(hi, view.far[k]);
        }
      out.texels.emplace_back(lo, hi, 0.0f, 0.0f);
      out.attributes.insert(out.attributes.end(), 4, glm::vec4(0.0f));
    }
}

}  // namespace

TraceAssets pack_assets(const std::vector<Impostor>& impostors) {
  TraceAssets out;
  out.technique = TRIVIEW_TECHNIQUE_THREEVIEW;
  for (const Impostor& imp : impostors) {
    TraceImpostor t = box_part(imp.box, imp.h);
    t.bias = imp.parameters.epsilon * imp.h;
    t.cylinder_radius = imp.parameters.radius * imp.h;
    // Per texel: near, far, dist outside the silhouette or cyl_front inside it (never both,
    // so one channel serves), cyl_back; attributes front normal, albedo, back normal, albedo.
    for (int v = 0; v < 3; ++v) {
      const ImpostorView& view = imp.views[v];
      t.texel_offset[v] = tv_int(out.texels.size());
      for (std::size_t i = 0; i < view.texels(); ++i) {
        out.texels.emplace_back(view.near[i], view.far[i], view.covered(i) ? view.cyl_front[i] : view.dist[i],
                                view.cyl_back[i]);
        out.attributes.emplace_back(view.front.normal[i], 0.0f);
        out.attributes.push_back(view.front.albedo[i]);
        out.attributes.emplace_back(view.back.normal[i], 0.0f);
        out.attributes.push_back(view.back.albedo[i]);
      }
      append_block_columns(view, imp.box, out);
    }
    out.impostors.push_back(t);
    out.boxes.push_back(imp.box);
  }
  return out;
}

TraceAssets pack_assets(const std::vector<TrueImpostor>& impostors) {
  TraceAssets out;
  out.technique = TRIVIEW_TECHNIQUE_TRUE_IMPOSTOR;
  for (const TrueImpostor& imp : impostors) {
    TraceImpostor t = box_part(imp.box, imp.h);
    // The same tolerance as a default 3-view bake, so the two compare on equal terms.
    t.bias = BakeParameters{}.epsilon * imp.h;
    const int layers = imp.parameters.layers;
    t.layer_groups = layers / 4;
    t.texel_offset[0] = tv_int(out.texels.size());
    t.layer_attributes = tv_int(out.attributes.size() / 2);
    for (std::size_t l = 0; l < imp.depth.size(); l += 4)
      out.texels.emplace_back(imp.depth[l], imp.depth[l + 1], imp.depth[l + 2], imp.depth[l + 3]);
    for (std::size_t l = 0; l < imp.depth.size(); ++l) {
      out.attributes.emplace_back(imp.normal[l], 0.0f);
      out.attributes.push_back(imp.albedo[l]);
    }
    out.impostors.push_back(t);
    out.boxes.push_back(imp.box);
  }
  return out;
}

}  // namespace triview
