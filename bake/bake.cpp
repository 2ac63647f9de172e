#include "bake/bake.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "bake/bake_shared.h"
#include "bake/edt.hpp"
#include "bake/occlusion.hpp"
#include "host/cl/cl_error.hpp"
#include "host/core/errors.hpp"
#include "host/core/parallel_for.hpp"
#include "host/core/units.hpp"

namespace triview {
namespace {

float key_to_float(std::int32_t key) {
  const std::int32_t bits = key >= 0 ? key : key ^ 0x7fffffff;
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Device bytes per texel of one view: interval and centre keys, owners, floats, distance transform.
constexpr std::uint64_t kDeviceBytesPerTexel = 6 * 4 + 4 * 4 + 13;
// Host bytes per texel of the result: five floats and two attribute maps of seven floats.
constexpr std::uint64_t kHostBytesPerTexel = (5 + 14) * 4;

// Barycentric weights of point (pa, pb) in the triangle's projection, clamped onto it.
glm::vec3 barycentric(const Mesh& mesh, std::size_t t, const ImpostorView& view, double pa, double pb) {
  const glm::uvec3 tri = mesh.triangles[t];
  double a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = mesh.positions[tri[k]][view.axis_a];
    b[k] = mesh.positions[tri[k]][view.axis_b];
  }
  const double area = (a[1] - a[0]) * (b[2] - b[0]) - (a[2] - a[0]) * (b[1] - b[0]);
  if (area == 0) return glm::vec3(1.0f / 3);
  double w0 = ((a[1] - pa) * (b[2] - pb) - (a[2] - pa) * (b[1] - pb)) / area;
  double w1 = ((a[2] - pa) * (b[0] - pb) - (a[0] - pa) * (b[2] - pb)) / area;
  double w2 = 1 - w0 - w1;
  w0 = std::max(w0, 0.0), w1 = std::max(w1, 0.0), w2 = std::max(w2, 0.0);
  const double sum = w0 + w1 + w2;
  return glm::vec3(float(w0 / sum), float(w1 / sum), float(w2 / sum));
}

// Attributes of the surface `owner` names at each texel centre; texels without one copy a
// nearest texel that has one (the feature transform of the owned texels). With a hierarchy,
// the ambient occlusion too, at the point seen and on the side that faces the view (`side`
// -1 for the front, seen from below along axis_d, +1 for the back).
void resolve_attributes(const Mesh& mesh, const ImpostorView& view, const Bounds& box, float h,
                        const std::vector<std::int32_t>& owner, const DistanceField& nearest_owned,
                        const MeshBvh* occluders, int side, AttributeMap& out) {
  const std::size_t n = view.texels();
  out.normal.assign(n, glm::vec3(0.0f));
  out.albedo.assign(n, glm::vec4(0.0f));
  std::vector<glm::vec3> points, facing;  // per texel that owns its surface, for the occlusion
  if (occluders) points.assign(n, glm::vec3(0.0f)), facing.assign(n, glm::vec3(0.0f));
  for (std::size_t texel = 0; texel < n; ++texel) {
    const std::int32_t source = nearest_owned.feature[texel];
    if (source == DistanceField::kNoSite) {  // nothing is seen anywhere in this view
      out.normal[texel][view.axis_d] = 1.0f;
      continue;
    }
    const std::size_t t = std::size_t(owner[source]);
    const int i = source % view.width, j = source / view.width;
    const glm::vec3 w = barycentric(mesh, t, view, box.min[view.axis_a] + (i + 0.5) * h,
                                    box.min[view.axis_b] + (j + 0.5) * h);
    out.normal[texel] = mesh.normal(t, w);
    out.albedo[texel] = glm::clamp(mesh.albedo(t, w), glm::vec4(0.0f), glm::vec4(1.0f));
    if (occluders && std::size_t(source) == texel) {
      const glm::uvec3 tri = mesh.triangles[t];
      const glm::vec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y], c = mesh.positions[tri.z];
      points[texel] = w.x * a + w.y * b + w.z * c;
      glm::vec3 face = glm::cross(b - a, c - a);
      face = glm::length(face) > 0 ? glm::normalize(face) : out.normal[texel];
      facing[texel] = face[view.axis_d] * float(side) < 0 ? -face : face;
    }
  }
  if (!occluders) return;
  out.occlusion.assign(n, 1.0f);
  const float longest = std::max({box.extent().x, box.extent().y, box.extent().z});
  const float reach = kOcclusionReach * longest, offset = 1e-4f * longest + 1e-3f * h;
  // Each owned texel on its own: the same bytes whatever the number of threads.
  parallel_for(n, [&](std::size_t texel) {
    if (std::size_t(nearest_owned.feature[texel]) != texel) return;
    const float turn = float((std::uint32_t(texel) * 2654435761u) >> 8) / float(1 << 24);
    out.occlusion[texel] = open_share(*occluders, points[texel], facing[texel], reach, offset, turn);
  });
  for (std::size_t texel = 0; texel < n; ++texel) {
    const std::int32_t source = nearest_owned.feature[texel];
    if (source != DistanceField::kNoSite) out.occlusion[texel] = out.occlusion[std::size_t(source)];
  }
}

}  // namespace

std::vector<glm::ivec2> disk_cover(float reach) {
  // Rectangle k covers rows |dj| <= Y_k with half-width X_k; rows of rectangle k > 1 have
  // |dj| > Y_(k-1), where the disk is no wider than sqrt(reach^2 - (Y_(k-1) + 1)^2).
  constexpr int kRectangles = 4;
  const int radius = int(std::floor(reach));
  std::vector<glm::ivec2> cover;
  int previous = -1;
  for (int k = 1; k <= kRectangles; ++k) {
    const int rows = k == kRectangles ? radius : int(std::lround(double(k) * radius / kRectangles));
    if (rows <= previous) continue;
    const double lowest_row = previous + 1;
    const int half_width =
        previous < 0
            ? radius
            : int(std::floor(std::sqrt(std::max(0.0, double(reach) * reach - lowest_row * lowest_row))));
    cover.emplace_back(half_width, rows);
    previous = rows;
  }
  return cover;
}

void check_bake_parameters(const BakeParameters& parameters) {
  const int res = parameters.resolution;
  if (res < 1 || res > TRIVIEW_EDT_MAX_SIDE)
    throw InputError("--res " + std::to_string(res) + ": must be between 1 and " +
                     std::to_string(TRIVIEW_EDT_MAX_SIDE));
  if (!(parameters.radius >= 0) || parameters.radius > 1024)
    throw InputError("--radius " + std::to_string(parameters.radius) + ": must be between 0 and 1024 texels");
  if (!(parameters.epsilon >= 0) || parameters.epsilon > 16)
    throw InputError("--epsilon " + std::to_string(parameters.epsilon) + ": must be between 0 and 16 texels");
}

BakeLayout plan_bake(const Bounds& mesh_bounds, const BakeParameters& parameters, const DeviceInfo& device) {
  check_bake_parameters(parameters);
  const int res = parameters.resolution;
  const glm::vec3 extent = mesh_bounds.extent();
  float longest = std::max({extent.x, extent.y, extent.z});
  if (!(longest > 0)) longest = 1.0f;  // a single point: any texel size will do
  BakeLayout layout;
  layout.h = longest / res;
  glm::ivec3 counts;
  for (int axis = 0; axis < 3; ++axis) {
    const float side = parameters.cube ? longest : extent[axis];
    counts[axis] = std::clamp(int(std::ceil(side / layout.h - 1e-3f)), 1, res);
  }
  const glm::vec3 centre = 0.5f * (mesh_bounds.min + mesh_bounds.max);
  layout.box.min = centre - 0.5f * layout.h * glm::vec3(counts);
  layout.box.max = centre + 0.5f * layout.h * glm::vec3(counts);
  // Rounding must never leave a vertex outside the box.
  layout.box.min = glm::min(layout.box.min, mesh_bounds.min);
  layout.box.max = glm::max(layout.box.max, mesh_bounds.max);

  std::uint64_t texels = 0, largest = 0;
  for (int v = 0; v < 3; ++v) {
    layout.sizes[v] = glm::ivec2(counts[kViewAxes[v][1]], counts[kViewAxes[v][2]]);
    const std::uint64_t view_texels = std::uint64_t(layout.sizes[v].x) * layout.sizes[v].y;
    texels += view_texels;
    largest = std::max(largest, view_texels);
  }
  layout.device_bytes = largest * kDeviceBytesPerTexel;
  const std::uint64_t host_bytes = texels * kHostBytesPerTexel;
  if (layout.device_bytes > device.global_memory || largest * 4 > device.max_allocation ||
      host_bytes > device.global_memory)
    throw InputError("--res " + std::to_string(res) + ": the bake needs " + mebibytes(layout.device_bytes) +
                     " of device memory and " + mebibytes(host_bytes) + " for the result; device '" +
                     device.name + "' has " + mebibytes(device.global_memory));
  return layout;
}

Impostor bake_impostor(ClContext& cl, const Mesh& mesh, const BakeParameters& parameters,
                       const BakeProgress& progress) {
  const BakeLayout layout = plan_bake(bounds_of(mesh), parameters, cl.info());
  Impostor impostor;
  impostor.box = layout.box;
  impostor.h = layout.h;
  impostor.parameters = parameters;
  impostor.source = mesh.source;
  impostor.source_triangles = mesh.triangle_count();

  std::vector<float> positions(mesh.positions.size() * 3);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) positions[3 * i + k] = mesh.positions[i][k];
  std::vector<std::uint32_t> indices(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) indices[3 * t + k] = mesh.triangles[t][k];

  std::optional<MeshBvh> bvh;
  if (parameters.occlusion) bvh.emplace(mesh);
  DistanceTransform edt(cl);
  cl::Kernel intervals = cl.kernel("bake/bake.cl", "bake_intervals");
  cl::Kernel centers = cl.kernel("bake/bake.cl", "bake_centers");
  cl::Kernel cylinder_rows = cl.kernel("bake/bake.cl", "cylinder_rows");
  cl::Kernel cylinder_columns = cl.kernel("bake/bake.cl", "cylinder_columns");
  cl::Kernel cylinder_finish = cl.kernel("bake/bake.cl", "cylinder_finish");
  const float diagonal = glm::length(layout.box.extent());
  try {
    const cl::Context& context = cl.context();
    cl::CommandQueue& queue = cl.queue();
    cl::Buffer position_buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, positions.size() * 4,
                               positions.data());
    cl::Buffer index_buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, indices.size() * 4,
                            indices.data());
    const std::size_t triangles = mesh.triangle_count();
    const std::size_t triangle_group = cl.work_group_size_for(triangles);

    for (int v = 0; v < 3; ++v) {
      ImpostorView& view = impostor.views[v];
      view.width = layout.sizes[v].x;
      view.height = layout.sizes[v].y;
      const std::size_t n = view.texels();

      BakeView params{};
      params.origin_a = layout.box.min[view.axis_a];
      params.origin_b = layout.box.min[view.axis_b];
      params.h = layout.h;
      params.guard = 1e-6f * diagonal + 1e-4f * layout.h;
      params.width = view.width;
      params.height = view.height;
      params.axis_a = view.axis_a;
      params.axis_b = view.axis_b;
      params.axis_d = view.axis_d;
      params.triangles = tv_int(triangles);

      auto filled = [&](std::int32_t value) {
        cl::Buffer buffer(context, CL_MEM_READ_WRITE, n * 4);
        queue.enqueueFillBuffer(buffer, value, 0, n * 4);
        return buffer;
      };
      cl::Buffer near_key = filled(TRIVIEW_KEY_EMPTY_NEAR), far_key = filled(TRIVIEW_KEY_EMPTY_FAR);
      cl::Buffer front_key = filled(TRIVIEW_KEY_EMPTY_NEAR), back_key = filled(TRIVIEW_KEY_EMPTY_FAR);
      cl::Buffer front_id = filled(TRIVIEW_NO_TRIANGLE), back_id = filled(TRIVIEW_NO_TRIANGLE);

      set_args(intervals, position_buffer, index_buffer, params, near_key, far_key);
      queue.enqueueNDRangeKernel(intervals, cl::NullRange, cl::NDRange(round_up(triangles, triangle_group)),
                                 cl::NDRange(triangle_group));
      for (int pass = 0; pass < 2; ++pass) {
        set_args(centers, position_buffer, index_buffer, params, pass, front_key, back_key, front_id,
                 back_id);
        queue.enqueueNDRangeKernel(centers, cl::NullRange, cl::NDRange(round_up(triangles, triangle_group)),
                                   cl::NDRange(triangle_group));
      }
      std::vector<std::int32_t> near_keys(n), far_keys(n), front_owner(n), back_owner(n);
      queue.enqueueReadBuffer(near_key, CL_FALSE, 0, n * 4, near_keys.data());
      queue.enqueueReadBuffer(far_key, CL_FALSE, 0, n * 4, far_keys.data());
      queue.enqueueReadBuffer(front_id, CL_FALSE, 0, n * 4, front_owner.data());
      queue.enqueueReadBuffer(back_id, CL_FALSE, 0, n * 4, back_owner.data());
      queue.finish();
      if (progress) progress(std::string("view ") + kViewNames[v] + ": intervals", (v + 0.4) / 3);

      view.near.resize(n);
      view.far.resize(n);
      Mask silhouette{view.width, view.height, std::vector<std::uint8_t>(n)};
      Mask owned{view.width, view.height, std::vector<std::uint8_t>(n)};
      for (std::size_t texel = 0; texel < n; ++texel) {
        silhouette.sites[texel] = near_keys[texel] != TRIVIEW_KEY_EMPTY_NEAR;
        owned.sites[texel] = front_owner[texel] != TRIVIEW_NO_TRIANGLE;
        view.near[texel] =
            silhouette.sites[texel] ? key_to_float(near_keys[texel]) : layout.box.max[view.axis_d];
        view.far[texel] =
            silhouette.sites[texel] ? key_to_float(far_keys[texel]) : layout.box.min[view.axis_d];
      }

      cl::Buffer near_buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n * 4, view.near.data());
      cl::Buffer far_buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n * 4, view.far.data());
      cl::Buffer row_low(context, CL_MEM_READ_WRITE, n * 4), row_high(context, CL_MEM_READ_WRITE, n * 4);
      cl::Buffer cyl_front(context, CL_MEM_READ_WRITE, n * 4), cyl_back(context, CL_MEM_READ_WRITE, n * 4);
      queue.enqueueFillBuffer(cyl_front, INFINITY, 0, n * 4);
      queue.enqueueFillBuffer(cyl_back, -INFINITY, 0, n * 4);
      const cl::NDRange grid(round_up(view.width, 8), round_up(view.height, 8)), group(8, 8);
      // A cylinder centred anywhere in a texel's footprint reaches texel centres up to
      // r + sqrt(2) away.
      for (const glm::ivec2 rectangle : disk_cover(parameters.radius + float(M_SQRT2))) {
        set_args(cylinder_rows, near_buffer, far_buffer, params, rectangle.x, row_low, row_high);
        queue.enqueueNDRangeKernel(cylinder_rows, cl::NullRange, grid, group);
        set_args(cylinder_columns, row_low, row_high, params, rectangle.y, cyl_front, cyl_back);
        queue.enqueueNDRangeKernel(cylinder_columns, cl::NullRange, grid, group);
      }
      set_args(cylinder_finish, near_buffer, far_buffer, params, cyl_front, cyl_back);
      queue.enqueueNDRangeKernel(cylinder_finish, cl::NullRange, grid, group);
      view.cyl_front.resize(n);
      view.cyl_back.resize(n);
      queue.enqueueReadBuffer(cyl_front, CL_FALSE, 0, n * 4, view.cyl_front.data());
      queue.enqueueReadBuffer(cyl_back, CL_FALSE, 0, n * 4, view.cyl_back.data());

      // Distance from any point of a texel to the silhouette footprint: centre distance less
      // both half-diagonals.
      const DistanceField to_silhouette = edt.compute(silhouette);
      queue.finish();
      view.dist.resize(n);
      const float nothing_baked = float(view.width + view.height) * layout.h;
      for (std::size_t texel = 0; texel < n; ++texel) {
        const std::int32_t d2 = to_silhouette.dist2[texel];
        view.dist[texel] = d2 == DistanceField::kNoSite
                               ? nothing_baked
                               : std::max(0.0f, float(std::sqrt(double(d2)) - M_SQRT2)) * layout.h;
      }
      if (progress)
        progress(std::string("view ") + kViewNames[v] + ": distances and cylinders", (v + 0.7) / 3);

      const DistanceField nearest_owned = edt.compute(owned);
      const MeshBvh* occluders = bvh ? &*bvh : nullptr;
      resolve_attributes(mesh, view, layout.box, layout.h, front_owner, nearest_owned, occluders, -1,
                         view.front);
      resolve_attributes(mesh, view, layout.box, layout.h, back_owner, nearest_owned, occluders, +1,
                         view.back);
      if (progress) progress(std::string("view ") + kViewNames[v] + ": attributes", (v + 1.0) / 3);
    }
  } catch (const cl::Error& error) {
    throw RuntimeError("baking " + mesh.source + ": " + describe(error));
  }
  return impostor;
}

std::uint64_t Impostor::memory_bytes() const {
  std::uint64_t texels = 0;
  for (const ImpostorView& view : views) texels += view.texels();
  return texels * (kHostBytesPerTexel + (has_occlusion() ? 2 * sizeof(float) : 0));
}

}  // namespace triview
