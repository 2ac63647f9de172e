#include "host/scene/trace_assets.hpp"

#include <cmath>
#include <string>

#include "host/core/errors.hpp"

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
  t.billboard = -1;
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

void set_average(TraceImpostor& t, glm::dvec4 sum, double count) {
  const glm::dvec4 mean = count > 0 ? sum / count : glm::dvec4(0);
  for (int k = 0; k < 4; ++k) t.average_albedo[k] = float(mean[k]);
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
    glm::dvec4 albedo_sum(0);
    double covered = 0;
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
        if (view.covered(i)) albedo_sum += glm::dvec4(view.front.albedo[i]) + glm::dvec4(view.back.albedo[i]);
        covered += view.covered(i) ? 2 : 0;
      }
      append_block_columns(view, imp.box, out);
    }
    set_average(t, albedo_sum, covered);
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
    glm::dvec4 albedo_sum(0);
    double surfaces = 0;
    for (std::size_t l = 0; l < imp.depth.size(); ++l) {
      out.attributes.emplace_back(imp.normal[l], 0.0f);
      out.attributes.push_back(imp.albedo[l]);
      // A layer that holds a surface has one of its interval's two depths in order.
      const std::size_t pair = l & ~std::size_t(1);
      if (imp.depth[pair] <= imp.depth[pair + 1]) albedo_sum += glm::dvec4(imp.albedo[l]), ++surfaces;
    }
    set_average(t, albedo_sum, surfaces);
    out.impostors.push_back(t);
    out.boxes.push_back(imp.box);
  }
  return out;
}

void add_billboard(TraceAssets& assets, std::size_t object, const BillboardAtlas& atlas, glm::vec3 axis) {
  const AtlasParameters& p = atlas.parameters;
  if (p.stacks > TRIVIEW_MAX_STACKS || p.frames != 1)
    throw RuntimeError("a billboard tier takes one frame of at most " + std::to_string(TRIVIEW_MAX_STACKS) +
                       " stacks");
  TraceBillboard b{};
  for (int k = 0; k < 3; ++k) b.axis[k] = axis[k];
  b.half_width = atlas.half_width;
  b.center_y = 0.5f * (atlas.stack_v.front().x + atlas.stack_v.front().y);
  b.elevation_min = atlas.elevation_min();
  b.elevation_step = atlas.elevation_step();
  b.slices = p.slices;
  b.stacks = p.stacks;
  b.cell = p.cell;
  b.texel_offset = tv_int(assets.billboard_texels.size() / 2);
  for (int j = 0; j < p.stacks; ++j)
    b.stack_v[2 * j] = atlas.stack_v[j].x, b.stack_v[2 * j + 1] = atlas.stack_v[j].y;
  for (std::size_t t = 0; t < atlas.color.size(); ++t) {
    assets.billboard_texels.push_back(atlas.color[t]);
    assets.billboard_texels.emplace_back(atlas.normal[t], 0.0f);
  }
  assets.impostors.at(object).billboard = tv_int(assets.billboards.size());
  assets.billboards.push_back(b);
}

std::vector<TraceInstance> scene_instances(const Scene& scene) {
  // Row-major 3x4 transforms and 3x3 normal matrix, as the compute path packs them.
  auto store = [](const glm::mat4& m, tv_float* out, int rows, int columns) {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c) out[columns * r + c] = m[c][r];  // glm is column-major
  };
  std::vector<TraceInstance> instances;
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    for (const glm::mat4& to_world : scene.objects[o].instances) {
      TraceInstance instance{};
      store(to_world, instance.to_world, 3, 4);
      store(glm::inverse(to_world), instance.to_object, 3, 4);
      store(glm::mat4(glm::transpose(glm::inverse(glm::mat3(to_world)))), instance.normal_to_world, 3, 3);
      instance.impostor = tv_int(o);
      instance.id = tv_int(instances.size());
      instances.push_back(instance);
    }
  return instances;
}

}  // namespace triview
