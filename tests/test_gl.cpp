// The GL layer: contexts, the present pass (bit for bit), and the raster path against the
// compute path (both trace threeview_step.h, on different compilers, rasterizers and
// pipelines) and against the real geometry (the independent ground truth).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "bake/bake.hpp"
#include "bake/mesh/mesh_loader.hpp"
#include "bake/mesh/procedural.hpp"
#include "display/gl/presenter.hpp"
#include "display/raster/raster_geometry.hpp"
#include "display/raster/raster_threeview.hpp"
#include "host/core/frame_compare.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/scene/trace_assets.hpp"
#include "tests/gl_support.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

struct Subject {
  Mesh mesh;
  Impostor impostor;
};

const Subject& subject(const std::string& source, int res) {
  static std::map<std::pair<std::string, int>, Subject> cache;
  auto found = cache.find({source, res});
  if (found != cache.end()) return found->second;
  Subject s;
  s.mesh = load_mesh_or_builtin(source);
  BakeParameters parameters;
  parameters.resolution = res;
  s.impostor = bake_impostor(context(), s.mesh, parameters);
  return cache.emplace(std::pair{source, res}, std::move(s)).first->second;
}

// A camera looking at the box's centre from `direction`, far enough to frame all of it.
Scene framed_scene(const Impostor& imp, glm::vec3 direction, int size, float distance_factor = 2.2f) {
  Scene scene;
  const glm::vec3 centre = 0.5f * (imp.box.min + imp.box.max);
  const float radius = 0.5f * glm::length(imp.box.extent());
  scene.camera.position = centre + glm::normalize(direction) * radius * distance_factor * 1.5f;
  scene.camera.target = centre;
  scene.camera.up = std::abs(glm::normalize(direction).y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  scene.camera.width = scene.camera.height = size;
  scene.camera.fov_y_deg = 40;
  scene.camera.near_plane = 1e-3f * radius;
  scene.camera.far_plane = 100 * radius;
  scene.lights.push_back(DirectionalLight{glm::normalize(glm::vec3(-1, -2, -1.5f)), glm::vec3(1)});
  scene.lights.push_back(
      DirectionalLight{glm::normalize(glm::vec3(1, 0.5f, 0.2f)), glm::vec3(0.4f, 0.3f, 0.2f)});
  scene.effects.shading = Shading::phong;
  scene.effects.outputs = Outputs{true, true, true, true, true};
  scene.render.background = glm::vec4(0.1f, 0.1f, 0.15f, 1);
  scene.objects.resize(1);
  scene.objects[0].name = "object";
  scene.objects[0].instances.push_back(glm::mat4(1.0f));
  return scene;
}

void expect_finite(const Framebuffer& fb) {
  const std::size_t n = std::size_t(fb.width) * fb.height;
  ASSERT_EQ(fb.color.size(), n);
  ASSERT_EQ(fb.depth.size(), n);
  ASSERT_EQ(fb.normal.size(), n);
  ASSERT_EQ(fb.instance_id.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(std::isfinite(fb.color[i][k])) << "colour of pixel " << i;
    ASSERT_TRUE(std::isfinite(fb.depth[i]) && std::isfinite(fb.gl_depth[i])) << "depth of pixel " << i;
    ASSERT_TRUE(fb.gl_depth[i] >= 0 && fb.gl_depth[i] <= 1) << "window depth of pixel " << i;
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(fb.normal[i][k])) << "normal of pixel " << i;
    ASSERT_GE(fb.iterations[i], 0);
  }
}

struct Agreement {
  FrameComparison c;
  std::size_t covered = 0;
};

// Compute vs raster 3-view on one scene: the thresholds, every buffer finite.
// Returns the pixels the compute path covers.
std::size_t expect_paths_agree(const Scene& scene, const std::vector<Impostor>& impostors, float texel,
                               const std::string& what) {
  gl_context();
  const TraceAssets assets = pack_assets(impostors);
  ComputeThreeView compute(context(), scene, assets);
  RasterThreeView raster(scene, assets);
  const Framebuffer a = compute.render(0);
  const Framebuffer b = raster.render(0);
  expect_finite(a);
  expect_finite(b);
  const FrameComparison c = compare_frames(a, b);
  EXPECT_LE(c.silhouette_mismatch_percent, 0.5) << what << ": " << c.either - c.both << " of " << c.either;
  EXPECT_GE(c.color_psnr, 40.0) << what;
  EXPECT_LE(c.depth_max, texel) << what << ": depth RMSE " << c.depth_rmse;
  // Where both hit, the same instance.
  for (std::size_t i = 0; i < a.instance_id.size(); ++i) {
    if (a.instance_id[i] >= 0 && b.instance_id[i] >= 0) {
      EXPECT_EQ(a.instance_id[i], b.instance_id[i]) << what << ": pixel " << i;
      if (a.instance_id[i] != b.instance_id[i]) break;
    }
  }
  return c.covered_a;
}

const std::vector<glm::vec3> kViews = {
    {1, 0.6f, 0.8f}, {-0.7f, 0.3f, -1}, {0.2f, -1, 0.4f}, {0, 0, 1}, {1, 0, 0}};

TEST(GlContext, OpensOpenGL45Core) {
  GlContext& context = gl_context();
  EXPECT_TRUE(context.backend().starts_with("EGL") || context.backend() == "OSMesa") << context.backend();
  GLint major = 0, minor = 0, profile = 0;
  gl::glGetIntegerv(GL_MAJOR_VERSION, &major);
  gl::glGetIntegerv(GL_MINOR_VERSION, &minor);
  gl::glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 45) << context.description();
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT) << context.description();
}

TEST(GlContext, OsmesaAlsoOpensOne) {
  // A second, OSMesa context works beside the first; the shared one is made current again.
  {
    GlContext osmesa(GlBackend::osmesa);
    EXPECT_EQ(osmesa.backend(), "OSMesa");
    EXPECT_TRUE(contains(osmesa.description(), "4.5")) << osmesa.description();
  }
  gl_context();
}

TEST(GlContext, BadBackendNameIsAnInputError) {
  EXPECT_THROW(parse_gl_backend("vulkan"), InputError);
  EXPECT_EQ(parse_gl_backend("egl"), GlBackend::egl);
  EXPECT_EQ(parse_gl_backend("auto"), GlBackend::automatic);
}

bool same_bits(const void* a, const void* b, std::size_t bytes) { return std::memcmp(a, b, bytes) == 0; }

TEST(Present, RoundTripIsBitIdentical) {
  gl_context();
  const Subject& s = subject("builtin:interlocked_tori", 64);
  Scene scene = framed_scene(s.impostor, {1, 0.6f, 0.8f}, 96);
  scene.camera.width = 131;  // odd sizes: no row padding hides anything
  scene.camera.height = 77;
  ComputeThreeView compute(context(), scene, pack_assets({s.impostor}));
  Framebuffer direct = compute.render(0);
  direct.color[5] = glm::vec4(-3.5f, 1e30f, 1e-40f, 7);  // out of [0, 1], huge and denormal survive too
  Presenter presenter;
  const Framebuffer shown = presenter.round_trip(direct);
  const std::size_t n = direct.color.size();
  ASSERT_EQ(shown.color.size(), n);
  EXPECT_TRUE(same_bits(shown.color.data(), direct.color.data(), n * sizeof(glm::vec4)));
  EXPECT_TRUE(same_bits(shown.depth.data(), direct.depth.data(), n * sizeof(float)));
  EXPECT_TRUE(same_bits(shown.gl_depth.data(), direct.gl_depth.data(), n * sizeof(float)));
  EXPECT_TRUE(same_bits(shown.normal.data(), direct.normal.data(), n * sizeof(glm::vec3)));
  EXPECT_EQ(shown.iterations, direct.iterations);
  EXPECT_EQ(shown.instance_id, direct.instance_id);
}

class BuiltinAgreement : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltinAgreement, ComputeAndRasterThreeViewAgreeFromSeveralViews) {
  const Subject& s = subject("builtin:" + GetParam(), 128);
  for (const glm::vec3& view : kViews) {
    const std::string what = GetParam() + " from (" + std::to_string(view.x) + ", " + std::to_string(view.y) +
                             ", " + std::to_string(view.z) + ")";
    const std::size_t covered =
        expect_paths_agree(framed_scene(s.impostor, view, 128), {s.impostor}, s.impostor.h, what);
    // Only the thin plate may vanish, edge-on along an axis.
    if (GetParam() != "thin_plate" || (view.x != 0 && view.z != 0)) {
      EXPECT_GT(covered, 100u) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Procedural, BuiltinAgreement, ::testing::ValuesIn(procedural_names()));

std::string shared_model(const std::string& name) {
  const std::filesystem::path file = std::filesystem::path(TRIVIEW_SHARED_MODELS) / name;
  return std::filesystem::exists(file) ? file.string() : std::string();
}

TEST(ModelAgreement, BunnyFromSeveralViews) {
  const std::string file = shared_model("stanford-bunny.obj");
  if (file.empty())
    GTEST_SKIP() << "stanford-bunny.obj is absent: the shared test models are not beside this checkout";
  const Subject& s = subject(file, 256);
  for (const glm::vec3& view : kViews)
    EXPECT_GT(expect_paths_agree(framed_scene(s.impostor, view, 192), {s.impostor}, s.impostor.h, "bunny"),
              1000u);
}

TEST(ModelAgreement, F16FromSeveralViews) {
  const std::string file = shared_model("f16.obj");
  if (file.empty()) GTEST_SKIP() << "f16.obj is absent: the shared test models are not beside this checkout";
  const Subject& s = subject(file, 256);
  for (const glm::vec3& view : kViews)
    EXPECT_GT(expect_paths_agree(framed_scene(s.impostor, view, 192), {s.impostor}, s.impostor.h, "F-16"),
              300u);
}

TEST(ModelAgreement, BunnyImpostorCoversItsGeometry) {
  const std::string file = shared_model("stanford-bunny.obj");
  if (file.empty())
    GTEST_SKIP() << "stanford-bunny.obj is absent: the shared test models are not beside this checkout";
  gl_context();
  const Subject& s = subject(file, 256);
  for (const glm::vec3& view : kViews) {
    const Scene scene = framed_scene(s.impostor, view, 256);
    RasterThreeView impostor(scene, pack_assets({s.impostor}));
    RasterGeometry geometry(scene, {s.mesh});
    const Framebuffer a = impostor.render(0), b = geometry.render(0);
    expect_finite(b);
    const FrameComparison c = compare_frames(a, b);
    EXPECT_GE(c.iou, 0.98) << "view (" << view.x << ", " << view.y << ", " << view.z << ")";
    // The carved volume holds every surface point, so where both cover a pixel the impostor
    // is hit no later than the geometry (beyond float slack).
    std::size_t later = 0;
    for (std::size_t i = 0; i < a.depth.size(); ++i)
      if (a.instance_id[i] >= 0 && b.instance_id[i] >= 0)
        later += a.depth[i] > b.depth[i] + 0.05f * s.impostor.h;
    EXPECT_EQ(later, 0u) << "of " << c.both << " pixels both cover";
  }
}

// The geometry path against an analytic answer: a sphere's silhouette is a disc whose
// angular radius is asin(r / distance), its nearest point at distance - r.
TEST(RasterGeometry, SphereMatchesTheAnalyticSilhouetteAndDepth) {
  gl_context();
  Mesh sphere = procedural_mesh("sphere");
  float r = 0;
  for (const glm::vec3& p : sphere.positions) r = std::max(r, glm::length(p));
  Scene scene;
  scene.camera.position = glm::vec3(0, 0, 4);
  scene.camera.width = scene.camera.height = 201;
  scene.camera.fov_y_deg = 40;
  scene.effects.outputs = Outputs{true, true, true, true, true};
  scene.objects.resize(1);
  scene.objects[0].instances.push_back(glm::mat4(1.0f));
  RasterGeometry geometry(scene, {sphere});
  const Framebuffer fb = geometry.render(0);
  expect_finite(fb);
  const float tan_half = std::tan(glm::radians(20.0f));
  const float disc = std::tan(std::asin(r / 4.0f)) / tan_half * 100.5f;  // radius in pixels
  std::size_t wrong = 0, boundary = 0;
  for (int y = 0; y < 201; ++y)
    for (int x = 0; x < 201; ++x) {
      const float radius = std::hypot(x - 100.0f, y - 100.0f);
      const bool inside = radius < disc;
      if (std::abs(radius - disc) < 2.0f) {
        ++boundary;  // a tessellated sphere is a polygon there
        continue;
      }
      wrong += inside != (fb.instance_id[std::size_t(y) * 201 + x] >= 0);
    }
  EXPECT_EQ(wrong, 0u) << boundary << " boundary pixels skipped";
  EXPECT_NEAR(fb.depth[100 * 201 + 100], 4.0f - r, 1e-3f);
  EXPECT_NEAR(fb.normal[100 * 201 + 100].z, 1.0f, 1e-2f);
}

TEST(RasterGeometry, InstancesOfTwoObjectsKeepTheirIds) {
  gl_context();
  const Subject& a = subject("builtin:sphere", 64);
  const Subject& b = subject("builtin:torus", 64);
  Scene scene = framed_scene(a.impostor, {0.2f, 0.4f, 1}, 160, 4);
  scene.objects.resize(2);
  scene.objects[0].instances = {glm::translate(glm::mat4(1), glm::vec3(-2.5f, 1.2f, 0)),
                                glm::translate(glm::mat4(1), glm::vec3(2.5f, 1.2f, 0))};
  scene.objects[1].name = "torus";
  scene.objects[1].instances = {
      glm::translate(glm::mat4(1), glm::vec3(-2.5f, -1.4f, 0)),
      glm::scale(glm::translate(glm::mat4(1), glm::vec3(2.5f, -1.4f, 0)), glm::vec3(-1, 1, 1))};
  ComputeThreeView compute(context(), scene, pack_assets({a.impostor, b.impostor}));
  RasterGeometry geometry(scene, {a.mesh, b.mesh});
  const Framebuffer c = compute.render(0), g = geometry.render(0);
  expect_finite(g);
  std::size_t seen[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < g.instance_id.size(); ++i) {
    if (g.instance_id[i] >= 0) ++seen[std::min(3, g.instance_id[i])];
    if (c.instance_id[i] >= 0 && g.instance_id[i] >= 0) {
      ASSERT_EQ(c.instance_id[i], g.instance_id[i]) << "pixel " << i;
    }
  }
  for (int id = 0; id < 4; ++id) EXPECT_GT(seen[id], 200u) << "instance " << id;
  EXPECT_GE(compare_frames(c, g).iou, 0.95);
}

TEST(RasterThreeView, CameraInsideTheBoxStillTraces) {
  const Subject& s = subject("builtin:tree", 128);
  Scene scene = framed_scene(s.impostor, {1, 0.2f, 0.3f}, 96);
  scene.camera.position = 0.5f * (s.impostor.box.min + s.impostor.box.max) + glm::vec3(0.02f, 0.05f, 0.6f);
  scene.camera.target = scene.camera.position + glm::vec3(-0.3f, -0.2f, -1);
  scene.camera.fov_y_deg = 100;
  EXPECT_GT(expect_paths_agree(scene, {s.impostor}, s.impostor.h, "camera inside the box"), 100u);
}

TEST(RasterThreeView, InstancesMirroredAndScaledAgreeWithCompute) {
  const Subject& s = subject("builtin:aircraft", 128);
  Scene scene = framed_scene(s.impostor, {0.3f, 0.8f, 1}, 160, 4);
  scene.objects[0].instances.clear();
  for (int i = 0; i < 9; ++i) {
    glm::mat4 m = glm::translate(glm::mat4(1), glm::vec3((i % 3 - 1) * 2.2f, 0, (i / 3 - 1) * 2.2f));
    m = glm::rotate(m, float(i) * 0.7f, glm::vec3(0, 1, 0));
    m = glm::scale(m, i == 4 ? glm::vec3(-1, 1, 1) : glm::vec3(0.8f + 0.05f * float(i)));  // one mirrored
    scene.objects[0].instances.push_back(m);
  }
  EXPECT_GT(expect_paths_agree(scene, {s.impostor}, 1.25f * s.impostor.h, "nine instances"), 1000u);
}

TEST(RasterThreeView, TwoObjectsOfDifferentImpostors) {
  const Subject& a = subject("builtin:torus", 64);
  const Subject& b = subject("builtin:truncated_sphere", 64);
  Scene scene = framed_scene(a.impostor, {0.4f, 0.5f, 1}, 128, 3);
  scene.objects.resize(2);
  scene.objects[1].name = "second";
  scene.objects[1].instances = {glm::translate(glm::mat4(1), glm::vec3(1.2f, 0.3f, -0.5f))};
  EXPECT_GT(expect_paths_agree(scene, {a.impostor, b.impostor}, std::max(a.impostor.h, b.impostor.h),
                               "two objects"),
            1000u);
}

}  // namespace
}  // namespace triview::test
