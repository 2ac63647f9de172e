// The bake against independent CPU oracles: dense surface samples, exact footprint distances,
// brute-force ray casts at texel centres.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "bake/bake.hpp"
#include "bake/impostor_file.hpp"
#include "bake/mesh_loader.hpp"
#include "bake/procedural.hpp"
#include "host/errors.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

// Points on every triangle: vertices, points along the edges and a barycentric grid inside.
std::vector<glm::vec3> surface_samples(const Mesh& mesh, int steps = 4) {
  std::vector<glm::vec3> points;
  for (const glm::uvec3& tri : mesh.triangles)
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j) {
        const float u = float(i) / steps, v = float(j) / steps;
        points.push_back((1 - u - v) * mesh.positions[tri.x] + u * mesh.positions[tri.y] +
                         v * mesh.positions[tri.z]);
      }
  return points;
}

// The texel of view `view` whose footprint holds `p` (clamped onto the view).
std::size_t texel_of(const Impostor& impostor, const ImpostorView& view, const glm::vec3& p) {
  const int i = std::clamp(int(std::floor((p[view.axis_a] - impostor.box.min[view.axis_a]) / impostor.h)), 0,
                           view.width - 1);
  const int j = std::clamp(int(std::floor((p[view.axis_b] - impostor.box.min[view.axis_b]) / impostor.h)), 0,
                           view.height - 1);
  return std::size_t(j) * view.width + i;
}

void expect_conservative(const Mesh& mesh, const Impostor& impostor) {
  SCOPED_TRACE(mesh.source);
  int failures = 0;
  for (const glm::vec3& p : surface_samples(mesh)) {
    for (int axis = 0; axis < 3; ++axis)
      ASSERT_TRUE(p[axis] >= impostor.box.min[axis] && p[axis] <= impostor.box.max[axis]);
    for (const ImpostorView& view : impostor.views) {
      const std::size_t t = texel_of(impostor, view, p);
      if (!(view.near[t] <= p[view.axis_d] && p[view.axis_d] <= view.far[t]) && failures++ < 5)
        ADD_FAILURE() << "point (" << p.x << ", " << p.y << ", " << p.z << ") outside view " << view.axis_d
                      << " interval [" << view.near[t] << ", " << view.far[t] << "] of texel " << t;
    }
  }
  EXPECT_EQ(failures, 0);
}

// No silhouette texel's footprint is closer to a texel's footprint than its stored distance.
void expect_distance_lower_bounds(const Impostor& impostor) {
  for (const ImpostorView& view : impostor.views) {
    std::vector<glm::ivec2> silhouette;
    for (int j = 0; j < view.height; ++j)
      for (int i = 0; i < view.width; ++i)
        if (view.covered(std::size_t(j) * view.width + i)) silhouette.emplace_back(i, j);
    ASSERT_FALSE(silhouette.empty());
    for (int j = 0; j < view.height; j += 3)
      for (int i = 0; i < view.width; i += 3) {
        const std::size_t t = std::size_t(j) * view.width + i;
        if (view.covered(t)) {
          EXPECT_EQ(view.dist[t], 0.0f);
          continue;
        }
        double closest = INFINITY;
        for (glm::ivec2 s : silhouette) {
          const double gx = std::max(0, std::abs(s.x - i) - 1), gy = std::max(0, std::abs(s.y - j) - 1);
          closest = std::min(closest, std::sqrt(gx * gx + gy * gy) * impostor.h);
        }
        ASSERT_LE(view.dist[t], closest * (1 + 1e-6)) << "texel (" << i << ", " << j << ")";
      }
  }
}

// Above the front base (beyond the back base) no surface point lies within the radius of any
// point of the texel's footprint.
void expect_cylinders_empty(const Mesh& mesh, const Impostor& impostor) {
  const std::vector<glm::vec3> points = surface_samples(mesh, 2);
  const float reach = impostor.parameters.radius * impostor.h;
  for (const ImpostorView& view : impostor.views) {
    int checked = 0;
    for (int j = 0; j < view.height; j += 5)
      for (int i = 0; i < view.width; i += 5) {
        const std::size_t t = std::size_t(j) * view.width + i;
        if (!view.covered(t)) continue;
        ++checked;
        const float front_base = view.near[t] - view.cyl_front[t], back_base = view.far[t] + view.cyl_back[t];
        const float a0 = impostor.box.min[view.axis_a] + i * impostor.h,
                    b0 = impostor.box.min[view.axis_b] + j * impostor.h;
        for (const glm::vec3& p : points) {
          // Distance from p to the footprint square, in the view plane.
          const float da = std::max({a0 - p[view.axis_a], 0.0f, p[view.axis_a] - (a0 + impostor.h)});
          const float db = std::max({b0 - p[view.axis_b], 0.0f, p[view.axis_b] - (b0 + impostor.h)});
          if (da * da + db * db > reach * reach) continue;
          ASSERT_GE(p[view.axis_d], front_base)
              << "front cylinder of texel (" << i << ", " << j << ") holds a surface";
          ASSERT_LE(p[view.axis_d], back_base)
              << "back cylinder of texel (" << i << ", " << j << ") holds a surface";
        }
      }
    EXPECT_GT(checked, 0);
  }
}

// Nearest hit along the view axis through (a, b): depth and triangle, by brute force in double.
bool cast(const Mesh& mesh, const ImpostorView& view, double a, double b, bool front, double& depth,
          std::size_t& hit) {
  bool found = false;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    double pa[3], pb[3], pd[3];
    for (int k = 0; k < 3; ++k) {
      pa[k] = mesh.positions[tri[k]][view.axis_a], pb[k] = mesh.positions[tri[k]][view.axis_b];
      pd[k] = mesh.positions[tri[k]][view.axis_d];
    }
    const double area = (pa[1] - pa[0]) * (pb[2] - pb[0]) - (pa[2] - pa[0]) * (pb[1] - pb[0]);
    if (area == 0) continue;
    const double w0 = ((pa[1] - a) * (pb[2] - b) - (pa[2] - a) * (pb[1] - b)) / area;
    const double w1 = ((pa[2] - a) * (pb[0] - b) - (pa[0] - a) * (pb[2] - b)) / area;
    const double w2 = 1 - w0 - w1;
    if (w0 < 0 || w1 < 0 || w2 < 0) continue;
    const double d = w0 * pd[0] + w1 * pd[1] + w2 * pd[2];
    if (!found || (front ? d < depth : d > depth)) depth = d, hit = t, found = true;
  }
  return found;
}

void expect_attributes_match_ray_casts(const Mesh& mesh, const Impostor& impostor) {
  for (const ImpostorView& view : impostor.views) {
    int compared = 0, agreeing = 0;
    const int step_i = std::max(1, view.width / 24), step_j = std::max(1, view.height / 24);
    for (int j = 0; j < view.height; j += step_j)
      for (int i = 0; i < view.width; i += step_i) {
        const std::size_t t = std::size_t(j) * view.width + i;
        const double a = impostor.box.min[view.axis_a] + (i + 0.5) * impostor.h;
        const double b = impostor.box.min[view.axis_b] + (j + 0.5) * impostor.h;
        double depth = 0;
        std::size_t hit = 0;
        if (!cast(mesh, view, a, b, true, depth, hit)) continue;
        ++compared;
        // The normal of the nearest surface at the centre (smooth normals: compare directions).
        agreeing += glm::dot(view.front.normal[t], mesh.normal(hit, glm::vec3(1.0f / 3))) > 0.5f &&
                    std::abs(glm::length(view.front.normal[t]) - 1) < 1e-4f;
        EXPECT_GE(depth, view.near[t] - 1e-5);
      }
    ASSERT_GT(compared, 0);
    EXPECT_GE(agreeing, 0.97 * compared) << "view " << view.axis_d;
  }
}

BakeParameters at_resolution(int res) {
  BakeParameters parameters;
  parameters.resolution = res;
  parameters.radius = 6;
  return parameters;
}

class ProceduralBake : public ::testing::TestWithParam<std::string> {};

TEST_P(ProceduralBake, ConservativeBoundsDistancesCylindersAttributes) {
  const Mesh mesh = procedural_mesh(GetParam());
  const Impostor impostor = bake_impostor(context(), mesh, at_resolution(64));
  expect_conservative(mesh, impostor);
  expect_distance_lower_bounds(impostor);
  expect_cylinders_empty(mesh, impostor);
  expect_attributes_match_ray_casts(mesh, impostor);
}

INSTANTIATE_TEST_SUITE_P(Meshes, ProceduralBake, ::testing::ValuesIn(procedural_names()),
                         [](const auto& info) { return info.param; });

const std::filesystem::path kModels = TRIVIEW_SHARED_MODELS;

class ModelBake : public ::testing::TestWithParam<std::string> {};

TEST_P(ModelBake, ConservativeAndDistances) {
  const std::filesystem::path file = kModels / GetParam();
  if (!std::filesystem::exists(file))
    GTEST_SKIP() << file << " is absent: the shared test models are not beside this checkout";
  const Mesh mesh = load_mesh(file);
  const Impostor impostor = bake_impostor(context(), mesh, at_resolution(96));
  expect_conservative(mesh, impostor);
  expect_distance_lower_bounds(impostor);
}

INSTANTIATE_TEST_SUITE_P(Shared, ModelBake,
                         ::testing::Values("stanford-bunny.obj", "f16.obj", "CesiumMan.gltf", "spot/spot.obj",
                                           "fandisk.obj", "teapot.obj"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

TEST(ImpostorFile, WriteThenReadIsExactAndBytesRepeat) {
  const Mesh mesh = procedural_mesh("interlocked_tori");
  const Impostor baked = bake_impostor(context(), mesh, at_resolution(48));
  const std::string dir = temp_dir("impostor-file");
  write_impostor(dir + "/a.exr", baked);
  const Impostor read = read_impostor(dir + "/a.exr");
  EXPECT_EQ(read.box.min, baked.box.min);
  EXPECT_EQ(read.box.max, baked.box.max);
  EXPECT_EQ(read.h, baked.h);
  EXPECT_EQ(read.source, baked.source);
  EXPECT_EQ(read.source_triangles, baked.source_triangles);
  for (int v = 0; v < 3; ++v) {
    EXPECT_EQ(read.views[v].near, baked.views[v].near);
    EXPECT_EQ(read.views[v].far, baked.views[v].far);
    EXPECT_EQ(read.views[v].dist, baked.views[v].dist);
    EXPECT_EQ(read.views[v].cyl_front, baked.views[v].cyl_front);
    EXPECT_EQ(read.views[v].cyl_back, baked.views[v].cyl_back);
    EXPECT_EQ(read.views[v].front.normal, baked.views[v].front.normal);
    EXPECT_EQ(read.views[v].back.albedo, baked.views[v].back.albedo);
  }
  // The same mesh bakes to the same bytes.
  write_impostor(dir + "/b.exr", bake_impostor(context(), mesh, at_resolution(48)));
  EXPECT_EQ(read_file(dir + "/a.exr"), read_file(dir + "/b.exr"));
}

TEST(ImpostorFile, RefusesWhatIsNotAnImpostor) {
  const std::string dir = temp_dir("impostor-bad");
  EXPECT_THROW(read_impostor(dir + "/missing.exr"), InputError);
  std::ofstream(dir + "/text.exr") << "not an image";
  EXPECT_THROW(read_impostor(dir + "/text.exr"), InputError);
  const Process demo = run_triview("demo --size 32 -o " + dir + "/plain.exr");
  ASSERT_EQ(demo.exit_code, 0) << demo.output;
  try {
    read_impostor(dir + "/plain.exr");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a triview impostor"), std::string::npos) << e.what();
  }
}

TEST(Bake, SameBytesWithOneAndTwoThreads) {
  const std::string dir = temp_dir("bake-threads");
  for (int threads = 1; threads <= 2; ++threads) {
    const Process p =
        run_triview("bake builtin:tree --res 64 -o " + dir + "/t" + std::to_string(threads) + ".exr",
                    "POCL_MAX_PTHREAD_COUNT=" + std::to_string(threads));
    ASSERT_EQ(p.exit_code, 0) << p.output;
  }
  EXPECT_EQ(read_file(dir + "/t1.exr"), read_file(dir + "/t2.exr"));
}

TEST(Bake, FlatMeshBakes) {
  Mesh mesh;
  mesh.source = "flat";
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
  finish_and_validate(mesh);
  const Impostor impostor = bake_impostor(context(), mesh, at_resolution(32));
  EXPECT_EQ(impostor.views[1].width, 1);  // the x view samples (z, y): one texel deep in z
  expect_conservative(mesh, impostor);
}

TEST(Bake, DiskCoverHoldsTheDisk) {
  for (float reach : {0.5f, 1.0f, 2.4f, 7.41f, 26.41f}) {
    const std::vector<glm::ivec2> cover = disk_cover(reach);
    const int r = int(std::ceil(reach));
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di) {
        if (di * di + dj * dj > reach * reach) continue;
        bool covered = false;
        for (glm::ivec2 rect : cover) covered = covered || (std::abs(di) <= rect.x && std::abs(dj) <= rect.y);
        ASSERT_TRUE(covered) << "reach " << reach << " offset (" << di << ", " << dj << ")";
      }
  }
}

TEST(BakeInput, AbsurdResolutionIsRefusedWithTheMemory) {
  DeviceInfo device = context().info();
  device.global_memory = 1ull << 30;
  try {
    plan_bake(Bounds{glm::vec3(0), glm::vec3(1)}, at_resolution(16384), device);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_bake_parameters(at_resolution(0)), InputError);
  EXPECT_THROW(check_bake_parameters(at_resolution(100000)), InputError);
}

}  // namespace
}  // namespace triview::test
