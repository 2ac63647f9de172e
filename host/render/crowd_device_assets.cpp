#include "host/render/crowd_device_assets.hpp"

#include <algorithm>
#include <cmath>

namespace triview {

std::uint32_t pack_rgba8(glm::vec4 c) {
  std::uint32_t out = 0;
  for (int k = 0; k < 4; ++k)
    out |= std::uint32_t(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255)) << (8 * k);
  return out;
}

std::size_t crowd_device_texel(std::size_t t, std::size_t width, int cell, int cells_per_row) {
  const std::size_t x = t % width, y = t / width, c = std::size_t(cell);
  return ((y / c) * std::size_t(cells_per_row) + x / c) * c * c + (x % c) * c + y % c;
}

// Cell after cell, so a billboard's texels lie together in a few pages; each cell's columns in
// turn, as the passes walk billboards column by column: a column of pixels then reads a few
// cache lines, and one word of the alpha test's bits (a column of a 32-texel cell).
CrowdDeviceAtlas crowd_device_atlas(const BillboardAtlas& atlas) {
  const int cell = atlas.parameters.cell, cells_per_row = atlas.parameters.slices;
  const std::size_t atlas_width = std::size_t(atlas.width());
  CrowdDeviceAtlas out;
  out.texels.resize(2 * atlas.color.size());
  out.opaque_bits.assign((atlas.color.size() + 31) / 32, 0);
  std::vector<bool> opaque(atlas.color.size());
  for (std::size_t t = 0; t < atlas.color.size(); ++t) {
    const std::size_t d = crowd_device_texel(t, atlas_width, cell, cells_per_row);
    out.texels[2 * d] = pack_rgba8(atlas.color[t]);
    out.texels[2 * d + 1] = pack_rgba8(glm::vec4(atlas.normal[t] * 0.5f + 0.5f, 1.0f));
    opaque[t] = (out.texels[2 * d] >> 24) >= 128;
    if (opaque[t]) out.opaque_bits[d >> 5] |= 1u << (d & 31);
  }
  const std::vector<glm::ivec4> cell_bounds = opaque_cell_spans(atlas, opaque);
  // Those texels as the part of the billboard they cover, widened by half a texel against
  // rounding: the billboard pass bounds its walk with them, with no per-billboard arithmetic.
  out.cell_boxes.assign(cell_bounds.size(), glm::vec4(1, -1, 0, 0));
  const float texel = 1.0f / float(cell);
  for (std::size_t c = 0; c < cell_bounds.size(); ++c) {
    const glm::ivec4 b = cell_bounds[c];
    if (b.x > b.y) continue;
    auto unit = [&](float t) { return std::clamp(t * texel, 0.0f, 1.0f); };
    const float u0 = unit(float(b.x) - 0.5f), u1 = unit(float(b.y) + 1.5f);
    const float v_top = unit(float(b.z) - 0.5f), v_bottom = unit(float(b.w) + 1.5f);  // v from the top
    const glm::vec2 rows =
        atlas.stack_v[(c / std::size_t(cells_per_row)) % std::size_t(atlas.parameters.stacks)];
    out.cell_boxes[c] = glm::vec4((2 * u0 - 1) * atlas.half_width, (2 * u1 - 1) * atlas.half_width,
                                  rows.y - v_bottom * (rows.y - rows.x), rows.y - v_top * (rows.y - rows.x));
  }
  return out;
}

CrowdDeviceMesh crowd_device_mesh(const CrowdAssets& assets) {
  CrowdDeviceMesh out;
  for (const Mesh& m : assets.poses)
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      out.positions.emplace_back(m.positions[v], 1.0f), out.normals.emplace_back(m.normals[v], 0.0f);
  const Mesh& bind = assets.poses.front();
  // Per vertex the material's base colour times the vertex colour; textures are sampled per
  // pixel from the interpolated uv.
  out.colors.assign(bind.vertex_count(), pack_rgba8(glm::vec4(1)));
  for (std::size_t t = 0; t < bind.triangle_count(); ++t) {
    const Material& material = bind.materials[bind.triangle_material[t]];
    for (int k = 0; k < 3; ++k)
      out.colors[bind.triangles[t][k]] = pack_rgba8(material.base_color * bind.colors[bind.triangles[t][k]]);
    const bool textured = material.texture >= 0 && bind.textures[material.texture].width > 0;
    out.triangles.emplace_back(glm::ivec3(bind.triangles[t]), textured ? material.texture : -1);
  }
  for (const Texture& texture : bind.textures) {
    out.texture_table.emplace_back(int(out.texels.size()), std::max(1, texture.width),
                                   std::max(1, texture.height), 0);
    for (const glm::vec4& c : texture.texels) out.texels.push_back(pack_rgba8(c));
    if (texture.texels.empty()) out.texels.push_back(pack_rgba8(glm::vec4(1)));
  }
  out.uvs.assign(bind.uvs.begin(), bind.uvs.end());
  return out;
}

}  // namespace triview
