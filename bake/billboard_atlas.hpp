#pragma once
// The animated billboard atlas of the crowd paper: a posed model seen from slices x stacks
// directions for each frame of its cycle, one cell per (slice, stack, frame), rendered by a
// small CPU rasterizer. A cell is the model projected along its view direction onto the
// vertical plane through the model's axis (the plane a camera-facing billboard stands in),
// so a billboard samples it at the point its pixel's ray crosses that plane.
#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "bake/mesh/mesh.hpp"

namespace triview {

inline constexpr int kAtlasFormatVersion = 1;

struct AtlasParameters {
  int slices = 16;  // around +y; slice i looks from azimuth 2 pi i / slices (from +z towards +x)
  int stacks = 8;   // of elevation, over [-90, 90] degrees, or [0, 90] with hemisphere
  int frames = 8;   // over one animation cycle
  int cell = 32;    // texels per cell side
  bool hemisphere = false;
};

// Throws InputError naming the flag or field for values out of range.
void check_atlas_parameters(const AtlasParameters& p);

struct BillboardAtlas {
  int version = kAtlasFormatVersion;
  AtlasParameters parameters;
  float half_width = 0;            // a cell spans u in [-half_width, half_width] along the billboard
  std::vector<glm::vec2> stack_v;  // per stack: the heights at a cell's bottom and top rows
  float model_height = 0;          // the posed model's extent along y
  float cycle_seconds = 0;         // the animation's length; 0 when the model does not move
  std::string source;
  // width() x height() texels, row-major, top row first: cell (slice, stack, frame) starts at
  // x = slice * cell, y = (frame * stacks + stack) * cell.
  std::vector<glm::vec4> color;   // linear RGB and coverage alpha
  std::vector<glm::vec3> normal;  // model space, unit; 0 where empty

  int width() const { return parameters.slices * parameters.cell; }
  int height() const { return parameters.stacks * parameters.frames * parameters.cell; }
  float elevation_min() const;   // radians, the bottom of stack 0
  float elevation_step() const;  // radians per stack
  // Unit direction from the model towards the viewer of (slice, stack), at the stack's centre.
  glm::vec3 view_direction(int slice, int stack) const;
  std::size_t memory_bytes() const {
    return color.size() * sizeof(glm::vec4) + normal.size() * sizeof(glm::vec3);
  }
};

// `poses` are the frames of one cycle (pose_cycle), standing on y = 0 about the y axis.
BillboardAtlas bake_billboard_atlas(const std::vector<Mesh>& poses, const AtlasParameters& parameters,
                                    float cycle_seconds, const std::string& source);

// Per cell, row-major over the atlas (cell (slice, row) at row * slices + slice), the columns and
// rows of the cell its opaque texels span: (x0, x1, y0, y1), rows from the top; x0 > x1 for a
// cell with none. `opaque` holds one flag per atlas texel, row-major: what counts as opaque is
// the reader's test (its texel format rounds alpha its own way).
std::vector<glm::ivec4> opaque_cell_spans(const BillboardAtlas& atlas, const std::vector<bool>& opaque);

// OpenEXR (float channels R G B A N.X N.Y N.Z) or, for a .png path, 16-bit PNG (colour and
// normals side by side), metadata triview:* (README.md, "The billboard atlas file"); written
// atomically, read with every field checked (InputError naming the file).
void write_billboard_atlas(const std::filesystem::path& path, const BillboardAtlas& atlas);
BillboardAtlas read_billboard_atlas(const std::filesystem::path& path);

}  // namespace triview
