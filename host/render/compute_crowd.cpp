#include "host/render/compute_crowd.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>

#include "host/cl/cl_error.hpp"
#include "host/cl/device_buffers.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"
#include "host/render/crowd_device_assets.hpp"
#include "host/render/frame_readback.hpp"

namespace triview {

ComputeCrowd::ComputeCrowd(ClContext& cl, const Scene& scene, CrowdAssets assets, Options options)
    : ComputeCrowd(cl, scene, std::make_shared<CrowdPasses>(cl, scene, std::move(assets)), options) {}

ComputeCrowd::ComputeCrowd(ClContext& cl, const Scene& scene, std::shared_ptr<CrowdPasses> passes,
                           Options options)
    : cl_(cl), scene_(scene), passes_(std::move(passes)), screen_bytes_(options.screen_bytes) {
  const DeviceInfo& info = cl.info();
  const CrowdSpec& crowd = passes_->crowd();
  const CrowdAssets& assets = passes_->assets();
  const BillboardAtlas& atlas = assets.atlas;
  const bool two_tiers = crowd.tiers == 2;
  atomics64_ =
      info.int64_atomics && !options.force_depth_fallback && cl.device().getInfo<CL_DEVICE_ENDIAN_LITTLE>();
  if (!crowd.color) skipped_.push_back("tint: colour off");
  if (!crowd.ground) skipped_.push_back("ground: off");
  if (!atomics64_) skipped_.push_back("64-bit atomic depth test: two 32-bit depth passes instead");
  if (two_tiers && !assets.closed)
    skipped_.push_back("back-face culling: the mesh is not closed (both sides of every triangle drawn)");

  // A small billboard's key in the visibility buffer: its id over its texel within the cell,
  // where both fit below bit 31 (which marks near triangles).
  auto bits_for = [](std::uint64_t values) { return int(std::bit_width(values - 1)); };  // values >= 1
  const int texel_bits =
      bits_for(std::uint64_t(atlas.parameters.cell) * std::uint64_t(atlas.parameters.cell));
  const int id_bits = bits_for(std::max<std::uint64_t>(passes_->count(), 1));
  const int key_texel_bits = options.texel_keys && id_bits + texel_bits <= 31 ? texel_bits : 0;
  if (!key_texel_bits)
    skipped_.push_back("texel keys: " + std::to_string(id_bits) + "-bit ids and " +
                       std::to_string(texel_bits) +
                       "-bit texels exceed 31 bits (the tiles set small billboards up again)");

  const Outputs& out = scene_.effects.outputs;
  BuildOptions raster;
  raster.define("ANIMATED", passes_->animated() ? 1 : 0)
      .define("TINT", crowd.color ? 1 : 0)
      .define("SHADING", int(scene_.effects.shading))
      .define("OUT_DEPTH", out.depth ? 1 : 0)
      .define("OUT_NORMAL", out.normal ? 1 : 0)
      .define("OUT_INSTANCE", out.instance_id ? 1 : 0)
      .define("CROWD_SCALE", crowd.scaled() ? 1 : 0)
      .define("CROSSFADE", crowd_fade_band(scene_) > 0 ? 1 : 0)
      .define("CROWD_SMALL_BILLBOARD", std::max(0, options.small_billboard_pixels))
      .define("CROWD_TEXEL_BITS", key_texel_bits);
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
  variant_ = passes_->variant() + " | raster " + tiles.str();

  const CrowdDeviceAtlas device_atlas = crowd_device_atlas(atlas);
  const CrowdDeviceMesh mesh = crowd_device_mesh(assets);
  triangles_ = int(mesh.triangles.size());
  vertices_ = int(assets.poses.front().vertex_count());
  try {
    const cl::Context& context = cl.context();
    stack_v_ = upload(context, atlas.stack_v);
    atlas_ = upload(context, device_atlas.texels);
    opaque_ = upload(context, device_atlas.opaque_bits);
    cell_boxes_ = upload(context, device_atlas.cell_boxes);
    positions_ = upload(context, mesh.positions);
    normals_ = upload(context, mesh.normals);
    colors_ = upload(context, mesh.colors);
    uvs_ = upload(context, mesh.uvs);
    texture_table_ = upload(context, mesh.texture_table);
    texels_ = upload(context, mesh.texels);
    triangles_buffer_ = upload(context, mesh.triangles);
  } catch (const cl::Error& error) {
    throw RuntimeError("uploading the crowd: " + describe(error));
  }
}

std::vector<std::string> ComputeCrowd::skipped() const {
  std::vector<std::string> all = passes_->skipped();
  all.insert(all.end(), skipped_.begin(), skipped_.end());
  return all;
}

double ComputeCrowd::bin_bytes_per_character() const {
  const std::size_t count = passes_->count();
  return count ? (double(kBinEntryBytes) * bin_entries_ + double(sizeof(CrowdBinned)) * binned_count_) /
                     double(count)
               : 0;
}

std::vector<std::string> ComputeCrowd::summary() const {
  char memory[256];
  std::snprintf(memory, sizeof memory,
                "memory      %.2f B per character over all per-character buffers (target 32); this frame's "
                "tile bins: %u entries of %u billboards, %.2f B per character",
                passes_->bytes_per_character(), bin_entries_, binned_count_, bin_bytes_per_character());
  std::vector<std::string> lines = {passes_->counts_line(), memory};
  for (const std::string& s : skipped()) lines.push_back("skipped     " + s);
  return lines;
}

void ComputeCrowd::render(int frame, Framebuffer& fb, PassTimes* times) {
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
  auto start = Clock::now();
  // A timed pass is waited for, so that its time is its own; untimed, the passes follow each
  // other on the queue with no round trip through the host, which waits only for the counts
  // of detail selection and of the bins, and for the frame.
  CrowdPasses& passes = *passes_;
  passes.advance_to(frame);
  if (times) {
    cl_.queue().finish();
    times->clear();
    times->push_back({"1 update", ms_since(start), passes.crowd().updates() ? "" : "skipped"});
  }
  const CrowdCounts counts = passes.select(camera, nullptr, times);
  CrowdFrame f = passes.frame_params(camera);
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
    cl::Buffer& views = passes.spare_buffer();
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
      set_args(geometry_vertices_, frame_buffer, passes.characters_buffer(), passes.list_buffer(), positions_,
               tv_int(first), tv_int(batch), screen_vertices_);
      run_1d(queue, geometry_vertices_,
             std::size_t(batch) * ((vertices_ + CROWD_VERTEX_RUN - 1) / CROWD_VERTEX_RUN), group);
    };
    auto walk_triangles = [&](cl::Kernel& kernel, std::uint32_t first, std::uint32_t batch, bool shade) {
      set_args(kernel, frame_buffer, passes.characters_buffer(), passes.list_buffer(), normals_, colors_,
               uvs_, texture_table_, texels_, triangles_buffer_, screen_vertices_, tv_int(first),
               tv_int(batch), visibility, tile_marks_, tv_int(shade), passes.tier_buffer(), color, depth,
               normal, instance);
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
      set_args(billboards_[pass], frame_buffer, passes.characters_buffer(), passes.list_buffer(),
               passes.tier_buffer(), stack_v_, opaque_, cell_boxes_, views, tile_counts_, visibility,
               tile_marks_);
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
      set_args(bin_fill_, frame_buffer, passes.characters_buffer(), passes.list_buffer(),
               passes.tier_buffer(), views, stack_v_, tile_offsets_, tile_counts_, binned_, bins_,
               bin_rects_);
      run_1d(queue, bin_fill_, counts.impostors, group);
    }
    billboards_ms += lap(start_pass);
    bin_entries_ = entries;
    binned_count_ = binned;

    // The tiles: billboards rasterized, and every pixel shaded.
    start_pass = Clock::now();
    set_args(tiles_, frame_buffer, passes.characters_buffer(), passes.list_buffer(), normals_, colors_, uvs_,
             texture_table_, texels_, triangles_buffer_, screen_vertices_, views, tile_offsets_, binned_,
             bins_, bin_rects_, stack_v_, atlas_, opaque_, visibility, tile_marks_, tv_int(all_at_once),
             color, depth, normal, instance);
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
    start_pass = Clock::now();
    read_frame(queue, DeviceFrame{&color, &depth, &normal, nullptr, &instance}, fb);
    visibility_cleared_ = true;
    const double read_ms = lap(start_pass);
    start_pass = Clock::now();
    if (outputs.lod) passes.fill_lod(fb);
    const double lod_ms = ms_since(start_pass);
    if (times) {
      std::string geometry_note = passes.crowd().tiers == 2 ? "" : "skipped";
      if (geometry_batches_ > 1)
        geometry_note =
            std::to_string(geometry_batches_) + " batches: the near vertices exceed the screen buffer";
      times->push_back({"5 billboards", billboards_ms, ""});
      times->push_back({"6 geometry", geometry_ms, geometry_note});
      times->push_back({"tiles", tiles_ms, ""});
      times->push_back({"read", read_ms, ""});
      if (outputs.lod) times->push_back({"lod output", lod_ms, "each pixel's tier, from its id"});
    }
  } catch (const cl::Error& error) {
    throw RuntimeError("rendering the crowd of " + scene_.file.string() + ": " + describe(error));
  }
}

std::vector<glm::ivec2> ComputeCrowd::probe_views(const std::vector<glm::vec3>& directions) {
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
