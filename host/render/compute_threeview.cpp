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
    : cl_(cl), scene_(scene), outputs_(scene.effects.outputs), lod_(cl, scene, assets) {
  BuildOptions options;
  options.define("TECHNIQUE", assets.technique)
      .define("SHADING", int(scene_.effects.shading))
      .define("TEXTURE", scene_.effects.texture ? 1 : 0)
      .define("OUT_DEPTH", outputs_.depth ? 1 : 0)
      .define("OUT_NORMAL", outputs_.normal ? 1 : 0)
      .define("OUT_ITERATIONS", outputs_.iterations ? 1 : 0)
      .define("OUT_INSTANCE", outputs_.instance_id ? 1 : 0)
      .define("CROSSFADE", objects_fade_band(scene_) > 0 ? 1 : 0)
      .define("OCCLUSION", scene_.effects.occlusion ? 1 : 0);
  for (const auto& [name, value] : extra_defines) options.define(name, value);
  variant_ = options.str();
  trace_ = cl.kernel("threeview/threeview_trace.cl", "threeview_trace", options);
  bin_offsets_ = cl.kernel("threeview/threeview_bins.cl", "threeview_bin_offsets");
  bin_fill_ = cl.kernel("threeview/threeview_bins.cl", "threeview_bin_fill");
  bin_sort_ = cl.kernel("threeview/threeview_bins.cl", "threeview_bin_sort");
  try {
    const cl::Context& context = cl.context();
    texels_ = upload(context, assets.texels);
    attributes_ = upload(context, assets.attributes);
    billboard_texels_ = upload(context, assets.billboard_texels);
  } catch (const cl::Error& error) {
    throw RuntimeError("uploading the scene: " + triview::describe(error));
  }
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
  lod_.select(lod, tile_counts_);
  set_args(bin_offsets_, tv_int(tiles), tile_counts_, tile_offsets_);
  queue.enqueueNDRangeKernel(bin_offsets_, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
  // The two totals the host needs: the entries, to size their buffers, and the tiers.
  std::uint32_t entries = 0;
  queue.enqueueReadBuffer(tile_offsets_, CL_FALSE, tiles * 4, 4, &entries);
  lod_.read_tier_counts(true);
  if (entries > entry_capacity_ || !entry_items_()) {
    entry_capacity_ = std::max<std::uint32_t>(entries + entries / 8, 1);  // seldom grown again
    entry_items_ = device_buffer(context, std::size_t(entry_capacity_) * 4);
    entry_depths_ = device_buffer(context, std::size_t(entry_capacity_) * 4);
    entry_rects_ = device_buffer(context, std::size_t(entry_capacity_) * 8);
  }
  const std::size_t group = std::size_t(cl_.parameters().pass_group);
  set_args(bin_fill_, lod, lod_.rects, lod_.depths, lod_.tiers, tile_offsets_, tile_counts_, entry_items_,
           entry_depths_, entry_rects_);
  run_1d(queue, bin_fill_, lod_.instance_count(), group);
  set_args(bin_sort_, tv_int(tiles), tile_offsets_, entry_items_, entry_depths_, entry_rects_);
  run_1d(queue, bin_sort_, tiles, group);
  entries_ = entries;
}

void ComputeThreeView::render(int frame_index, Framebuffer& fb, PassTimes* times) {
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
    const TraceLod lod = lod_.params(camera, tile());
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
    frame.frame_index = frame_index;
    auto output = [&](bool wanted, std::size_t bytes_per_pixel) {
      return cl::Buffer(context, CL_MEM_WRITE_ONLY, wanted ? pixels * bytes_per_pixel : 16);
    };
    cl::Buffer color = output(true, 16), depth = output(outputs_.depth, 8),
               normal = output(outputs_.normal, 16), iterations = output(outputs_.iterations, 4),
               instance = output(outputs_.instance_id, 4);
    set_args(trace_, frame, lod_.impostors, lod_.instances, lod_.placements, tile_offsets_, entry_items_,
             entry_depths_, entry_rects_, lod_.tiers, lod_.views, lod_.billboards, lod_.billboard_cells,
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
    const double read_ms = ms_since(start);
    start = Clock::now();
    if (outputs_.lod) {  // the tier each instance was drawn in this frame, by its id
      std::vector<std::uint8_t> tier;
      lod_.read_tiers(tier);
      fill_lod(fb, [&](std::int32_t id, int x, int y) {
        return ObjectLod::pixel_tier(tier[std::size_t(id)], id, x, y, frame_index);
      });
    }
    if (times)
      *times = {
          {"bin", bin_ms, "level of detail, tile bins"}, {"trace", trace_ms, ""}, {"read", read_ms, ""}};
    if (times && outputs_.lod)
      times->push_back({"lod output", ms_since(start), "each pixel's tier, from its id"});
  } catch (const cl::Error& error) {
    throw RuntimeError("tracing " + scene_.file.string() + ": " + triview::describe(error));
  }
}

std::vector<std::string> ComputeThreeView::summary() const {
  std::vector<std::string> lines = lod_.summary();
  lines.insert(lines.begin() + 1, "bins        " + std::to_string(entries_) + " entries in " +
                                      std::to_string(tile_count_) + " tiles of " + std::to_string(tile()) +
                                      "x" + std::to_string(tile()));
  return lines;
}

ComputeThreeView::Tiers ComputeThreeView::tiers() {
  Tiers out;
  const std::size_t instance_count = lod_.instance_count();
  out.tier.resize(instance_count);
  out.rect.resize(instance_count);
  out.depth.resize(instance_count);
  if (instance_count == 0) return out;
  bin(lod_.params(scene_.camera, tile()));
  cl::CommandQueue& queue = cl_.queue();
  queue.enqueueReadBuffer(lod_.tiers, CL_TRUE, 0, instance_count, out.tier.data());
  std::vector<std::int16_t> rects(4 * instance_count);  // short4 on the device
  queue.enqueueReadBuffer(lod_.rects, CL_TRUE, 0, rects.size() * 2, rects.data());
  for (std::size_t i = 0; i < instance_count; ++i)
    out.rect[i] = glm::ivec4(rects[4 * i], rects[4 * i + 1], rects[4 * i + 2], rects[4 * i + 3]);
  queue.enqueueReadBuffer(lod_.depths, CL_TRUE, 0, instance_count * 4, out.depth.data());
  return out;
}

ComputeThreeView::Bins ComputeThreeView::bins() {
  Bins out;
  bin(lod_.params(scene_.camera, tile()));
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
