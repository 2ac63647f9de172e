#pragma once
// A crowd's assets laid out for the compute path's kernels: the billboard atlas cell by cell
// with its alpha bits and opaque boxes, and the posed model's frames, colours and textures.
// Plain CPU work, kept apart from the renderer so that it can be tested without a device.
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "host/scene/crowd_assets.hpp"

namespace triview {

struct CrowdDeviceAtlas {
  // Per texel two words, RGBA8 colour then the normal as RGBA8 (n * 0.5 + 0.5, alpha 1), cell
  // after cell, each cell column by column (see crowd_device_texel).
  std::vector<std::uint32_t> texels;
  // The alpha test, a bit per texel in the same order: opaque at alpha 0.5 or more (of the
  // 8-bit alpha).
  std::vector<std::uint32_t> opaque_bits;
  // Per cell the part of the billboard its opaque texels cover, widened by half a texel:
  // quad offset in [x, y] (scene units from the centre line), height in [z, w]; x > y for a
  // cell with no opaque texel.
  std::vector<glm::vec4> cell_boxes;
};

struct CrowdDeviceMesh {
  std::vector<glm::vec4> positions, normals;  // every frame's vertices, frame after frame
  std::vector<std::uint32_t> colors;          // per vertex: material base colour x vertex colour, RGBA8
  std::vector<glm::ivec4> triangles;          // vertex indices and texture (-1: none)
  std::vector<glm::ivec4> texture_table;      // per texture: first texel, width, height
  std::vector<std::uint32_t> texels;          // every texture's texels, RGBA8
  std::vector<glm::vec2> uvs;
};

// Where the row-major atlas texel t (of an atlas `width` texels wide, cells of `cell` texels
// side, `cells_per_row` cells a row) lies on the device.
std::size_t crowd_device_texel(std::size_t t, std::size_t width, int cell, int cells_per_row);

CrowdDeviceAtlas crowd_device_atlas(const BillboardAtlas& atlas);
CrowdDeviceMesh crowd_device_mesh(const CrowdAssets& assets);

// RGBA in [0, 1] to RGBA8, red in the low byte.
std::uint32_t pack_rgba8(glm::vec4 c);

}  // namespace triview
