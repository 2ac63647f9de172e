#include "host/scene/trace_assets.hpp"

#include <array>
#include <cmath>
#include <map>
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

void set_average(TraceImpostor& t, glm::dvec4 sum, double occlusion_sum, double count) {
  const glm::dvec4 mean = count > 0 ? sum / count : glm::dvec4(0);
  for (int k = 0; k < 4; ++k) t.average_albedo[k] = float(mean[k]);
  t.average_occlusion = count > 0 ? float(occlusion_sum / count) : 1.0f;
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
    // so one channel serves), cyl_back; attributes front normal and occlusion, albedo, back
    // normal and occlusion, albedo.
    glm::dvec4 albedo_sum(0);
    double occlusion_sum = 0, covered = 0;
    for (int v = 0; v < 3; ++v) {
      const ImpostorView& view = imp.views[v];
      t.texel_offset[v] = tv_int(out.texels.size());
      const bool occlusion = imp.has_occlusion();
      for (std::size_t i = 0; i < view.texels(); ++i) {
        out.texels.emplace_back(view.near[i], view.far[i], view.covered(i) ? view.cyl_front[i] : view.dist[i],
                                view.cyl_back[i]);
        // The normal's w: the ambient occlusion, where baked (read only under effects.occlusion).
        out.attributes.emplace_back(view.front.normal[i], occlusion ? view.front.occlusion[i] : 0.0f);
        out.attributes.push_back(view.front.albedo[i]);
        out.attributes.emplace_back(view.back.normal[i], occlusion ? view.back.occlusion[i] : 0.0f);
        out.attributes.push_back(view.back.albedo[i]);
        if (view.covered(i)) albedo_sum += glm::dvec4(view.front.albedo[i]) + glm::dvec4(view.back.albedo[i]);
        if (view.covered(i))
          occlusion_sum += occlusion ? view.front.occlusion[i] + view.back.occlusion[i] : 2.0;
        covered += view.covered(i) ? 2 : 0;
      }
      append_block_columns(view, imp.box, out);
    }
    set_average(t, albedo_sum, occlusion_sum, covered);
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
    set_average(t, albedo_sum, double(surfaces), surfaces);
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
  std::vector<bool> opaque(atlas.color.size());
  for (std::size_t t = 0; t < atlas.color.size(); ++t) {
    assets.billboard_texels.push_back(atlas.color[t]);
    assets.billboard_texels.emplace_back(atlas.normal[t], 0.0f);
    opaque[t] = !(atlas.color[t].a < 0.5f);  // the tracer's test: a texel below 0.5 is not hit
  }
  b.cell_extents = tv_int(assets.billboard_cells.size() / 2);
  const float texel = 1.0f / float(p.cell);
  const std::vector<glm::ivec4> spans = opaque_cell_spans(atlas, opaque);
  for (int stack = 0; stack < p.stacks; ++stack)
    for (int slice = 0; slice < p.slices; ++slice) {
      // Column x covers u in [x, x + 1) / cell; row y (from the top) covers v in
      // (1 - (y + 1) / cell, 1 - y / cell]. Not cut to [0, 1]: at the quad's edges too the
      // part keeps its margin against the rounding of its corners.
      const glm::ivec4 span = spans[std::size_t(stack * p.slices + slice)];
      assets.billboard_cells.push_back(
          span.x > span.y
              ? glm::vec4(1, 0, 0, 0)
              : glm::vec4((float(span.x) - 0.5f) * texel, (float(span.y) + 1.5f) * texel,
                          1 - (float(span.w) + 1.5f) * texel, 1 - (float(span.z) - 0.5f) * texel));
      // The slice's direction along the quad (the view's right, turning +z towards +x) and the
      // stack's heights, as the bake projected the cell.
      const float a = 6.28318530718f * float(slice) / float(p.slices);
      assets.billboard_cells.emplace_back(std::cos(a), -std::sin(a), atlas.stack_v[stack].x,
                                          atlas.stack_v[stack].y);
    }
  assets.impostors.at(object).billboard = tv_int(assets.billboards.size());
  assets.billboards.push_back(b);
}

SceneInstances scene_instances(const Scene& scene) {
  auto store = [](const glm::mat3& m, tv_float* out) {  // row-major, as the passes read it
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out[3 * r + c] = m[c][r];  // glm is column-major
  };
  SceneInstances out;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    std::map<std::array<float, 9>, tv_int> placement_of;  // this object's, by linear part
    for (const glm::mat4& to_world : scene.objects[o].instances) {
      const glm::mat3 linear(to_world);
      std::array<float, 9> key;
      store(linear, key.data());
      auto [at, added] = placement_of.try_emplace(key, tv_int(out.placements.size()));
      if (added) {
        TracePlacement p{};
        store(linear, p.to_world);
        store(glm::inverse(linear), p.to_object);
        store(glm::transpose(glm::inverse(linear)), p.normal_to_world);
        p.impostor = tv_int(o);
        out.placements.push_back(p);
      }
      TraceInstance instance{};
      for (int k = 0; k < 3; ++k) instance.position[k] = to_world[3][k];
      instance.placement = at->second;
      out.instances.push_back(instance);
    }
  }
  return out;
}

}  // namespace triview
