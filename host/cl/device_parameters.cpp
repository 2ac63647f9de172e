#include "host/cl/device_parameters.hpp"

#include <algorithm>
#include <cctype>

namespace triview {
namespace {

// trace_tile, trace_group_x, trace_group_y, pass_group, lod_group, edt_column_block.
constexpr DeviceParameterRow kTable[] = {
    // PoCL on the CPU, measured: 8x8 pixels a group keep a core on one tile's cache lines;
    // bins of 8x8 pixels, as at 100K instances a 16x16 tile near the horizon holds hundreds
    // of entries every pixel walks (the frame 15% faster); 32 columns per distance-transform
    // item fill two cache lines of ints per row.
    {"cpu", "cpu", "", 0, 0, 1, {8, 8, 8, 64, 8, 32}},
    // NVIDIA: 32-wide warps; groups of four warps, a warp one 8x4 block of pixels.
    {"gpu-nvidia", "gpu", "nvidia", 0, 16 << 10, 128, {16, 8, 16, 128, 8, 1}},
    // AMD: 64-wide wavefronts (GCN), a wavefront one 8x8 block.
    {"gpu-amd", "gpu", "advanced micro devices", 0, 16 << 10, 256, {16, 8, 8, 256, 8, 1}},
    {"gpu-amd", "gpu", "amd", 0, 16 << 10, 256, {16, 8, 8, 256, 8, 1}},
    // Any other GPU (Intel, Apple, Arm, ...): SIMD 8 to 32; one column per work-item so that
    // neighbouring items read neighbouring words.
    {"gpu", "gpu", "", 0, 0, 1, {16, 8, 8, 64, 8, 1}},
    // Anything else: the CPU's shapes, which ask the least of a device, one column a work-item.
    {"default", "", "", 0, 0, 1, {16, 8, 8, 64, 8, 1}},
};

std::string lower(std::string text) {
  std::ranges::transform(text, text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return text;
}

bool matches(const DeviceParameterRow& row, const DeviceInfo& device) {
  return (!*row.type || device.type == row.type) &&
         (!*row.vendor || lower(device.vendor).find(row.vendor) != std::string::npos) &&
         device.compute_units >= row.min_compute_units && device.local_memory >= row.min_local_memory &&
         device.max_work_group_size >= row.min_work_group;
}

int at_most(int value, std::size_t limit) { return int(std::min<std::size_t>(std::size_t(value), limit)); }

}  // namespace

std::span<const DeviceParameterRow> device_parameter_table() { return kTable; }

ChosenParameters choose_device_parameters(const DeviceInfo& device) {
  const DeviceParameterRow* row = &kTable[std::size(kTable) - 1];
  for (const DeviceParameterRow& candidate : kTable)
    if (matches(candidate, device)) {
      row = &candidate;
      break;
    }
  DeviceParameters p = row->values;
  const std::size_t limit = std::max<std::size_t>(device.max_work_group_size, 1);
  p.pass_group = at_most(p.pass_group, limit);
  while (std::size_t(p.trace_group_x) * std::size_t(p.trace_group_y) > limit) {
    if (p.trace_group_y >= p.trace_group_x)
      p.trace_group_y = std::max(1, p.trace_group_y / 2);
    else
      p.trace_group_x = std::max(1, p.trace_group_x / 2);
  }
  while (p.lod_group > 1 && std::size_t(p.lod_group) * std::size_t(p.lod_group) > limit) p.lod_group /= 2;
  return {p, row->name};
}

}  // namespace triview
