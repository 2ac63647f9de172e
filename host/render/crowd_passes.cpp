#include "host/render/crowd_passes.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "host/cl/cl_error.hpp"
#include "host/cl/device_buffers.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"
#include "host/scene/frame_fields.hpp"
// After crowd_passes.hpp, which declares tv_uint.
#include "common/crossfade.h"

namespace triview {
namespace {

// Bytes per character of the per-character buffers: two states, the tier, the shared list
// (twice over where characters crossfade: in both lists), and the block counts of the prefix
// sum.
constexpr double kStateBytes = sizeof(CrowdCharacter);
constexpr double kBytesPerCharacter = 2 * kStateBytes + 1 + 4 + 12.0 / CROWD_BLOCK;
constexpr double kFadingListBytes = 4;  // the second list entry a crossfading crowd has room for

float tx_of(const CrowdFrame& f) { return f.tan_half_fov_y * f.aspect; }

float uniform01(std::uint32_t h) { return float(h >> 8) / float(1 << 24); }

}  // namespace

std::size_t crowd_group(const ClContext& cl) { return std::size_t(cl.parameters().pass_group); }

std::vector<CrowdCharacter> CrowdPasses::initial_characters(const CrowdSpec& crowd) {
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

CrowdUpdateParams CrowdPasses::update_params(const CrowdSpec& crowd, const BillboardAtlas& atlas) {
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
  p.subnormal_probe = std::ldexp(1.0f, -140);
  return p;
}

CrowdPasses::CrowdPasses(ClContext& cl, const Scene& scene, CrowdAssets assets)
    : cl_(cl),
      scene_(scene),
      crowd_(*scene.crowd),
      assets_(std::move(assets)),
      count_(std::size_t(crowd_.count)),
      list_capacity_(std::max<std::size_t>(count_, 1) * (crowd_fade_band(scene) > 0 ? 2 : 1)),
      fade_band_(crowd_fade_band(scene)) {
  const DeviceInfo& info = cl.info();
  // Refuse a crowd the device cannot hold before allocating any of it.
  const double needed = bytes_per_character() * double(count_);
  if (needed > double(info.global_memory) / 2 || kStateBytes * double(count_) > double(info.max_allocation))
    throw InputError(scene_.file.string() + ": crowd.count: " + std::to_string(count_) + " characters need " +
                     mebibytes(std::uint64_t(needed)) + " (" +
                     std::to_string(bytes_per_character()).substr(0, 5) + " B each); device '" + info.name +
                     "' has " + mebibytes(info.global_memory) + " (" + mebibytes(info.max_allocation) +
                     " per buffer), of which a crowd may use half");
  if (list_capacity_ > std::size_t(INT32_MAX))  // the kernels index the list with int
    throw InputError(scene_.file.string() + ": crowd.count: " + std::to_string(count_) +
                     " characters that may crossfade (effects.crossfade) need a list of twice as many "
                     "entries, more than 2^31 - 1");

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
  // Scaled characters: the farthest a sphere of radius s r about (0, s center_y, 0) reaches
  // from the unscaled centre, over the range (largest at its ends).
  reach_ = radius_;
  if (crowd_.scaled())
    for (const float s : {crowd_.scale[0], crowd_.scale[1]})
      reach_ = std::max(reach_, s * radius_ + std::abs(s - 1) * std::abs(center_y_));
  const Mesh& bind = assets_.poses.front();
  triangles_ = int(bind.triangle_count());
  vertices_ = int(bind.vertex_count());

  const bool two_tiers = crowd_.tiers == 2;
  animated_ = assets_.animated && update_params_.animate;
  if (!crowd_.updates())
    skipped_.push_back("update: static crowd (behavior stand, animate false)");
  else if (!crowd_.moves())
    skipped_.push_back("movement: behavior stand (the update pass only advances the animation)");
  if (!animated_) skipped_.push_back("animation sampling: not animated (one frame)");
  if (!two_tiers) skipped_.push_back("LOD map and geometry: one tier (impostors only)");

  BuildOptions lod;
  lod.define("LOD_MAP", two_tiers ? 1 : 0)
      .define("CROWD_SCALE", crowd_.scaled() ? 1 : 0)
      .define("CROSSFADE", fade_band_ > 0 ? 1 : 0);
  update_ = cl.kernel("crowd/crowd_update.cl", "crowd_update");
  lod_ = cl.kernel("crowd/crowd_lod.cl", "crowd_lod_map", lod);
  detail_ = cl.kernel("crowd/crowd_lod.cl", "crowd_detail", lod);
  counts_kernel_ = cl.kernel("crowd/crowd_compact.cl", "crowd_block_counts");
  scan_ = cl.kernel("crowd/crowd_compact.cl", "crowd_scan_blocks");
  expand_ = cl.kernel("crowd/crowd_compact.cl", "crowd_expand");
  variant_ = "lod " + lod.str();

  try {
    const cl::Context& context = cl.context();
    const std::vector<CrowdCharacter> initial = initial_characters(crowd_);
    state_[0] = upload(context, initial, CL_MEM_READ_WRITE);
    state_[1] = device_buffer(context, initial.size() * sizeof(CrowdCharacter));
    tier_ = device_buffer(context, count_);
    list_ = device_buffer(context, list_capacity_ * 4);
    const std::size_t blocks = (count_ + CROWD_BLOCK - 1) / CROWD_BLOCK;
    block_counts_ = device_buffer(context, std::max<std::size_t>(blocks, 1) * 12);
    totals_ = device_buffer(context, 12);
    lod_map_ = device_buffer(context, std::size_t(crowd_.lod_size) * crowd_.lod_size * 4);
  } catch (const cl::Error& error) {
    throw RuntimeError("uploading the crowd: " + describe(error));
  }
}

double CrowdPasses::bytes_per_character() const {
  return kBytesPerCharacter + (fade_band_ > 0 ? kFadingListBytes : 0);
}

std::string CrowdPasses::counts_line() const {
  const CrowdCounts c = last_counts_;
  std::string line = "crowd       " + std::to_string(crowd_.count) + " characters, " +
                     std::to_string(c.impostors) + " impostors, " + std::to_string(c.geometry) +
                     " geometry (" + std::to_string(triangles_) + " triangles each), ";
  if (fade_band_ > 0) line += std::to_string(c.fading) + " of them crossfading (in both), ";
  return line + std::to_string(std::int64_t(crowd_.count) - c.impostors - c.geometry + c.fading) + " culled";
}

CrowdFrame CrowdPasses::frame_params(const Camera& camera) const {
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
    f.area_min[k] = crowd_.area_min[k] - reach_;
    f.area_max[k] = crowd_.area_max[k] + reach_;
  }
  f.lod_size = crowd_.lod_size;
  f.threshold = crowd_.threshold;
  f.visibility = crowd_.visibility;
  f.count = tv_int(count_);
  f.center_y = center_y_;
  f.radius = reach_;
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
  f.list_capacity = tv_int(list_capacity_);
  f.fade_band = fade_band_;
  f.frame_index = frame_;
  f.tint = crowd_.color;
  f.seed = crowd_.seed;
  f.ground = crowd_.ground;
  f.scale_min = crowd_.scale[0];
  f.scale_range = crowd_.scale[1] - crowd_.scale[0];
  return f;
}

void CrowdPasses::advance_to(int frame) {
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
    // Any number of frames in one pass: its time per character does not grow with them
    // (crowd_walk.h), so a far frame costs what a near one does and queues one command.
    if (frame_ < frame) {
      set_args(update_, update_params_, state_[current_], state_[1 - current_], tv_int(frame - frame_));
      run_1d(queue, update_, count_, crowd_group(cl_));
      current_ = 1 - current_;
      frame_ = frame;
    }
  } catch (const cl::Error& error) {
    throw RuntimeError("crowd update: " + describe(error));
  }
}

CrowdCounts CrowdPasses::select(const Camera& camera, const std::vector<float>* lod_map, PassTimes* times) {
  CrowdCounts counts;
  if (count_ == 0) {
    if (times)
      for (const char* pass : {"2 LOD map", "3 detail", "4 expansion"}) times->push_back({pass, 0.0, ""});
    return last_counts_ = counts;
  }
  const CrowdFrame f = frame_params(camera);
  cl::CommandQueue& queue = cl_.queue();
  try {
    auto start = Clock::now();
    cl::Buffer frame_buffer = upload(cl_.context(), std::vector<CrowdFrame>{f});
    if (crowd_.tiers == 2) {
      if (lod_map) {
        queue.enqueueWriteBuffer(lod_map_, CL_TRUE, 0, lod_map->size() * 4, lod_map->data());
      } else {
        set_args(lod_, frame_buffer, lod_map_);
        const std::size_t side = std::size_t(cl_.parameters().lod_group);  // eight texels an item
        queue.enqueueNDRangeKernel(
            lod_, cl::NullRange,
            cl::NDRange(round_up((f.lod_size + 7) / 8, side), round_up(f.lod_size, side)),
            cl::NDRange(side, side));
      }
    }
    if (times)
      queue.finish(), times->push_back({"2 LOD map", ms_since(start), crowd_.tiers == 2 ? "" : "skipped"});
    start = Clock::now();
    const std::size_t group = crowd_group(cl_);
    set_args(detail_, frame_buffer, state_[current_], lod_map_, tier_);
    run_1d(queue, detail_, (count_ + 7) / 8, group);  // eight characters per work-item
    if (times) queue.finish(), times->push_back({"3 detail", ms_since(start), ""});
    start = Clock::now();
    const int blocks = int((count_ + CROWD_BLOCK - 1) / CROWD_BLOCK);
    const std::size_t block_group = crowd_group(cl_);
    set_args(counts_kernel_, tv_int(count_), tier_, block_counts_);
    run_1d(queue, counts_kernel_, std::size_t(blocks), block_group);
    set_args(scan_, tv_int(blocks), block_counts_, totals_);
    queue.enqueueNDRangeKernel(scan_, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
    set_args(expand_, tv_int(count_), tv_int(list_capacity_), tier_, block_counts_, list_);
    run_1d(queue, expand_, std::size_t(blocks), block_group);
    std::uint32_t totals[3];
    queue.enqueueReadBuffer(totals_, CL_TRUE, 0, 12, totals);
    if (times) times->push_back({"4 expansion", ms_since(start), ""});
    counts.impostors = totals[0];
    counts.geometry = totals[1];
    counts.fading = totals[2];
  } catch (const cl::Error& error) {
    throw RuntimeError("crowd detail selection: " + describe(error));
  }
  return last_counts_ = counts;
}

std::vector<CrowdCharacter> CrowdPasses::characters() {
  std::vector<CrowdCharacter> out(count_);
  if (count_)
    cl_.queue().enqueueReadBuffer(state_[current_], CL_TRUE, 0, count_ * sizeof(CrowdCharacter), out.data());
  return out;
}

void CrowdPasses::fill_lod(Framebuffer& fb) {
  const std::vector<std::uint8_t> tier = tiers();
  triview::fill_lod(fb, [&](std::int32_t id, int x, int y) {
    const std::uint8_t byte = tier[std::size_t(id)];
    const bool geometry =
        TRIVIEW_TIER_OF(byte) == CROWD_TIER_CROSSFADE
            ? !tv_fade_far(tv_uint(x), tv_uint(y), tv_uint(id), tv_uint(frame_), TRIVIEW_FADE_SHARE(byte))
            : TRIVIEW_TIER_OF(byte) == CROWD_TIER_GEOMETRY;
    return geometry ? TRIVIEW_TIER_GEOMETRY : TRIVIEW_TIER_BILLBOARD;
  });
}

std::vector<float> CrowdPasses::lod_map() {
  std::vector<float> out(std::size_t(crowd_.lod_size) * crowd_.lod_size);
  cl_.queue().enqueueReadBuffer(lod_map_, CL_TRUE, 0, out.size() * 4, out.data());
  return out;
}

std::vector<std::uint8_t> CrowdPasses::tiers() {
  std::vector<std::uint8_t> out(count_);
  if (count_) cl_.queue().enqueueReadBuffer(tier_, CL_TRUE, 0, count_, out.data());
  return out;
}

std::vector<std::int32_t> CrowdPasses::list() {
  std::vector<std::int32_t> out(list_capacity_);
  cl_.queue().enqueueReadBuffer(list_, CL_TRUE, 0, list_capacity_ * 4, out.data());
  return out;
}

}  // namespace triview
