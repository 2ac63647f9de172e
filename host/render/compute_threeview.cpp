#include "host/render/compute_threeview.hpp"

#include <algorithm>
#include <cmath>

#include "host/cl/cl_error.hpp"
#include "host/cl/device_buffers.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"
#include "host/render/frame_readback.hpp"
#include "host/scene/frame_fields.hpp"
#include "threeview/trace_shared.h"

namespace triview {

ComputeThreeView::ComputeThreeView(ClContext& cl, const Scene& scene, const TraceAssets& assets,
                                   const std::vector<std::pair<std::string, long long>>& extra_defines)
    : cl_(cl), scene_(scene), outputs_(scene.effects.outputs) {
  if (assets.impostors.size() != scene_.objects.size())
    throw RuntimeError("one impostor per scene object expected");
  const SceneInstances instances = scene_instances(scene_);
  instance_count_ = instances.instances.size();
  placement_count_ = instances.placements.size();
  if (scene_.lod.billboard_below > 0)
    for (std::size_t o = 0; o < scene_.objects.size(); ++o)
      if (assets.impostors[o].billboard < 0) without_billboard_.push_back(scene_.objects[o].name);

  BuildOptions options;
  options.define("TECHNIQUE", assets.technique)
      .define("SHADING", int(scene_.effects.shading))
      .define("TEXTURE", scene_.effects.texture ? 1 : 0)
      .define("OUT_DEPTH", outputs_.depth ? 1 : 0)
      .define("OUT_NORMAL", outputs_.normal ? 1 : 0)
      .define("OUT_ITERATIONS", outputs_.iterations ? 1 : 0)
      .define("OUT_INSTANCE", outputs_.instance_id ? 1 : 0);
  for (const auto& [name, value] : extra_defines) options.define(name, value);
  variant_ = options.str();
  trace_ = cl.kernel("threeview/threeview_trace.cl", "threeview_trace", options);
  bounds_ = cl.kernel("threeview/threeview_bins.cl", "threeview_instance_bounds");
  bin_offsets_ = cl.kernel("threeview/threeview_bins.cl", "threeview_bin_offsets");
  bin_fill_ = cl.kernel("threeview/threeview_bins.cl", "threeview_bin_fill");
  bin_sort_ = cl.kernel("threeview/threeview_bins.cl", "threeview_bin_sort");
  try {
    const cl::Context& context = cl.context();
    impostor_buffer_ = upload(context, assets.impostors);
    instance_buffer_ = upload(context, instances.instances);
    placement_buffer_ = upload(context, instances.placements);
    texels_ = upload(context, assets.texels);
    attributes_ = upload(context, assets.attributes);
    billboards_ = upload(context, assets.billboards);
    billboard_texels_ = upload(context, assets.billboard_texels);
    billboard_cells_ = upload(context, assets.billboard_cells);
    rects_ = device_buffer(context, instance_count_ * 8);
    depths_ = device_buffer(context, instance_count_ * 4);
    tiers_ = device_buffer(context, instance_count_);
    tier_counts_ = device_buffer(context, TRIVIEW_TIERS * 4);
    // Per instance the atlas cell it shows this frame, where some object has a billboard tier.
    has_billboards_ = !assets.billboards.empty();
    views_ = device_buffer(context, has_billboards_ ? instance_count_ * 2 : 16);
  } catch (const cl::Error& error) {
    throw RuntimeError("uploading the scene: " + triview::describe(error));
  }
}

TraceLod ComputeThreeView::lod_params() const {
  const Camera& camera = scene_.camera;
  TraceLod lod{};
  set_camera_fields(lod, camera);
  const int tile_side = tile();
  lod.tile_size = tile_side;
  lod.tiles_x = (camera.width + tile_side - 1) / tile_side;
  lod.tiles_y = (camera.height + tile_side - 1) / tile_side;
  lod.count = tv_int(instance_count_);
  lod.focal = float(camera.height) / (2 * lod.tan_half_fov_y);
  lod.splat_below = scene_.lod.splat_below;
  lod.splats = scene_.lod.splats ? 1 : 0;
  lod.billboard_below = scene_.lod.billboard_below;
  return lod;
}

void ComputeThreeView::bin(const TraceLod& lod) {
  const cl::Context& context = cl_.context();
  cl::CommandQueue& queue = cl_.queue();
  const std::size_t tiles = std::size_t(lod.tiles_x) * lod.tiles_y;
  if (tiles != tile_count_) {
    tile_counts_ = device_buffer(context, tiles * 4);
    tile_offsets_ = device_buffer(context, (tiles + 1) * 4);
    tile_count_ = tiles;
  }
  queue.enqueueFillBuffer(tile_counts_, 0u, 0, tiles * 4);
  queue.enqueueFillBuffer(tier_counts_, 0u, 0, TRIVIEW_TIERS * 4);
  // One work-group size whatever the count: a driver that specializes kernels per size (PoCL
  // does) then builds each pass once.
  const std::size_t group = std::size_t(cl_.parameters().pass_group);
  set_args(bounds_, lod, instance_buffer_, placement_buffer_, impostor_buffer_, billboards_, billboard_cells_,
           views_, rects_, depths_, tiers_, tile_counts_, tier_counts_);
  run_1d(queue, bounds_, instance_count_, group);
  set_args(bin_offsets_, tv_int(tiles), tile_counts_, tile_offsets_);
  queue.enqueueNDRangeKernel(bin_offsets_, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
  // The two totals the host needs: the entries, to size their buffers, and the tiers.
  std::uint32_t entries = 0;
  queue.enqueueReadBuffer(tile_offsets_, CL_FALSE, tiles * 4, 4, &entries);
  queue.enqueueReadBuffer(tier_counts_, CL_TRUE, 0, sizeof(tier_counts_host_), tier_counts_host_.data());
  if (entries > entry_capacity_ || !entry_items_()) {
    entry_capacity_ = std::max<std::uint32_t>(entries + entries / 8, 1);  // seldom grown again
    entry_items_ = device_buffer(context, std::size_t(entry_capacity_) * 4);
    entry_depths_ = device_buffer(context, std::size_t(entry_capacity_) * 4);
    entry_rects_ = device_buffer(context, std::size_t(entry_capacity_) * 8);
  }
  set_args(bin_fill_, lod, rects_, depths_, tiers_, tile_offsets_, tile_counts_, entry_items_, entry_depths_,
           entry_rects_);
  run_1d(queue, bin_fill_, instance_count_, group);
  set_args(bin_sort_, tv_int(tiles), tile_offsets_, entry_items_, entry_depths_, entry_rects_);
  run_1d(queue, bin_sort_, tiles, group);
  entries_ = entries;
}

void ComputeThreeView::render(int, Framebuffer& fb, PassTimes* times) {
  const Camera& camera = scene_.camera;
  const int width = camera.width, height = camera.height;
  const std::size_t pixels = std::size_t(width) * height;
  // Colour, then depth pair, normal, iterations, instance id as asked; device and host both.
  const std::uint64_t bytes_per_pixel = 16 + (outputs_.depth ? 8 : 0) + (outputs_.normal ? 16 : 0) +
                                        (outputs_.iterations ? 4 : 0) + (outputs_.instance_id ? 4 : 0);
  if (pixels * bytes_per_pixel > cl_.info().max_allocation ||
      2 * pixels * bytes_per_pixel > cl_.info().global_memory)
    throw InputError(scene_.file.string() + ": camera " + std::to_string(width) + "x" +
                     std::to_string(height) + ": the frame needs " + mebibytes(2 * pixels * bytes_per_pixel) +
                     ", device '" + cl_.info().name + "' has " + mebibytes(cl_.info().global_memory) + " (" +
                     mebibytes(cl_.info().max_allocation) + " per buffer)");
  fb.width = width;
  fb.height = height;
  fb.outputs = outputs_;
  try {
    const cl::Context& context = cl_.context();
    cl::CommandQueue& queue = cl_.queue();
    auto start = Clock::now();
    const TraceLod lod = lod_params();
    bin(lod);
    if (times) queue.finish();
    const double bin_ms = ms_since(start);

    TraceFrame frame{};
    set_camera_fields(frame, camera);
    set_lighting_fields(frame, scene_);
    frame.max_iterations = scene_.render.max_iterations;
    frame.min_step = scene_.render.min_step;
    frame.mode = tv_int(scene_.render.mode);
    frame.linear_steps = scene_.render.linear_steps;
    frame.binary_steps = scene_.render.binary_steps;
    frame.tile_size = lod.tile_size;
    frame.tiles_x = lod.tiles_x;
    auto output = [&](bool wanted, std::size_t bytes_per_pixel) {
      return cl::Buffer(context, CL_MEM_WRITE_ONLY, wanted ? pixels * bytes_per_pixel : 16);
    };
    cl::Buffer color = output(true, 16), depth = output(outputs_.depth, 8),
               normal = output(outputs_.normal, 16), iterations = output(outputs_.iterations, 4),
               instance = output(outputs_.instance_id, 4);
    set_args(trace_, frame, impostor_buffer_, instance_buffer_, placement_buffer_, tile_offsets_,
             entry_items_, entry_depths_, entry_rects_, views_, billboards_, billboard_cells_,
             billboard_texels_, texels_, attributes_, color, depth, normal, iterations, instance);
    start = Clock::now();
    const std::size_t group_x = std::size_t(cl_.parameters().trace_group_x),
                      group_y = std::size_t(cl_.parameters().trace_group_y);
    queue.enqueueNDRangeKernel(trace_, cl::NullRange,
                               cl::NDRange(round_up(width, group_x), round_up(height, group_y)),
                               cl::NDRange(group_x, group_y));
    queue.finish();
    const double trace_ms = ms_since(start);

    start = Clock::now();
    read_frame(queue, DeviceFrame{&color, &depth, &normal, &iterations, &instance}, fb);
    if (outputs_.lod) {  // the tier each instance was drawn in this frame, by its id
      std::vector<std::uint8_t> tier(instance_count_);
      if (instance_count_) queue.enqueueReadBuffer(tiers_, CL_TRUE, 0, instance_count_, tier.data());
      fill_lod(fb, [&](std::int32_t id) { return tier[std::size_t(id)]; });
    }
    if (times)
      *times = {{"bin", bin_ms, "level of detail, tile bins"},
                {"trace", trace_ms, ""},
                {"read", ms_since(start), ""}};
  } catch (const cl::Error& error) {
    throw RuntimeError("tracing " + scene_.file.string() + ": " + triview::describe(error));
  }
}

std::vector<std::string> ComputeThreeView::summary() const {
  const auto& c = tier_counts_host_;
  std::vector<std::string> lines = {
      "objects     " + std::to_string(instance_count_) +
          " instances: " + std::to_string(c[TRIVIEW_TIER_THREEVIEW]) + " 3-view, " +
          std::to_string(c[TRIVIEW_TIER_BILLBOARD]) + " billboard, " + std::to_string(c[TRIVIEW_TIER_SPLAT]) +
          " splat, " + std::to_string(c[TRIVIEW_TIER_CULLED]) + " culled",
      "bins        " + std::to_string(entries_) + " entries in " + std::to_string(tile_count_) +
          " tiles of " + std::to_string(tile()) + "x" + std::to_string(tile()),
      // The instance (where it stands, which placement) and what each frame keeps of it:
      // rectangle, depth, tier, and the atlas cell where some object has a billboard tier.
      "memory      " + std::to_string(sizeof(TraceInstance) + 8 + 4 + 1 + (has_billboards_ ? 2 : 0)) +
          " B per instance (" + std::to_string(sizeof(TraceInstance)) + " its position and placement), " +
          std::to_string(placement_count_) + (placement_count_ == 1 ? " placement" : " placements") + " of " +
          std::to_string(sizeof(TracePlacement)) + " B"};
  for (const std::string& name : without_billboard_)
    lines.push_back("object      '" + name +
                    "' has no mesh, so no billboard tier: 3-view down to the splats");
  return lines;
}

ComputeThreeView::Tiers ComputeThreeView::tiers() {
  Tiers out;
  out.tier.resize(instance_count_);
  out.rect.resize(instance_count_);
  out.depth.resize(instance_count_);
  if (instance_count_ == 0) return out;
  bin(lod_params());
  cl::CommandQueue& queue = cl_.queue();
  queue.enqueueReadBuffer(tiers_, CL_TRUE, 0, instance_count_, out.tier.data());
  std::vector<std::int16_t> rects(4 * instance_count_);  // short4 on the device
  queue.enqueueReadBuffer(rects_, CL_TRUE, 0, rects.size() * 2, rects.data());
  for (std::size_t i = 0; i < instance_count_; ++i)
    out.rect[i] = glm::ivec4(rects[4 * i], rects[4 * i + 1], rects[4 * i + 2], rects[4 * i + 3]);
  queue.enqueueReadBuffer(depths_, CL_TRUE, 0, instance_count_ * 4, out.depth.data());
  return out;
}

ComputeThreeView::Bins ComputeThreeView::bins() {
  Bins out;
  bin(lod_params());
  cl::CommandQueue& queue = cl_.queue();
  out.offsets.resize(tile_count_ + 1);
  queue.enqueueReadBuffer(tile_offsets_, CL_TRUE, 0, out.offsets.size() * 4, out.offsets.data());
  out.items.resize(entries_);
  out.depths.resize(entries_);
  if (entries_) {
    queue.enqueueReadBuffer(entry_items_, CL_TRUE, 0, entries_ * 4, out.items.data());
    queue.enqueueReadBuffer(entry_depths_, CL_TRUE, 0, entries_ * 4, out.depths.data());
  }
  return out;
}

}  // namespace triview
