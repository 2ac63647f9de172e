#include "host/render/crowd_renderer.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>

#include "host/cl/cl_error.hpp"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"
#include "host/render/frame_readback.hpp"
#include "host/scene/frame_fields.hpp"

namespace triview {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Bytes per character of the per-character buffers: two states, the tier, the shared list,
// and the block counts of the prefix sum.
constexpr double kStateBytes = sizeof(CrowdCharacter);
constexpr double kBytesPerCharacter = 2 * kStateBytes + 1 + 4 + 8.0 / CROWD_BLOCK;

template <class T>
cl::Buffer upload(const cl::Context& context, const std::vector<T>& data,
                  cl_mem_flags flags = CL_MEM_READ_ONLY) {
  if (data.empty()) return cl::Buffer(context, flags, 16);
  return cl::Buffer(context, flags | CL_MEM_COPY_HOST_PTR, data.size() * sizeof(T),
                    const_cast<T*>(data.data()));
}

cl::Buffer device_buffer(const cl::Context& context, std::size_t bytes) {
  return cl::Buffer(context, CL_MEM_READ_WRITE, std::max<std::size_t>(bytes, 16));
}

std::uint32_t pack_rgba8(glm::vec4 c) {
  std::uint32_t out = 0;
  for (int k = 0; k < 4; ++k)
    out |= std::uint32_t(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255)) << (8 * k);
  return out;
}

float tx_of(const CrowdFrame& f) { return f.tan_half_fov_y * f.aspect; }

float uniform01(std::uint32_t h) { return float(h >> 8) / float(1 << 24); }

// One work-group size for every launch of a pass, whatever its item count: a driver that
// specializes kernels per work-group size (PoCL does) then builds each pass once.
std::size_t crowd_group(const ClContext& cl) {
  return std::min<std::size_t>(64, cl.info().max_work_group_size);
}

void run_1d(cl::CommandQueue& queue, cl::Kernel& kernel, std::size_t items, std::size_t group) {
  if (items == 0) return;
  queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(round_up(items, group)), cl::NDRange(group));
}

}  // namespace

std::vector<CrowdCharacter> CrowdRenderer::initial_characters(const CrowdSpec& crowd) {
  std::vector<CrowdCharacter> out(std::size_t(crowd.count));
  const glm::vec2 lo = crowd.area_min, hi = crowd.area_max;
  const float walk_lo = lo.x + 0.1f * (hi.x - lo.x), walk_hi = hi.x - 0.1f * (hi.x - lo.x);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto id = std::uint32_t(i);
    const std::uint32_t hx = crowd_variation(crowd.seed, id, CROWD_VARY_PLACE),
                        hz = crowd_variation(crowd.seed, id, CROWD_VARY_PLACE + 16), hp = crowd_mix(hx ^ hz);
    CrowdCharacter& c = out[i];
    if (crowd.behavior == CrowdBehavior::walk) {
      c.x = walk_lo + (walk_hi - walk_lo) * uniform01(hx);
      c.pose = CROWD_POSE((hp & 0x10000u) ? 0x4000u : 0xc000u, hp);
    } else {
      c.x = lo.x + (hi.x - lo.x) * uniform01(hx);
      c.pose = CROWD_POSE(hp >> 16, hp);
    }
    c.z = lo.y + (hi.y - lo.y) * uniform01(hz);
  }
  // Ids in Morton order of the places: characters with nearby ids stand near each other, so
  // the work-items of a pass (list order is id order) touch nearby pixels and the same cache
  // lines of the visibility buffer. Which id stands where is as random as before.
  const glm::vec2 extent = glm::max(hi - lo, glm::vec2(1e-6f));
  auto morton = [&](const CrowdCharacter& c) {
    auto spread = [](std::uint32_t v) {  // 16 bits to the even bits of 32
      v &= 0xffffu;
      v = (v | (v << 8)) & 0x00ff00ffu;
      v = (v | (v << 4)) & 0x0f0f0f0fu;
      v = (v | (v << 2)) & 0x33333333u;
      return (v | (v << 1)) & 0x55555555u;
    };
    auto cell = [](float t) { return std::uint32_t(std::clamp(t, 0.0f, 1.0f) * 65535.0f); };
    return spread(cell((c.x - lo.x) / extent.x)) | spread(cell((c.z - lo.y) / extent.y)) << 1;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> order(out.size());  // (code, slot)
  for (std::size_t i = 0; i < out.size(); ++i) order[i] = {morton(out[i]), std::uint32_t(i)};
  std::sort(order.begin(), order.end());
  std::vector<CrowdCharacter> sorted(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) sorted[i] = out[order[i].second];
  return sorted;
}

CrowdUpdateParams CrowdRenderer::update_params(const CrowdSpec& crowd, const BillboardAtlas& atlas) {
  CrowdUpdateParams p{};
  p.count = tv_int(crowd.count);
  p.behavior = tv_int(crowd.behavior);
  p.animate = crowd.animate && atlas.cycle_seconds > 0 ? 1 : 0;
  p.seed = crowd.seed;
  p.walk_step = crowd.speed / crowd.fps;
  const float width = crowd.area_max.x - crowd.area_min.x;
  p.region_min = crowd.area_min.x + 0.1f * width;
  p.region_max = crowd.area_max.x - 0.1f * width;
  p.phase_step = p.animate ? tv_uint(std::lround(65536.0 / (double(crowd.fps) * atlas.cycle_seconds))) : 0;
  return p;
}

CrowdRenderer::CrowdRenderer(ClContext& cl, const Scene& scene, CrowdAssets assets, Options options)
    : cl_(cl),
      scene_(scene),
      crowd_(*scene.crowd),
      assets_(std::move(assets)),
      count_(std::size_t(crowd_.count)),
      screen_bytes_(options.screen_bytes) {
  const DeviceInfo& info = cl.info();
  // Refuse a crowd the device cannot hold before allocating any of it.
  const double needed = kBytesPerCharacter * double(count_);
  if (needed > double(info.global_memory) / 2 || kStateBytes * double(count_) > double(info.max_allocation))
    throw InputError(scene_.file.string() + ": crowd.count: " + std::to_string(count_) + " characters need " +
                     mebibytes(std::uint64_t(needed)) + " (" +
                     std::to_string(kBytesPerCharacter).substr(0, 5) + " B each); device '" + info.name +
                     "' has " + mebibytes(info.global_memory) + " (" + mebibytes(info.max_allocation) +
                     " per buffer), of which a crowd may use half");

  const BillboardAtlas& atlas = assets_.atlas;
  update_params_ = update_params(crowd_, atlas);
  // The character's bounding sphere, over every frame, about (0, center_y, 0).
  float y_min = INFINITY, y_max = -INFINITY;
  for (const Mesh& m : assets_.poses)
    for (const glm::vec3& p : m.positions) y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
  center_y_ = 0.5f * (y_min + y_max);
  for (const Mesh& m : assets_.poses)
    for (const glm::vec3& p : m.positions)
      radius_ = std::max(radius_, glm::length(p - glm::vec3(0, center_y_, 0)));
  radius_ = std::max(radius_, std::hypot(atlas.half_width, 0.5f * atlas.model_height));

  const bool two_tiers = crowd_.tiers == 2;
  const bool animated = assets_.animated && update_params_.animate;
  atomics64_ =
      info.int64_atomics && !options.force_depth_fallback && cl.device().getInfo<CL_DEVICE_ENDIAN_LITTLE>();
  if (!crowd_.updates())
    skipped_.push_back("update: static crowd (behavior stand, animate false)");
  else if (!crowd_.moves())
    skipped_.push_back("movement: behavior stand (the update pass only advances the animation)");
  if (!animated) skipped_.push_back("animation sampling: not animated (one frame)");
  if (!two_tiers) skipped_.push_back("LOD map and geometry: one tier (impostors only)");
  if (!crowd_.color) skipped_.push_back("tint: colour off");
  if (!crowd_.ground) skipped_.push_back("ground: off");
  if (!atomics64_) skipped_.push_back("64-bit atomic depth test: two 32-bit depth passes instead");
  if (two_tiers && !assets_.closed)
    skipped_.push_back("back-face culling: the mesh is not closed (both sides of every triangle drawn)");

  // A small billboard's key in the visibility buffer: its id over its texel within the cell,
  // where both fit below bit 31 (which marks near triangles).
  auto bits_for = [](std::uint64_t values) { return int(std::bit_width(values - 1)); };  // values >= 1
  const int texel_bits =
      bits_for(std::uint64_t(atlas.parameters.cell) * std::uint64_t(atlas.parameters.cell));
  const int id_bits = bits_for(std::max<std::uint64_t>(count_, 1));
  const int key_texel_bits = options.texel_keys && id_bits + texel_bits <= 31 ? texel_bits : 0;
  if (!key_texel_bits)
    skipped_.push_back("texel keys: " + std::to_string(id_bits) + "-bit ids and " +
                       std::to_string(texel_bits) +
                       "-bit texels exceed 31 bits (the tiles set small billboards up again)");

  const Outputs& out = scene_.effects.outputs;
  BuildOptions raster;
  raster.define("ANIMATED", animated ? 1 : 0)
      .define("TINT", crowd_.color ? 1 : 0)
      .define("SHADING", int(scene_.effects.shading))
      .define("OUT_DEPTH", out.depth ? 1 : 0)
      .define("OUT_NORMAL", out.normal ? 1 : 0)
      .define("OUT_INSTANCE", out.instance_id ? 1 : 0)
      .define("CROWD_SMALL_BILLBOARD", std::max(0, options.small_billboard_pixels))
      .define("CROWD_TEXEL_BITS", key_texel_bits);
  BuildOptions lod;
  lod.define("LOD_MAP", two_tiers ? 1 : 0);
  update_ = cl.kernel("crowd/crowd_update.cl", "crowd_update");
  lod_ = cl.kernel("crowd/crowd_lod.cl", "crowd_lod_map", lod);
  detail_ = cl.kernel("crowd/crowd_lod.cl", "crowd_detail", lod);
  counts_kernel_ = cl.kernel("crowd/crowd_compact.cl", "crowd_block_counts");
  scan_ = cl.kernel("crowd/crowd_compact.cl", "crowd_scan_blocks");
  expand_ = cl.kernel("crowd/crowd_compact.cl", "crowd_expand");
  for (int pass : atomics64_ ? std::vector<int>{0} : std::vector<int>{1, 2}) {
    BuildOptions o = raster;
    o.define("DEPTH_PASS", pass);
    billboards_.push_back(cl.kernel("crowd/crowd_billboards.cl", "crowd_billboards", o));
    geometry_.push_back(cl.kernel("crowd/crowd_geometry.cl", "crowd_geometry", o));
    if (pass < 2) geometry_vertices_ = cl.kernel("crowd/crowd_geometry.cl", "crowd_geometry_vertices", o);
  }
  BuildOptions tiles = raster;
  tiles.define("DEPTH_PASS", atomics64_ ? 0 : 1);
  bin_offsets_ = cl.kernel("crowd/crowd_bins.cl", "crowd_bin_offsets", tiles);
  bin_fill_ = cl.kernel("crowd/crowd_bins.cl", "crowd_bin_fill", tiles);
  tiles_ = cl.kernel("crowd/crowd_tiles.cl", "crowd_tiles", tiles);
  probe_ = cl.kernel("crowd/crowd_view_probe.cl", "crowd_view_probe", tiles);
  variant_ = "lod " + lod.str() + " | raster " + tiles.str();

  // Atlas texels as RGBA8 colour and a packed normal, cell after cell, so a billboard's texels
  // lie together in a few pages; each cell's columns in turn, as the passes walk billboards
  // column by column: a column of pixels then reads a few cache lines, and one word of the
  // alpha test's bits (a column of a 32-texel cell). The posed frames as float4.
  const int cell = atlas.parameters.cell, cells_per_row = atlas.parameters.slices;
  const std::size_t atlas_width = std::size_t(atlas.width());
  auto device_texel = [&](std::size_t t) {  // row-major atlas texel -> its place on the device
    const std::size_t x = t % atlas_width, y = t / atlas_width, c = std::size_t(cell);
    return ((y / c) * std::size_t(cells_per_row) + x / c) * c * c + (x % c) * c + y % c;
  };
  std::vector<std::uint32_t> atlas_texels(2 * atlas.color.size());
  // The alpha test's bits, one per texel in the same order: opaque at alpha 0.5 or more (as
  // the 8-bit alpha).
  std::vector<std::uint32_t> opaque_bits((atlas.color.size() + 31) / 32, 0);
  std::vector<bool> opaque(atlas.color.size());
  for (std::size_t t = 0; t < atlas.color.size(); ++t) {
    const std::size_t d = device_texel(t);
    atlas_texels[2 * d] = pack_rgba8(atlas.color[t]);
    atlas_texels[2 * d + 1] = pack_rgba8(glm::vec4(atlas.normal[t] * 0.5f + 0.5f, 1.0f));
    opaque[t] = (atlas_texels[2 * d] >> 24) >= 128;
    if (opaque[t]) opaque_bits[d >> 5] |= 1u << (d & 31);
  }
  // Per cell the columns and rows its opaque texels span (tx0, tx1, ty0, ty1); an empty cell
  // has tx0 > tx1.
  std::vector<glm::ivec4> cell_bounds(atlas.color.size() / std::size_t(cell * cell),
                                      glm::ivec4(cell, -1, cell, -1));
  for (std::size_t t = 0; t < atlas.color.size(); ++t) {
    if (!opaque[t]) continue;
    const int x = int(t % atlas_width), y = int(t / atlas_width);
    glm::ivec4& b = cell_bounds[std::size_t((y / cell) * cells_per_row + x / cell)];
    b = glm::ivec4(std::min(b.x, x % cell), std::max(b.y, x % cell), std::min(b.z, y % cell),
                   std::max(b.w, y % cell));
  }
  // Those texels as the part of the billboard they cover, widened by half a texel against
  // rounding: a in [x, y] along the quad, heights in [z, w] (the cell's stack's rows), so the
  // billboard pass bounds its walk with no per-billboard arithmetic on them. An empty cell
  // has x > y.
  std::vector<glm::vec4> cell_boxes(cell_bounds.size(), glm::vec4(1, -1, 0, 0));
  const float texel = 1.0f / float(cell);
  for (std::size_t c = 0; c < cell_bounds.size(); ++c) {
    const glm::ivec4 b = cell_bounds[c];
    if (b.x > b.y) continue;
    auto unit = [&](float t) { return std::clamp(t * texel, 0.0f, 1.0f); };
    const float u0 = unit(float(b.x) - 0.5f), u1 = unit(float(b.y) + 1.5f);
    const float v_top = unit(float(b.z) - 0.5f), v_bottom = unit(float(b.w) + 1.5f);  // v from the top
    const glm::vec2 rows =
        atlas.stack_v[(c / std::size_t(cells_per_row)) % std::size_t(atlas.parameters.stacks)];
    cell_boxes[c] = glm::vec4((2 * u0 - 1) * atlas.half_width, (2 * u1 - 1) * atlas.half_width,
                              rows.y - v_bottom * (rows.y - rows.x), rows.y - v_top * (rows.y - rows.x));
  }
  std::vector<glm::vec4> positions, normals;
  for (const Mesh& m : assets_.poses)
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      positions.emplace_back(m.positions[v], 1.0f), normals.emplace_back(m.normals[v], 0.0f);
  const Mesh& bind = assets_.poses.front();
  // Per vertex the material's base colour times the vertex colour; textures are sampled per
  // pixel from the interpolated uv.
  std::vector<std::uint32_t> colors(bind.vertex_count(), pack_rgba8(glm::vec4(1)));
  std::vector<glm::ivec4> triangles;
  for (std::size_t t = 0; t < bind.triangle_count(); ++t) {
    const Material& material = bind.materials[bind.triangle_material[t]];
    for (int k = 0; k < 3; ++k)
      colors[bind.triangles[t][k]] = pack_rgba8(material.base_color * bind.colors[bind.triangles[t][k]]);
    const bool textured = material.texture >= 0 && bind.textures[material.texture].width > 0;
    triangles.emplace_back(glm::ivec3(bind.triangles[t]), textured ? material.texture : -1);
  }
  std::vector<glm::ivec4> texture_table;
  std::vector<std::uint32_t> texels;
  for (const Texture& texture : bind.textures) {
    texture_table.emplace_back(int(texels.size()), std::max(1, texture.width), std::max(1, texture.height),
                               0);
    for (const glm::vec4& c : texture.texels) texels.push_back(pack_rgba8(c));
    if (texture.texels.empty()) texels.push_back(pack_rgba8(glm::vec4(1)));
  }
  std::vector<glm::vec2> uvs(bind.uvs.begin(), bind.uvs.end());
  triangles_ = int(triangles.size());
  vertices_ = int(bind.vertex_count());

  try {
    const cl::Context& context = cl.context();
    const std::vector<CrowdCharacter> initial = initial_characters(crowd_);
    state_[0] = upload(context, initial, CL_MEM_READ_WRITE);
    state_[1] = device_buffer(context, initial.size() * sizeof(CrowdCharacter));
    tier_ = device_buffer(context, count_);
    list_ = device_buffer(context, count_ * 4);
    const std::size_t blocks = (count_ + CROWD_BLOCK - 1) / CROWD_BLOCK;
    block_counts_ = device_buffer(context, blocks * 8);
    totals_ = device_buffer(context, 8);
    lod_map_ = device_buffer(context, std::size_t(crowd_.lod_size) * crowd_.lod_size * 4);
    stack_v_ = upload(context, atlas.stack_v);
    atlas_ = upload(context, atlas_texels);
    opaque_ = upload(context, opaque_bits);
    cell_boxes_ = upload(context, cell_boxes);
    positions_ = upload(context, positions);
    normals_ = upload(context, normals);
    colors_ = upload(context, colors);
    uvs_ = upload(context, uvs);
    texture_table_ = upload(context, texture_table);
    texels_ = upload(context, texels);
    triangles_buffer_ = upload(context, triangles);
  } catch (const cl::Error& error) {
    throw RuntimeError("uploading the crowd: " + describe(error));
  }
}

double CrowdRenderer::bytes_per_character() const { return kBytesPerCharacter; }

CrowdFrame CrowdRenderer::frame_params() const {
  const Camera& camera = scene_.camera;
  CrowdFrame f{};
  const auto [forward, right, up] = set_camera_fields(f, camera);
  set_lighting_fields(f, scene_);
  for (int k = 0; k < 3; ++k) f.ground_color[k] = crowd_.ground_color[k];
  f.focal[0] = 0.5f * float(f.width) / tx_of(f);
  f.focal[1] = 0.5f * float(f.height) / f.tan_half_fov_y;
  const glm::vec3 ray0 =
      forward + tx_of(f) * (1.0f / f.width - 1) * right + f.tan_half_fov_y * (1 - 1.0f / f.height) * up;
  const glm::vec3 ray_dx = (2 * tx_of(f) / f.width) * right, ray_dy = -(2 * f.tan_half_fov_y / f.height) * up;
  for (int k = 0; k < 3; ++k) f.ray0[k] = ray0[k], f.ray_dx[k] = ray_dx[k], f.ray_dy[k] = ray_dy[k];
  // Inward planes: near, far, and the four sides through the eye.
  const float tx = f.tan_half_fov_y * f.aspect, ty = f.tan_half_fov_y;
  auto set_plane = [&](int k, glm::vec3 n, glm::vec3 through) {
    n = glm::normalize(n);
    for (int c = 0; c < 3; ++c) f.planes[k][c] = n[c];
    f.planes[k][3] = -glm::dot(n, through);
  };
  set_plane(0, forward, camera.position + camera.near_plane * forward);
  set_plane(1, -forward, camera.position + camera.far_plane * forward);
  set_plane(2, glm::cross(up, forward + tx * right), camera.position);  // right side
  set_plane(3, glm::cross(forward - tx * right, up), camera.position);  // left side
  set_plane(4, glm::cross(forward + ty * up, right), camera.position);  // top side
  set_plane(5, glm::cross(right, forward - ty * up), camera.position);  // bottom side
  for (int k = 0; k < 2; ++k) {
    f.area_min[k] = crowd_.area_min[k] - radius_;
    f.area_max[k] = crowd_.area_max[k] + radius_;
  }
  f.lod_size = crowd_.lod_size;
  f.threshold = crowd_.threshold;
  f.visibility = crowd_.visibility;
  f.count = tv_int(count_);
  f.center_y = center_y_;
  f.radius = radius_;
  const BillboardAtlas& atlas = assets_.atlas;
  f.slices = atlas.parameters.slices;
  f.stacks = atlas.parameters.stacks;
  f.frames = atlas.parameters.frames;
  f.cell = atlas.parameters.cell;
  f.half_width = atlas.half_width;
  f.u_scale = 1 / (2 * atlas.half_width);
  // The camera depth at which the character stands `pixels` tall on screen.
  auto depth_for_pixels = [&](float pixels) {
    return atlas.model_height * float(camera.height) / (2 * pixels * f.tan_half_fov_y);
  };
  // Taller than its cell's texels (times magnification), an impostor would show them.
  f.geometry_depth =
      crowd_.magnification > 0 ? depth_for_pixels(float(f.cell) * crowd_.magnification) : INFINITY;
  f.elevation_min = atlas.elevation_min();
  f.elevation_step = atlas.elevation_step();
  f.vertices = vertices_;
  f.triangles = triangles_;
  // Counter-clockwise seen from outside (GL's front faces) is negative area with y down.
  f.cull = assets_.closed;
  f.list_capacity = tv_int(std::max<std::size_t>(count_, 1));
  f.tint = crowd_.color;
  f.seed = crowd_.seed;
  f.ground = crowd_.ground;
  return f;
}

void CrowdRenderer::advance_to(int frame) {
  if (frame < 0) throw InputError("frame numbers start at 0, got " + std::to_string(frame));
  if (!crowd_.updates()) {
    frame_ = frame;  // a static crowd is the same at every frame
    return;
  }
  cl::CommandQueue& queue = cl_.queue();
  try {
    if (frame < frame_) {  // back to frame 0
      const std::vector<CrowdCharacter> initial = initial_characters(crowd_);
      if (!initial.empty())
        queue.enqueueWriteBuffer(state_[0], CL_TRUE, 0, initial.size() * sizeof(CrowdCharacter),
                                 initial.data());
      current_ = 0;
      frame_ = 0;
    }
    const std::size_t group = crowd_group(cl_);
    // Many frames at once: one pass advances up to kStepsPerPass of them (walkers loop over
    // them, so a pass stays short enough for a display driver's watchdog).
    constexpr int kStepsPerPass = 256;
    while (frame_ < frame) {
      const int steps = std::min(frame - frame_, kStepsPerPass);
      set_args(update_, update_params_, state_[current_], state_[1 - current_], tv_int(steps));
      run_1d(queue, update_, count_, group);
      current_ = 1 - current_;
      frame_ += steps;
    }
  } catch (const cl::Error& error) {
    throw RuntimeError("crowd update: " + describe(error));
  }
}

CrowdCounts CrowdRenderer::select(const std::vector<float>* lod_map, CrowdPassTimes* times) {
  CrowdCounts counts;
  if (count_ == 0) return last_counts_ = counts;
  const CrowdFrame f = frame_params();
  cl::CommandQueue& queue = cl_.queue();
  try {
    auto start = Clock::now();
    cl::Buffer frame_buffer = upload(cl_.context(), std::vector<CrowdFrame>{f});
    if (crowd_.tiers == 2) {
      if (lod_map) {
        queue.enqueueWriteBuffer(lod_map_, CL_TRUE, 0, lod_map->size() * 4, lod_map->data());
      } else {
        set_args(lod_, frame_buffer, lod_map_);
        queue.enqueueNDRangeKernel(lod_, cl::NullRange,
                                   cl::NDRange(round_up((f.lod_size + 7) / 8, 8), round_up(f.lod_size, 8)),
                                   cl::NDRange(8, 8));
      }
    }
    if (times) queue.finish(), times->lod_ms = ms_since(start);
    start = Clock::now();
    const std::size_t group = crowd_group(cl_);
    set_args(detail_, frame_buffer, state_[current_], lod_map_, tier_);
    run_1d(queue, detail_, (count_ + 7) / 8, group);  // eight characters per work-item
    if (times) queue.finish(), times->detail_ms = ms_since(start);
    start = Clock::now();
    const int blocks = int((count_ + CROWD_BLOCK - 1) / CROWD_BLOCK);
    const std::size_t block_group = crowd_group(cl_);
    set_args(counts_kernel_, tv_int(count_), tier_, block_counts_);
    run_1d(queue, counts_kernel_, std::size_t(blocks), block_group);
    set_args(scan_, tv_int(blocks), block_counts_, totals_);
    queue.enqueueNDRangeKernel(scan_, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
    set_args(expand_, tv_int(count_), tv_int(count_), tier_, block_counts_, list_);
    run_1d(queue, expand_, std::size_t(blocks), block_group);
    std::uint32_t totals[2];
    queue.enqueueReadBuffer(totals_, CL_TRUE, 0, 8, totals);
    if (times) times->expand_ms = ms_since(start);
    counts.impostors = totals[0];
    counts.geometry = totals[1];
  } catch (const cl::Error& error) {
    throw RuntimeError("crowd detail selection: " + describe(error));
  }
  return last_counts_ = counts;
}

void CrowdRenderer::render_into(int frame, Framebuffer& fb, CrowdPassTimes* times) {
  const Camera& camera = scene_.camera;
  const int width = camera.width, height = camera.height;
  const std::size_t pixels = std::size_t(width) * height;
  const Outputs& outputs = scene_.effects.outputs;
  const std::uint64_t bytes_per_pixel =
      8 + 16 + (outputs.depth ? 8 : 0) + (outputs.normal ? 16 : 0) + (outputs.instance_id ? 4 : 0);
  if (pixels * bytes_per_pixel > cl_.info().max_allocation ||
      2 * pixels * bytes_per_pixel > cl_.info().global_memory)
    throw InputError(scene_.file.string() + ": camera " + std::to_string(width) + "x" +
                     std::to_string(height) + ": the frame needs " + mebibytes(2 * pixels * bytes_per_pixel) +
                     ", device '" + cl_.info().name + "' has " + mebibytes(cl_.info().global_memory));
  const auto frame_start = Clock::now();
  auto start = frame_start;
  // A timed pass is waited for, so that its time is its own; untimed, the passes follow each
  // other on the queue with no round trip through the host, which waits only for the counts
  // of detail selection and of the bins, and for the frame.
  advance_to(frame);
  if (times) cl_.queue().finish(), times->update_ms = ms_since(start);
  const CrowdCounts counts = select(nullptr, times);
  CrowdFrame f = frame_params();
  f.impostor_count = tv_int(counts.impostors);
  f.geometry_count = tv_int(counts.geometry);
  if (std::uint64_t(counts.geometry) * std::uint64_t(std::max(1, triangles_)) >= CROWD_GEOMETRY_BIT)
    throw RuntimeError(std::to_string(counts.geometry) + " near characters of " + std::to_string(triangles_) +
                       " triangles exceed the visibility buffer's ids; raise crowd.lod.threshold");

  fb.width = width;
  fb.height = height;
  fb.outputs = outputs;
  fb.outputs.iterations = false;  // nothing is marched
  try {
    const cl::Context& context = cl_.context();
    cl::CommandQueue& queue = cl_.queue();
    // On a device in host memory the passes write colour and ids straight into fb's storage:
    // read-back is then a map with nothing to copy (a frame of float colour is 20 MB at
    // 1280x1024).
    const bool in_fb = cl_.info().host_unified_memory;
    if (pixels != frame_pixels_) {  // per-frame buffers, kept while the size stays
      visibility_ = device_buffer(context, pixels * 8);
      color_ = device_buffer(context, in_fb ? 16 : pixels * 16);
      depth_ = device_buffer(context, outputs.depth ? pixels * 8 : 16);
      normal_ = device_buffer(context, outputs.normal ? pixels * 16 : 16);
      instance_ = device_buffer(context, outputs.instance_id && !in_fb ? pixels * 4 : 16);
      frame_pixels_ = pixels;
      visibility_cleared_ = false;
    }
    cl::Buffer &visibility = visibility_, &depth = depth_, &normal = normal_;
    cl::Buffer color = color_, instance = instance_;
    if (in_fb) {
      fb.color.resize(pixels);
      color = cl::Buffer(context, CL_MEM_WRITE_ONLY | CL_MEM_USE_HOST_PTR, pixels * 16, fb.color.data());
      if (outputs.instance_id) {
        fb.instance_id.resize(pixels);
        instance =
            cl::Buffer(context, CL_MEM_WRITE_ONLY | CL_MEM_USE_HOST_PTR, pixels * 4, fb.instance_id.data());
      }
    }
    // The billboards' set-up leaves each impostor's view and screen rectangle (12 bytes)
    // for its tiles in the state buffer this frame's update did not write: nothing reads it
    // until the next update overwrites it.
    static_assert(sizeof(CrowdCharacter) == 3 * sizeof(tv_int));
    static_assert(sizeof(CrowdBinned) == 64, "a binned billboard is one cache line");
    cl::Buffer& views = state_[1 - current_];
    cl::Buffer frame_buffer = upload(context, std::vector<CrowdFrame>{f});
    // Each frame's shading passes clear the pixels they shade; only a new buffer, or one a
    // failed frame left behind, is cleared here.
    if (!visibility_cleared_) queue.enqueueFillBuffer(visibility, CROWD_NO_HIT, 0, pixels * 8);
    visibility_cleared_ = false;
    const std::size_t group = crowd_group(cl_);

    // Pass 5 up to the tiles: every impostor's view and rectangle, the small ones drawn into
    // the visibility buffer and the others counted into the bins of the screen tiles.
    const std::size_t tiles = std::size_t((width + CROWD_TILE - 1) / CROWD_TILE) *
                              std::size_t((height + CROWD_TILE - 1) / CROWD_TILE);
    if (tiles != tile_count_) {
      tile_counts_ = device_buffer(context, 2 * tiles * 4);
      tile_offsets_ = device_buffer(context, (2 * tiles + 2) * 4);
      tile_marks_ = device_buffer(context, tiles * 4);
      tile_count_ = tiles;
    }
    queue.enqueueFillBuffer(tile_counts_, 0u, 0, 2 * tiles * 4);
    queue.enqueueFillBuffer(tile_marks_, 0u, 0, tiles * 4);
    // Pass 6: near triangles into the visibility buffer. Every near character's projected
    // vertices at once when they fit screen_bytes (then the vertices are projected once and
    // the tiles shade geometry pixels from their ids); else batches that fit, each projected
    // again and walked again to shade.
    const std::size_t kScreenBytes = screen_bytes_;
    const std::size_t vertex_bytes = 16 * std::size_t(std::max(1, vertices_));
    const bool all_at_once = std::size_t(counts.geometry) * vertex_bytes <= kScreenBytes;
    const std::uint32_t geometry_batch =
        all_at_once ? std::max(1u, counts.geometry)
                    : std::uint32_t(std::max<std::size_t>(1, kScreenBytes / vertex_bytes));
    if (counts.geometry && screen_capacity_ < geometry_batch) {
      screen_vertices_ = device_buffer(context, std::size_t(geometry_batch) * vertex_bytes);
      screen_capacity_ = geometry_batch;
    }
    if (!screen_vertices_()) screen_vertices_ = device_buffer(context, 16);
    auto project = [&](std::uint32_t first, std::uint32_t batch) {
      set_args(geometry_vertices_, frame_buffer, state_[current_], list_, positions_, tv_int(first),
               tv_int(batch), screen_vertices_);
      run_1d(queue, geometry_vertices_,
             std::size_t(batch) * ((vertices_ + CROWD_VERTEX_RUN - 1) / CROWD_VERTEX_RUN), group);
    };
    auto walk_triangles = [&](cl::Kernel& kernel, std::uint32_t first, std::uint32_t batch, bool shade) {
      set_args(kernel, frame_buffer, state_[current_], list_, normals_, colors_, uvs_, texture_table_,
               texels_, triangles_buffer_, screen_vertices_, tv_int(first), tv_int(batch), visibility,
               tile_marks_, tv_int(shade), color, depth, normal, instance);
      if (batch && triangles_)
        queue.enqueueNDRangeKernel(
            kernel, cl::NullRange,
            cl::NDRange(round_up((triangles_ + 7) / 8, group), batch),  // eight triangles an item
            cl::NDRange(group, 1));
    };
    auto walk_batches = [&](cl::Kernel& kernel, bool shade) {
      for (std::uint32_t first = 0; first < counts.geometry; first += geometry_batch) {
        const std::uint32_t batch = std::min(geometry_batch, counts.geometry - first);
        project(first, batch);
        walk_triangles(kernel, first, batch, shade);
      }
    };
    // A timed pass's milliseconds since `since`, waited for so that they are its own.
    auto lap = [&](Clock::time_point since) {
      if (!times) return 0.0;
      queue.finish();
      return ms_since(since);
    };
    double billboards_ms = 0, geometry_ms = 0;
    if (all_at_once && counts.geometry) project(0, counts.geometry);
    // Every depth pass before any id pass (the fallback's two passes).
    for (std::size_t pass = 0; pass < billboards_.size(); ++pass) {
      auto start_pass = Clock::now();
      set_args(billboards_[pass], frame_buffer, state_[current_], list_, stack_v_, opaque_, cell_boxes_,
               views, tile_counts_, visibility, tile_marks_);
      // Eight impostors per work-item.
      run_1d(queue, billboards_[pass], (std::size_t(counts.impostors) + 7) / 8, group);
      billboards_ms += lap(start_pass);
      start_pass = Clock::now();
      if (all_at_once)
        walk_triangles(geometry_[pass], 0, counts.geometry, false);
      else
        walk_batches(geometry_[pass], false);
      geometry_ms += lap(start_pass);
    }
    // The bins: where each tile's entries and records start, then every binned billboard's
    // record and entries.
    auto start_pass = Clock::now();
    std::uint32_t totals[2] = {0, 0};  // entries, binned billboards
    set_args(bin_offsets_, tv_int(tiles), tile_counts_, tile_offsets_);
    queue.enqueueNDRangeKernel(bin_offsets_, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
    queue.enqueueReadBuffer(tile_offsets_, CL_TRUE, tiles * 4, 8, totals);
    const auto [entries, binned] = totals;
    // Each grown by an eighth more, so that it seldom grows again.
    if (entries > bin_capacity_ || !bins_()) {
      bin_capacity_ = std::max<std::uint32_t>(entries + entries / 8, 1);
      bins_ = device_buffer(context, std::size_t(bin_capacity_) * 4);
      // The tiles read the rectangles eight at a time, past a bin's end into the next (or here).
      bin_rects_ = device_buffer(context, (std::size_t(bin_capacity_) + 8) * 8);
    }
    if (binned > binned_capacity_ || !binned_()) {
      binned_capacity_ = std::max<std::uint32_t>(binned + binned / 8, 1);
      binned_ = device_buffer(context, std::size_t(binned_capacity_) * sizeof(CrowdBinned));
    }
    if (entries) {
      set_args(bin_fill_, frame_buffer, state_[current_], list_, views, stack_v_, tile_offsets_, tile_counts_,
               binned_, bins_, bin_rects_);
      run_1d(queue, bin_fill_, counts.impostors, group);
    }
    billboards_ms += lap(start_pass);
    bin_entries_ = entries;
    binned_count_ = binned;

    // The tiles: billboards rasterized, and every pixel shaded.
    start_pass = Clock::now();
    set_args(tiles_, frame_buffer, state_[current_], list_, normals_, colors_, uvs_, texture_table_, texels_,
             triangles_buffer_, screen_vertices_, views, tile_offsets_, binned_, bins_, bin_rects_, stack_v_,
             atlas_, opaque_, visibility, tile_marks_, tv_int(all_at_once), color, depth, normal, instance);
    // A block of 8 x 8 pixels per item, a work-group per row of blocks across a tile: its items
    // share the tile's bins. Not the whole tile: a CPU driver running a group's items in turn
    // keeps every item's private arrays at once, and 16 blocks' (40 KB) overflowed the L1
    // cache (perf, tile pass at 64K 23.1 -> 19.8 CPU ms a frame).
    constexpr int kBlocksPerTile = CROWD_TILE / 8;
    queue.enqueueNDRangeKernel(tiles_, cl::NullRange,
                               cl::NDRange(round_up((width + 7) / 8, kBlocksPerTile), (height + 7) / 8),
                               cl::NDRange(kBlocksPerTile, 1));
    const double tiles_ms = lap(start_pass);
    if (!all_at_once) {  // the near triangles that did not fit shade the pixels they won
      start_pass = Clock::now();
      walk_batches(geometry_[0], true);
      geometry_ms += lap(start_pass);
    }
    geometry_batches_ =
        all_at_once ? (counts.geometry ? 1 : 0) : (counts.geometry + geometry_batch - 1) / geometry_batch;
    if (times)
      times->billboards_ms = billboards_ms, times->geometry_ms = geometry_ms, times->tiles_ms = tiles_ms;
    start_pass = Clock::now();
    read_frame(queue, DeviceFrame{&color, &depth, &normal, nullptr, &instance}, fb);
    visibility_cleared_ = true;
    if (times) times->read_ms = ms_since(start_pass), times->total_ms = ms_since(frame_start);
  } catch (const cl::Error& error) {
    throw RuntimeError("rendering the crowd of " + scene_.file.string() + ": " + describe(error));
  }
}

std::vector<CrowdCharacter> CrowdRenderer::characters() {
  std::vector<CrowdCharacter> out(count_);
  if (count_)
    cl_.queue().enqueueReadBuffer(state_[current_], CL_TRUE, 0, count_ * sizeof(CrowdCharacter), out.data());
  return out;
}

std::vector<float> CrowdRenderer::lod_map() {
  std::vector<float> out(std::size_t(crowd_.lod_size) * crowd_.lod_size);
  cl_.queue().enqueueReadBuffer(lod_map_, CL_TRUE, 0, out.size() * 4, out.data());
  return out;
}

std::vector<std::uint8_t> CrowdRenderer::tiers() {
  std::vector<std::uint8_t> out(count_);
  if (count_) cl_.queue().enqueueReadBuffer(tier_, CL_TRUE, 0, count_, out.data());
  return out;
}

std::vector<std::int32_t> CrowdRenderer::list() {
  std::vector<std::int32_t> out(count_);
  if (count_) cl_.queue().enqueueReadBuffer(list_, CL_TRUE, 0, count_ * 4, out.data());
  return out;
}

std::vector<glm::ivec2> CrowdRenderer::probe_views(const std::vector<glm::vec3>& directions) {
  std::vector<glm::vec4> in;
  for (const glm::vec3& d : directions) in.emplace_back(d, 0.0f);
  std::vector<glm::ivec2> out(directions.size());
  if (directions.empty()) return out;
  cl::Buffer input = upload(cl_.context(), in), output = device_buffer(cl_.context(), out.size() * 8);
  const cl::Buffer frame =
      upload(cl_.context(), std::vector<CrowdFrame>{frame_params()});  // alive until read
  set_args(probe_, frame, input, output, tv_int(in.size()));
  run_1d(cl_.queue(), probe_, (in.size() + 7) / 8, crowd_group(cl_));  // eight per work-item
  cl_.queue().enqueueReadBuffer(output, CL_TRUE, 0, out.size() * 8, out.data());
  return out;
}

}  // namespace triview
