#include "host/render/compute_threeview.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "host/cl/cl_error.hpp"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"
#include "host/render/frame_readback.hpp"
#include "host/render/tile_binning.hpp"
#include "host/scene/frame_fields.hpp"
#include "threeview/trace_shared.h"

namespace triview {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A read-only device copy of `data`. An empty vector still gets a (small, unread) buffer, since
// every kernel argument must be one.
template <class T>
cl::Buffer upload(const cl::Context& context, const std::vector<T>& data) {
  if (data.empty()) return cl::Buffer(context, CL_MEM_READ_ONLY, 16);
  return cl::Buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, data.size() * sizeof(T),
                    const_cast<T*>(data.data()));
}

void store_affine(const glm::mat4& m, tv_float out[12]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = m[c][r];  // glm is column-major
}

}  // namespace

ComputeThreeView::ComputeThreeView(ClContext& cl, const Scene& scene, const TraceAssets& assets)
    : cl_(cl), scene_(scene), outputs_(scene.effects.outputs) {
  if (assets.impostors.size() != scene_.objects.size())
    throw RuntimeError("one impostor per scene object expected");
  std::vector<TraceInstance> instances;
  for (std::size_t o = 0; o < scene_.objects.size(); ++o)
    for (const glm::mat4& to_world : scene_.objects[o].instances) {
      TraceInstance instance{};
      store_affine(to_world, instance.to_world);
      store_affine(glm::inverse(to_world), instance.to_object);
      const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(to_world)));
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) instance.normal_to_world[3 * r + c] = normal_matrix[c][r];
      instance.impostor = tv_int(o);
      instance.id = tv_int(instances.size());
      instances.push_back(instance);
      const Bounds& box = assets.boxes[o];
      std::array<glm::vec3, 8> corners;
      for (int k = 0; k < 8; ++k)
        corners[k] =
            glm::vec3(to_world * glm::vec4(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y,
                                           k & 4 ? box.max.z : box.min.z, 1.0f));
      instance_corners_.push_back(corners);
    }
  instance_count_ = instances.size();

  BuildOptions options;
  options.define("TECHNIQUE", assets.technique)
      .define("SHADING", int(scene_.effects.shading))
      .define("TEXTURE", scene_.effects.texture ? 1 : 0)
      .define("OUT_DEPTH", outputs_.depth ? 1 : 0)
      .define("OUT_NORMAL", outputs_.normal ? 1 : 0)
      .define("OUT_ITERATIONS", outputs_.iterations ? 1 : 0)
      .define("OUT_INSTANCE", outputs_.instance_id ? 1 : 0);
  variant_ = options.str();
  trace_ = cl.kernel("threeview/threeview_trace.cl", "threeview_trace", options);
  try {
    const cl::Context& context = cl.context();
    impostor_buffer_ = upload(context, assets.impostors);
    instance_buffer_ = upload(context, instances);
    texels_ = upload(context, assets.texels);
    attributes_ = upload(context, assets.attributes);
  } catch (const cl::Error& error) {
    throw RuntimeError("uploading the scene: " + describe(error));
  }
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
  auto start = Clock::now();

  TraceFrame frame{};
  const auto [forward, right, up] = set_camera_fields(frame, camera);
  set_lighting_fields(frame, scene_);
  frame.max_iterations = scene_.render.max_iterations;
  frame.min_step = scene_.render.min_step;
  frame.mode = tv_int(scene_.render.mode);
  frame.linear_steps = scene_.render.linear_steps;
  frame.binary_steps = scene_.render.binary_steps;

  // Each instance's screen rectangle and nearest possible distance.
  std::vector<ScreenRect> rects;
  for (std::size_t i = 0; i < instance_count_; ++i) {
    float nearest = INFINITY;
    glm::vec2 lo(INFINITY), hi(-INFINITY);
    bool behind = false;
    for (const glm::vec3& corner : instance_corners_[i]) {
      const glm::vec3 rel = corner - camera.position;
      const float z = glm::dot(rel, forward);
      nearest = std::min(nearest, z);
      if (z <= camera.near_plane) {
        behind = true;
        continue;
      }
      const glm::vec2 ndc(glm::dot(rel, right) / (z * frame.tan_half_fov_y * frame.aspect),
                          glm::dot(rel, up) / (z * frame.tan_half_fov_y));
      lo = glm::min(lo, ndc);
      hi = glm::max(hi, ndc);
    }
    if (nearest > camera.far_plane) continue;
    ScreenRect r{0, 0, width - 1, height - 1, std::max(0.0f, nearest), std::int32_t(i)};
    if (!behind) {
      // Pixel x covers ndc [2x/W - 1, 2(x+1)/W - 1]; a pixel is traced if its centre may hit.
      const float x0 = (lo.x + 1) * 0.5f * width - 0.5f, x1 = (hi.x + 1) * 0.5f * width - 0.5f;
      const float y0 = (1 - hi.y) * 0.5f * height - 0.5f, y1 = (1 - lo.y) * 0.5f * height - 0.5f;
      if (x1 < 0 || y1 < 0 || x0 > width - 1 || y0 > height - 1) continue;
      r.x0 = std::max(0, int(std::floor(x0)));
      r.y0 = std::max(0, int(std::floor(y0)));
      r.x1 = std::min(width - 1, int(std::ceil(x1)));
      r.y1 = std::min(height - 1, int(std::ceil(y1)));
    }
    rects.push_back(r);
  }
  const TileBins bins = bin_rects(rects, width, height, 16);
  frame.tile_size = bins.tile;
  frame.tiles_x = bins.tiles_x;

  double bin_ms = 0, trace_ms = 0;
  fb.width = width;
  fb.height = height;
  fb.outputs = outputs_;
  try {
    const cl::Context& context = cl_.context();
    cl::CommandQueue& queue = cl_.queue();
    cl::Buffer offsets = upload(context, bins.offsets), items = upload(context, bins.items),
               depths = upload(context, bins.depths), entry_rects = upload(context, bins.rects);
    auto output = [&](bool wanted, std::size_t bytes_per_pixel) {
      return cl::Buffer(context, CL_MEM_WRITE_ONLY, wanted ? pixels * bytes_per_pixel : 16);
    };
    cl::Buffer color = output(true, 16), depth = output(outputs_.depth, 8),
               normal = output(outputs_.normal, 16), iterations = output(outputs_.iterations, 4),
               instance = output(outputs_.instance_id, 4);
    bin_ms = ms_since(start);

    set_args(trace_, frame, impostor_buffer_, instance_buffer_, offsets, items, depths, entry_rects, texels_,
             attributes_, color, depth, normal, iterations, instance);
    start = Clock::now();
    queue.enqueueNDRangeKernel(trace_, cl::NullRange, cl::NDRange(round_up(width, 8), round_up(height, 8)),
                               cl::NDRange(8, 8));
    queue.finish();
    trace_ms = ms_since(start);

    start = Clock::now();
    read_frame(queue, DeviceFrame{&color, &depth, &normal, &iterations, &instance}, fb);
    if (times) *times = {{"bin", bin_ms, ""}, {"trace", trace_ms, ""}, {"read", ms_since(start), ""}};
  } catch (const cl::Error& error) {
    throw RuntimeError("tracing " + scene_.file.string() + ": " + describe(error));
  }
}

}  // namespace triview
