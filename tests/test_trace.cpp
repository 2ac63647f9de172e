// The compute-path tracer against an independent dense march of the carved volume, and the
// hard cases: every output finite, iterations within the cap, no hang.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "bake/bake.hpp"
#include "bake/mesh/procedural.hpp"
#include "host/core/errors.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/render/iteration_stats.hpp"
#include "host/scene/scene.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"

namespace triview::test {
namespace {

const Impostor& baked(const std::string& name, int res = 64) {
  static std::map<std::pair<std::string, int>, Impostor> cache;
  auto found = cache.find({name, res});
  if (found != cache.end()) return found->second;
  BakeParameters parameters;
  parameters.resolution = res;
  parameters.radius = 8;
  return cache.emplace(std::pair{name, res}, bake_impostor(context(), procedural_mesh(name), parameters))
      .first->second;
}

Framebuffer render(const Scene& scene, const Impostor& impostor) {
  ComputeThreeView renderer(context(), scene, pack_assets({impostor}));
  return renderer.render(0);
}

// ---- the dense-march oracle --------------------------------------------------------------

bool carved(const Impostor& imp, const glm::dvec3& p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < imp.box.min[a] || p[a] > imp.box.max[a]) return false;
  const double bias = double(imp.parameters.epsilon) * imp.h;
  for (const ImpostorView& view : imp.views) {
    const int i =
        std::clamp(int(std::floor((p[view.axis_a] - imp.box.min[view.axis_a]) / imp.h)), 0, view.width - 1);
    const int j =
        std::clamp(int(std::floor((p[view.axis_b] - imp.box.min[view.axis_b]) / imp.h)), 0, view.height - 1);
    const std::size_t t = std::size_t(j) * view.width + i;
    if (!(view.near[t] - bias <= p[view.axis_d] && p[view.axis_d] <= view.far[t] + bias)) return false;
  }
  return true;
}

// First carved sample along the ray, steps of h/8; negative when none.
double oracle_hit(const Impostor& imp, const OracleRay& ray) {
  const double step = imp.h / 8;
  const auto [t0, t1] = box_span(imp.box, ray);
  for (double t = t0; t <= t1; t += step)
    if (carved(imp, ray.origin + t * ray.dir)) return t;
  return -1;
}

struct Agreement {
  int oracle_hits = 0, missed = 0, far_off = 0, extra = 0;
};

// Every pixel the oracle hits, the tracer hits, within one texel along the ray.
Agreement compare_with_oracle(const Scene& scene, const Impostor& imp, TraceMode mode) {
  Scene s = scene;
  s.render.mode = mode;
  const Framebuffer fb = render(s, imp);
  const glm::dmat4 to_world(s.objects[0].instances[0]);
  const glm::dmat4 to_object = glm::inverse(to_world);
  Agreement a;
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x) {
      const std::size_t i = std::size_t(y) * fb.width + x;
      const OracleRay ray = pixel_ray(s, x, y, to_object);
      const double expected = oracle_hit(imp, ray);
      const bool traced_hit = fb.instance_id[i] >= 0;
      if (expected < 0) {
        a.extra += traced_hit;
        continue;
      }
      ++a.oracle_hits;
      if (!traced_hit) {
        ++a.missed;
        continue;
      }
      const double t_object = object_distance(s, x, y, fb.depth[i], to_object);
      // Later than the dense march by more than a texel would mean a step over the surface.
      // Earlier is right when the tracer found a sliver of the carved volume thinner than the
      // march's h/8 steps: the oracle checks that the point there is carved (within float
      // rounding of a cell boundary).
      bool genuine = false;
      for (int k = -16; k <= 16 && !genuine; ++k)
        genuine = carved(imp, ray.origin + (t_object + k * imp.h / 1024) * ray.dir);
      if (t_object > expected + imp.h || (t_object < expected - imp.h && !genuine)) ++a.far_off;
    }
  return a;
}

struct View {
  const char* mesh;
  glm::vec3 eye;
  float fov = 40;
};

// Printed in test names as the mesh and the eye, not as raw bytes.
void PrintTo(const View& view, std::ostream* out) {
  *out << view.mesh << " from (" << view.eye.x << ", " << view.eye.y << ", " << view.eye.z << ")";
}

class TraceOracle : public ::testing::TestWithParam<View> {};

TEST_P(TraceOracle, HitsWhatADenseMarchHitsInEveryMode) {
  const View view = GetParam();
  const Impostor& imp = baked(view.mesh);
  const Scene scene = one_object_scene(view.eye, glm::vec3(0), 48, 48, view.fov);
  for (TraceMode mode : {TraceMode::df, TraceMode::cdf, TraceMode::cylinder}) {
    const Agreement a = compare_with_oracle(scene, imp, mode);
    EXPECT_GT(a.oracle_hits, 20) << "the view should see the object";
    EXPECT_EQ(a.missed, 0) << "mode " << int(mode) << ": pixels the oracle hits and the tracer misses";
    EXPECT_EQ(a.far_off, 0) << "mode " << int(mode) << ": hits more than one texel from the oracle's";
    // The tracer finds entries exactly; the oracle's h/8 samples may step over a thin sliver.
    EXPECT_LE(a.extra, a.oracle_hits / 50 + 2) << "mode " << int(mode);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Views, TraceOracle,
    ::testing::Values(View{"sphere", {2.2f, 1.1f, 2.9f}}, View{"torus", {0.3f, 3.2f, 1.4f}},
                      View{"interlocked_tori", {2.5f, 1.5f, -2.0f}}, View{"thin_plate", {2.5f, 0.15f, 1.8f}},
                      View{"thin_plate", {0.7f, 3.0f, 0.4f}}, View{"thin_plate", {3.0f, 0.06f, 0.3f}, 8},
                      View{"aircraft", {1.8f, 0.4f, 2.4f}}, View{"aircraft", {-2.6f, 1.9f, 0.3f}},
                      View{"aircraft", {0.2f, 0.05f, 3.0f}}, View{"tree", {2.0f, 0.8f, 2.2f}},
                      View{"truncated_sphere", {0.4f, 3.0f, 1.2f}}),
    [](const auto& info) { return std::string(info.param.mesh) + "_" + std::to_string(info.index); });
// (thin_plate_5 is the grazing one: 1.1 degrees above the plate's plane, zoomed in so that it
// covers several pixel rows.)

TEST(Trace, ModesAgreeOnHitsAndDepth) {
  const Impostor& imp = baked("interlocked_tori");
  Scene scene = one_object_scene({2.0f, 1.2f, 2.6f}, glm::vec3(0), 64, 64);
  std::vector<Framebuffer> frames;
  for (TraceMode mode : {TraceMode::df, TraceMode::cdf, TraceMode::cylinder}) {
    scene.render.mode = mode;
    frames.push_back(render(scene, imp));
  }
  for (std::size_t f = 1; f < frames.size(); ++f)
    for (std::size_t i = 0; i < frames[0].instance_id.size(); ++i) {
      ASSERT_EQ(frames[f].instance_id[i], frames[0].instance_id[i]) << "pixel " << i;
      if (frames[0].instance_id[i] >= 0) {
        ASSERT_NEAR(frames[f].depth[i], frames[0].depth[i], imp.h) << "pixel " << i;
      }
    }
}

TEST(Trace, CylindersTakeFewerIterationsThanDistancesAlone) {
  const Impostor& imp = baked("sphere", 128);
  Scene scene = one_object_scene({2.0f, 1.0f, 2.5f}, glm::vec3(0), 64, 64);
  double average[3];
  for (int mode = 0; mode < 3; ++mode) {
    scene.render.mode = TraceMode(mode);
    average[mode] = iteration_stats(render(scene, imp)).average;
  }
  EXPECT_LT(average[int(TraceMode::cdf)], average[int(TraceMode::df)]);
  EXPECT_LT(average[int(TraceMode::cylinder)], average[int(TraceMode::cdf)]);
}

// ---- hard cases -------------------------------------------------------------------------

void expect_hard_case(const Scene& scene, const Impostor& imp) {
  const Framebuffer fb = render(scene, imp);
  expect_finite_within_cap(fb, scene);
}

TEST(TraceHardCase, DirectionComponentsZeroAndMinusZero) {
  const Impostor& imp = baked("sphere");
  // Odd sizes put a pixel centre exactly on the axis: its ray has two zero components.
  for (glm::vec3 eye : {glm::vec3(0, 0, 4), glm::vec3(0, 0, -4), glm::vec3(4, 0, 0), glm::vec3(-4, 0, 0),
                        glm::vec3(0, 4, 0), glm::vec3(0, -4, 0)}) {
    const Scene scene = one_object_scene(eye, glm::vec3(0), 33, 33);
    const Framebuffer fb = render(scene, imp);
    expect_finite_within_cap(fb, scene);
    EXPECT_GE(fb.instance_id[16 * 33 + 16], 0) << "the axis ray must hit the sphere";
  }
}

TEST(TraceHardCase, RaysInAFacePlaneAlongAnEdgeThroughACorner) {
  const Impostor& imp = baked("thin_plate");
  const glm::vec3 lo = imp.box.min, hi = imp.box.max;
  for (auto [eye, target] : {std::pair{glm::vec3(lo.x, 0, 5), glm::vec3(lo.x, 0, 0)},        // face plane
                             std::pair{glm::vec3(lo.x, lo.y, 5), glm::vec3(lo.x, lo.y, 0)},  // edge
                             std::pair{glm::vec3(hi.x + 2, hi.y + 2, hi.z + 2), glm::vec3(hi)}})  // corner
    expect_hard_case(one_object_scene(eye, target, 33, 33), imp);
}

TEST(TraceHardCase, GrazingRays) {
  const Impostor& imp = baked("thin_plate");
  for (float elevation_deg : {0.0f, 0.05f, 0.5f, 2.0f}) {
    const float e = glm::radians(elevation_deg);
    expect_hard_case(one_object_scene({3 * std::cos(e), 3 * std::sin(e), 0.3f}, glm::vec3(0), 48, 48), imp);
  }
}

TEST(TraceHardCase, CameraInsideTheBox) {
  const Impostor& imp = baked("torus");
  for (glm::vec3 eye : {glm::vec3(0, 0, 0), glm::vec3(0.7f, 0, 0), glm::vec3(0.1f, 0.05f, 0.2f)})
    expect_hard_case(one_object_scene(eye, eye + glm::vec3(0.3f, 0.1f, -1), 40, 40, 90), imp);
}

TEST(TraceHardCase, CameraTenThousandObjectSizesAway) {
  const Impostor& imp = baked("sphere");
  expect_hard_case(one_object_scene({0, 0, 2e4f}, glm::vec3(0), 32, 32), imp);
  expect_hard_case(one_object_scene({0, 0, 2e4f}, glm::vec3(0), 32, 32, 0.01f), imp);  // zoomed in on it
}

TEST(TraceHardCase, SmallerThanAPixelAndLargerThanTheScreen) {
  const Impostor& imp = baked("sphere");
  expect_hard_case(one_object_scene({0, 0, 400}, glm::vec3(0), 16, 16), imp);
  const Scene inside_view = one_object_scene({0, 0, 1.02f}, glm::vec3(0), 32, 32, 120);
  const Framebuffer fb = render(inside_view, imp);
  expect_finite_within_cap(fb, inside_view);
  for (std::int32_t id : fb.instance_id) ASSERT_GE(id, 0) << "the sphere fills the screen";
}

TEST(TraceHardCase, FieldOfViewOneAndOneHundredSeventyDegrees) {
  const Impostor& imp = baked("torus");
  expect_hard_case(one_object_scene({0, 1, 60}, glm::vec3(0), 32, 32, 1), imp);
  expect_hard_case(one_object_scene({0, 1, 2.5f}, glm::vec3(0), 32, 32, 170), imp);
}

TEST(TraceHardCase, NonUniformScale) {
  const Impostor& imp = baked("interlocked_tori");
  Scene scene = one_object_scene({3, 2, 4}, glm::vec3(0), 48, 48);
  Transform t;
  t.scale = glm::vec3(2.5f, 0.3f, 1.2f);
  t.rotate_deg = glm::vec3(20, 35, -10);
  scene.objects[0].instances[0] = t.matrix();
  expect_hard_case(scene, imp);
  const Agreement a = compare_with_oracle(scene, imp, TraceMode::cylinder);
  EXPECT_GT(a.oracle_hits, 20);
  EXPECT_EQ(a.missed, 0);
  EXPECT_EQ(a.far_off, 0);
}

TEST(TraceHardCase, AnImpostorWithNothingBaked) {
  Impostor empty = baked("sphere");
  for (ImpostorView& view : empty.views)
    for (std::size_t t = 0; t < view.texels(); ++t) {
      view.near[t] = empty.box.max[view.axis_d];
      view.far[t] = empty.box.min[view.axis_d];
      view.dist[t] = float(view.width + view.height) * empty.h;
      view.cyl_front[t] = view.cyl_back[t] = 0;
    }
  for (TraceMode mode : {TraceMode::df, TraceMode::cdf, TraceMode::cylinder}) {
    Scene scene = one_object_scene({2, 1, 2}, glm::vec3(0), 32, 32);
    scene.render.mode = mode;
    const Framebuffer fb = render(scene, empty);
    expect_finite_within_cap(fb, scene);
    for (std::int32_t id : fb.instance_id) ASSERT_LT(id, 0);
  }
}

TEST(TraceHardCase, OneByOneAndOneByNImages) {
  const Impostor& imp = baked("torus");
  for (auto [w, h] : {std::pair{1, 1}, std::pair{1, 37}, std::pair{37, 1}, std::pair{2, 1}})
    expect_hard_case(one_object_scene({1.5f, 1, 2}, glm::vec3(0), w, h), imp);
}

TEST(TraceHardCase, TinyMinimumStepAndIterationCap) {
  const Impostor& imp = baked("tree");
  Scene scene = one_object_scene({2, 1, 2}, glm::vec3(0), 32, 32);
  scene.render.min_step = 0;
  scene.render.max_iterations = 3;
  expect_hard_case(scene, imp);
}

// ---- many instances ---------------------------------------------------------------------

TEST(Trace, InstancesNearestWinsAndIdsAreRight) {
  const Impostor& imp = baked("sphere");
  Scene scene = one_object_scene({0, 0, 12}, glm::vec3(0), 96, 48);
  scene.objects[0].instances = {
      glm::translate(glm::mat4(1.0f), glm::vec3(-3, 0, 0)),
      glm::translate(glm::mat4(1.0f), glm::vec3(3, 0, 0)),
      glm::translate(glm::mat4(1.0f), glm::vec3(4.2f, 0, -4.8f))};  // behind #1, on its line of sight
  const Framebuffer fb = render(scene, imp);
  expect_finite_within_cap(fb, scene);
  std::array<int, 3> seen{};
  for (std::int32_t id : fb.instance_id)
    if (id >= 0) ++seen[id];
  EXPECT_GT(seen[0], 50);
  EXPECT_GT(seen[1], 50);
  EXPECT_EQ(seen[2], 0) << "instance 2 lies wholly behind instance 1";
  EXPECT_LT(fb.instance_id[24 * 96 + 10], 0);               // between the left edge and sphere 0
  EXPECT_EQ(fb.instance_id[24 * 96 + 96 / 2 - 96 / 8], 0);  // left sphere
  EXPECT_EQ(fb.instance_id[24 * 96 + 96 / 2 + 96 / 8], 1);  // right sphere
}

TEST(Trace, OnlyTheEffectsAskedFor) {
  const Impostor& imp = baked("torus");
  Scene scene = one_object_scene({1.5f, 1.5f, 2}, glm::vec3(0), 32, 32);
  scene.effects.shading = Shading::none;
  scene.effects.texture = false;
  scene.effects.outputs = Outputs{true, false, false, false, false};
  ComputeThreeView renderer(context(), scene, pack_assets({imp}));
  EXPECT_TRUE(contains(renderer.variant(), "-DSHADING=0")) << renderer.variant();
  EXPECT_TRUE(contains(renderer.variant(), "-DTEXTURE=0")) << renderer.variant();
  EXPECT_TRUE(contains(renderer.variant(), "-DOUT_DEPTH=0")) << renderer.variant();
  const Framebuffer fb = renderer.render(0);
  EXPECT_TRUE(fb.depth.empty() && fb.normal.empty() && fb.iterations.empty() && fb.instance_id.empty());
  int hits = 0;
  for (const glm::vec4& c : fb.color)
    if (c.a == 1) {
      ++hits;
      ASSERT_EQ(c, glm::vec4(0.8f, 0.8f, 0.8f, 1)) << "unlit, untextured: the uniform grey";
    }
  EXPECT_GT(hits, 50);
}

TEST(Trace, SameBytesEveryRun) {
  const Impostor& imp = baked("interlocked_tori");
  const Scene scene = one_object_scene({2, 1.5f, 2.5f}, glm::vec3(0), 64, 64);
  const Framebuffer a = render(scene, imp), b = render(scene, imp);
  EXPECT_EQ(0, std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(a.color[0])));
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace triview::test
