// The crowd passes against CPU references: the LOD map against the frustum clipped from the
// projection matrix, detail thresholds, compaction, billboard view selection against brute
// force, the update pass over many frames, the depth test, tiers against each other, the
// skinning and the atlas against analytic geometry; N = 0, 1 and 2^20.
#include <OpenImageIO/strutil.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "bake/billboard_atlas.hpp"
#include "bake/mesh/procedural.hpp"
#include "bake/mesh/skinned_model.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/core/memory_budget.hpp"
#include "host/render/compute_crowd.hpp"
#include "host/scene/scene.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"

namespace triview::test {
namespace {

// A small atlas keeps each test's bake short.
const char* kSmallAtlas = R"("atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 16})";

Scene crowd_scene(
    const std::string& crowd,
    const std::string& camera =
        R"({"position": [0, 8, 40], "target": [0, 0, 0], "width": 160, "height": 120, "far": 200})") {
  return parse_scene(R"({"camera": )" + camera + R"(, "crowd": {)" + crowd + "}}", "crowd.json");
}

ComputeCrowd make_renderer(const Scene& scene, ComputeCrowd::Options options = {}) {
  return ComputeCrowd(context(), scene, load_crowd_assets(*scene.crowd, "crowd.json"), options);
}

// ---- LOD map -------------------------------------------------------------------------------

using Polygon = std::vector<glm::vec2>;  // (x, z), convex

// Keeps the part of `poly` where a x + c z + k >= 0 (Sutherland-Hodgman, one plane).
Polygon clip(const Polygon& poly, float a, float c, float k) {
  Polygon out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    const float dp = a * p.x + c * p.y + k, dq = a * q.x + c * q.y + k;
    if (dp >= 0) out.push_back(p);
    if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
  return out;
}

// Signed distance from p into the convex polygon (positive inside); -inf for an empty one.
float inside_distance(const Polygon& poly, glm::vec2 p) {
  if (poly.size() < 3) return -INFINITY;
  float area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    area += a.x * b.y - b.x * a.y;
  }
  float d = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::vec2 a = poly[i], b = poly[(i + 1) % poly.size()], e = b - a;
    if (glm::length(e) < 1e-9f) continue;
    const float cross = e.x * (p.y - a.y) - e.y * (p.x - a.x);
    d = std::min(d, (area > 0 ? cross : -cross) / glm::length(e));
  }
  return d;
}

// The frustum's planes from the GL projection and view matrices (Gribb and Hartmann), an
// independent derivation from the renderer's own, cut with y = center_y and widened by r.
Polygon frustum_polygon(const Camera& camera, const CrowdFrame& f) {
  const glm::mat4 m = glm::perspective(glm::radians(camera.fov_y_deg), float(camera.width) / camera.height,
                                       camera.near_plane, camera.far_plane) *
                      glm::lookAt(camera.position, camera.target, camera.up);
  const glm::vec4 row[4] = {
      glm::vec4(m[0][0], m[1][0], m[2][0], m[3][0]), glm::vec4(m[0][1], m[1][1], m[2][1], m[3][1]),
      glm::vec4(m[0][2], m[1][2], m[2][2], m[3][2]), glm::vec4(m[0][3], m[1][3], m[2][3], m[3][3])};
  Polygon poly = {{f.area_min[0], f.area_min[1]},
                  {f.area_max[0], f.area_min[1]},
                  {f.area_max[0], f.area_max[1]},
                  {f.area_min[0], f.area_max[1]}};
  for (int k = 0; k < 6; ++k) {
    const glm::vec4 p = k % 2 ? row[3] - row[k / 2] : row[3] + row[k / 2];
    const float len = glm::length(glm::vec3(p));
    poly = clip(poly, p.x / len, p.z / len, (p.y * f.center_y + p.w) / len + f.radius);
  }
  return poly;
}

void check_lod_map(const std::string& camera_json, int map_size = 96) {
  const Scene scene = crowd_scene(
      R"("count": 64, "lod": {"map_size": )" + std::to_string(map_size) + "}, " + kSmallAtlas, camera_json);
  ComputeCrowd renderer = make_renderer(scene);
  renderer.select();
  const std::vector<float> map = renderer.passes().lod_map();
  const CrowdFrame f = renderer.frame_params();
  const Polygon poly = frustum_polygon(scene.camera, f);
  const glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
  const float texel = (f.area_max[0] - f.area_min[0]) / f.lod_size;
  int inside = 0, outside = 0;
  for (int j = 0; j < f.lod_size; ++j)
    for (int i = 0; i < f.lod_size; ++i) {
      const glm::vec2 p(f.area_min[0] + (i + 0.5f) * (f.area_max[0] - f.area_min[0]) / f.lod_size,
                        f.area_min[1] + (j + 0.5f) * (f.area_max[1] - f.area_min[1]) / f.lod_size);
      const float w = map[std::size_t(j) * f.lod_size + i];
      ASSERT_TRUE(std::isfinite(w));
      const float d = inside_distance(poly, p);
      if (std::abs(d) < 1e-3f * texel) continue;  // on the polygon's edge: either answer
      if (d > 0) {
        const float z = glm::dot(glm::vec3(p.x, f.center_y, p.y) - scene.camera.position, forward);
        const float expected = std::clamp((f.far_plane - z) / f.far_plane, 0.0f, 1.0f);  // equation 1
        EXPECT_NEAR(w, expected, 2e-5f) << "texel " << i << "," << j;
        ++inside;
      } else {
        EXPECT_EQ(w, 0.0f) << "texel " << i << "," << j << " lies outside the frustum polygon";
        ++outside;
      }
    }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

TEST(CrowdLodMap, MatchesClippedFrustumAndEquationOne) {
  check_lod_map(R"({"position": [0, 8, 40], "target": [0, 0, 0], "width": 160, "height": 120, "far": 120})");
}
TEST(CrowdLodMap, ObliqueCameraLookingAcross) {
  // A map size that is no multiple of 8: the texels a row's last work-item holds.
  check_lod_map(
      R"({"position": [-45, 3, 10], "target": [20, 0, -30], "fov_y": 70, "width": 200, "height": 90, "far": 80})",
      101);
}
TEST(CrowdLodMap, LookingStraightDown) {
  check_lod_map(R"({"position": [5, 60, 0], "target": [5, 0, 0.001], "up": [0, 0, -1], "far": 300})");
}

// ---- detail selection and compaction --------------------------------------------------------

// The paper's rule (magnification 0): geometry above the threshold. With magnification m > 0
// only where the impostor would be magnified too: taller on screen than m times its cell (or
// at or behind the camera's plane, nearer than any such depth).
TEST(CrowdDetail, ThresholdsAtAndAroundTheirValues) {
  for (const auto& [visibility, magnification] : {std::pair{0.0f, 0.0f}, {0.2f, 0.0f}, {0.0f, 0.5f}}) {
    const Scene scene = crowd_scene(
        // 3003: not a multiple of the eight characters a detail work-item takes.
        std::string(R"("count": 3003, "lod": {"map_size": 4, "visibility": )") + std::to_string(visibility) +
        ", \"magnification\": " + std::to_string(magnification) + "}, " + kSmallAtlas);
    ComputeCrowd renderer = make_renderer(scene);
    const float t = 0.95f;
    ASSERT_EQ(scene.crowd->threshold, t);
    const std::vector<float> map = {t,
                                    std::nextafter(t, 0.0f),
                                    std::nextafter(t, 1.0f),
                                    1.0f,
                                    0.0f,
                                    visibility,
                                    std::nextafter(visibility, 1.0f),
                                    0.5f,
                                    0.949f,
                                    0.951f,
                                    1e-7f,
                                    t,
                                    visibility,
                                    0.99f,
                                    0.3f,
                                    0.0f};
    const CrowdCounts counts = renderer.select(&map);
    const std::vector<std::uint8_t> tiers = renderer.passes().tiers();
    const std::vector<CrowdCharacter> characters = renderer.passes().characters();
    const CrowdFrame f = renderer.frame_params();
    std::uint32_t impostors = 0, geometry = 0, magnified_geometry = 0;
    for (std::size_t i = 0; i < characters.size(); ++i) {
      auto texel = [&](float v, int axis) {
        return std::clamp(int(std::floor((v - f.area_min[axis]) / (f.area_max[axis] - f.area_min[axis]) * 4)),
                          0, 3);
      };
      const float w = map[std::size_t(texel(characters[i].z, 1)) * 4 + texel(characters[i].x, 0)];
      const Camera& camera = scene.camera;
      const glm::vec3 forward = glm::normalize(camera.target - camera.position);
      const float depth =
          glm::dot(glm::vec3(characters[i].x, f.center_y, characters[i].z) - camera.position, forward);
      const float pixels = renderer.passes().assets().atlas.model_height * float(camera.height) / 2 /
                           (std::tan(glm::radians(camera.fov_y_deg) / 2) * depth);
      const float limit = float(f.cell) * magnification;
      // On the edge (to rounding) either tier is right.
      const bool edge = magnification > 0 && w > t && std::abs(pixels - limit) < 1e-3f * limit;
      const bool magnified =
          magnification == 0 || depth <= 0 || pixels > limit || (edge && tiers[i] == CROWD_TIER_GEOMETRY);
      magnified_geometry += magnification > 0 && w > t && magnified;
      const int expected = w > t && magnified ? CROWD_TIER_GEOMETRY
                           : w > visibility   ? CROWD_TIER_IMPOSTOR
                                              : CROWD_TIER_CULLED;
      ASSERT_EQ(int(tiers[i]), expected) << "character " << i << " at weight " << w;
      impostors += expected == CROWD_TIER_IMPOSTOR;
      geometry += expected == CROWD_TIER_GEOMETRY;
    }
    EXPECT_EQ(counts.impostors, impostors);
    EXPECT_EQ(counts.geometry, geometry);
    EXPECT_GT(impostors, 0u);
    EXPECT_GT(geometry, 0u);
    if (magnification > 0) {
      EXPECT_GT(magnified_geometry, 0u);
    }
  }
}

TEST(CrowdCompaction, ListsHoldEachTierInOrderAndCountsMatch) {
  for (long long count : {1ll, 255ll, 256ll, 257ll, 5000ll}) {
    const Scene scene = crowd_scene(
        "\"count\": " + std::to_string(count) + ", " + kSmallAtlas,
        R"({"position": [0, 2, 30], "target": [0, 0, 0], "width": 160, "height": 120, "far": 60})");
    ComputeCrowd renderer = make_renderer(scene);
    const CrowdCounts counts = renderer.select();
    const std::vector<std::uint8_t> tiers = renderer.passes().tiers();
    const std::vector<std::int32_t> list = renderer.passes().list();
    std::vector<std::int32_t> impostors, geometry;
    for (std::size_t i = 0; i < tiers.size(); ++i) {
      ASSERT_LE(tiers[i], 2);
      if (tiers[i] == CROWD_TIER_IMPOSTOR) impostors.push_back(std::int32_t(i));
      if (tiers[i] == CROWD_TIER_GEOMETRY) geometry.push_back(std::int32_t(i));
    }
    ASSERT_EQ(counts.impostors, impostors.size()) << count;
    ASSERT_EQ(counts.geometry, geometry.size()) << count;
    for (std::size_t k = 0; k < impostors.size(); ++k) ASSERT_EQ(list[k], impostors[k]);
    for (std::size_t k = 0; k < geometry.size(); ++k) ASSERT_EQ(list[list.size() - 1 - k], geometry[k]);
  }
}

TEST(CrowdCompaction, OneTierHasNoGeometryAndCullsByFrustum) {
  const Scene scene = crowd_scene(std::string(R"("count": 4000, "lod": {"tiers": 1}, )") + kSmallAtlas);
  ComputeCrowd renderer = make_renderer(scene);
  const CrowdCounts counts = renderer.select();
  EXPECT_EQ(counts.geometry, 0u);
  // The same crowd with two tiers: its visible characters are the union of both tiers,
  // within the LOD map's texel rounding.
  const Scene two = crowd_scene(std::string(R"("count": 4000, "lod": {"map_size": 2048}, )") + kSmallAtlas);
  ComputeCrowd renderer2 = make_renderer(two);
  const CrowdCounts c2 = renderer2.select();
  EXPECT_NEAR(double(counts.impostors), double(c2.impostors + c2.geometry), 0.01 * counts.impostors + 3);
  bool skipped = false;
  for (const std::string& s : renderer.skipped()) skipped |= contains(s, "LOD map and geometry");
  EXPECT_TRUE(skipped);
}

// ---- billboard view selection ----------------------------------------------------------------

void check_view_selection(bool hemisphere, int slices, int stacks) {
  const Scene scene = crowd_scene("\"count\": 1, \"atlas\": {\"slices\": " + std::to_string(slices) +
                                  ", \"stacks\": " + std::to_string(stacks) + ", \"frames\": 1, \"cell\": 4" +
                                  (hemisphere ? ", \"hemisphere\": true}" : "}"));
  ComputeCrowd renderer = make_renderer(scene);
  const BillboardAtlas& atlas = renderer.passes().assets().atlas;
  std::mt19937 random(7);
  std::normal_distribution<float> normal;
  std::vector<glm::vec3> directions;
  for (int k = 0; k < 20000; ++k)
    directions.push_back(glm::normalize(glm::vec3(normal(random), normal(random), normal(random))));
  // Hard cases: the poles, the horizon, exactly on slice and stack centres and boundaries.
  for (int i = 0; i < slices; ++i)
    for (int j = 0; j < stacks; ++j) {
      directions.push_back(atlas.view_direction(i, j));
      const float a = glm::two_pi<float>() * (i + 0.5f) / slices;
      const float e = atlas.elevation_min() + j * atlas.elevation_step();
      directions.push_back(glm::vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)));
    }
  directions.push_back({0, 1, 0});
  directions.push_back({0, -1, 0});
  directions.push_back({1, 0, 0});
  const std::vector<glm::ivec2> views = renderer.probe_views(directions);
  int exact = 0;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    float best = -2;
    glm::ivec2 best_view(-1);
    for (int i = 0; i < slices; ++i)
      for (int j = 0; j < stacks; ++j) {
        const float d = glm::dot(directions[k], atlas.view_direction(i, j));
        if (d > best) best = d, best_view = {i, j};
      }
    const glm::ivec2 v = views[k];
    ASSERT_TRUE(v.x >= 0 && v.x < slices && v.y >= 0 && v.y < stacks) << k;
    const float chosen = glm::dot(directions[k], atlas.view_direction(v.x, v.y));
    ASSERT_GE(chosen, best - 2e-5f) << "direction " << k << ": chose " << v.x << "," << v.y << ", best "
                                    << best_view.x << "," << best_view.y;
    exact += v == best_view;
  }
  EXPECT_GT(exact, int(0.99 * directions.size()));
}

TEST(CrowdBillboard, ViewSelectionMatchesBruteForceSphere) { check_view_selection(false, 16, 8); }
TEST(CrowdBillboard, ViewSelectionMatchesBruteForceHemisphere) { check_view_selection(true, 16, 8); }
TEST(CrowdBillboard, ViewSelectionOddCounts) { check_view_selection(false, 5, 3); }
TEST(CrowdBillboard, ViewSelectionOneView) { check_view_selection(true, 1, 1); }

// ---- update pass ---------------------------------------------------------------------------------

// The behaviours written out again, frame by frame, from the README's description.
void reference_step(const CrowdUpdateParams& p, std::vector<CrowdCharacter>& crowd) {
  for (std::size_t i = 0; i < crowd.size(); ++i) {
    CrowdCharacter& c = crowd[i];
    const auto id = std::uint32_t(i);
    std::uint32_t heading = c.pose >> 16, phase = c.pose & 0xffff;
    if (p.behavior == CROWD_BEHAVIOR_SPIN)
      heading = std::uint32_t(int(heading) + crowd_spin_step(p.seed, id));
    if (p.behavior == CROWD_BEHAVIOR_WALK) {
      const float step = p.walk_step * float(crowd_factor256(p.seed, id, CROWD_VARY_SPEED)) / 256.0f;
      const bool east = heading == 0x4000;
      c.x = east ? c.x + step : c.x - step;
      if (east && c.x >= p.region_max) heading = 0xc000;
      if (!east && c.x <= p.region_min) heading = 0x4000;
    }
    if (p.animate)
      phase += (p.phase_step *
                crowd_factor256(p.seed, id,
                                p.behavior == CROWD_BEHAVIOR_WALK ? CROWD_VARY_SPEED : CROWD_VARY_RATE)) >>
               8;
    c.pose = ((heading & 0xffff) << 16) | (phase & 0xffff);
  }
}

void check_update(const std::string& behavior) {
  const Scene scene =
      crowd_scene(R"("count": 3001, "seed": 99, "speed": 3, "area": {"min": [-6, -6], "max": [6, 6]},
                                  "behavior": ")" +
                  behavior + "\", " + kSmallAtlas);
  ComputeCrowd renderer = make_renderer(scene);
  std::vector<CrowdCharacter> expected = CrowdPasses::initial_characters(*scene.crowd);
  const CrowdUpdateParams p = CrowdPasses::update_params(*scene.crowd, renderer.passes().assets().atlas);
  ASSERT_GT(p.phase_step, 0u);
  int turns = 0;
  for (int frame = 1; frame <= 400; ++frame) {
    const std::vector<CrowdCharacter> before = expected;
    reference_step(p, expected);
    for (std::size_t i = 0; i < expected.size(); ++i)
      turns += (before[i].pose >> 16) != (expected[i].pose >> 16);
    if (frame % 57 != 0 && frame != 400) continue;
    renderer.passes().advance_to(frame);
    const std::vector<CrowdCharacter> got = renderer.passes().characters();
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].x, expected[i].x) << behavior << " frame " << frame << " character " << i;
      ASSERT_EQ(got[i].z, expected[i].z) << behavior << " frame " << frame << " character " << i;
      ASSERT_EQ(got[i].pose, expected[i].pose) << behavior << " frame " << frame << " character " << i;
      ASSERT_TRUE(std::isfinite(got[i].x) && std::isfinite(got[i].z));
    }
  }
  EXPECT_GT(turns, 1000) << "the behaviour should turn characters many times over 400 frames";
  // Far ahead in one call (more frames than one update pass takes): the same as single steps.
  for (int frame = 401; frame <= 1000; ++frame) reference_step(p, expected);
  ComputeCrowd fresh = make_renderer(scene);
  fresh.passes().advance_to(1000);
  const std::vector<CrowdCharacter> far = fresh.passes().characters();
  for (std::size_t i = 0; i < far.size(); ++i) {
    ASSERT_EQ(far[i].x, expected[i].x) << behavior << " frame 1000 character " << i;
    ASSERT_EQ(far[i].pose, expected[i].pose) << behavior << " frame 1000 character " << i;
  }
  // Back in time: the state is rebuilt from frame 0.
  renderer.passes().advance_to(3);
  std::vector<CrowdCharacter> three = CrowdPasses::initial_characters(*scene.crowd);
  for (int k = 0; k < 3; ++k) reference_step(p, three);
  const std::vector<CrowdCharacter> got = renderer.passes().characters();
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].pose, three[i].pose);
}

TEST(CrowdUpdate, SpinMatchesReferenceOverManyFrames) { check_update("spin"); }
TEST(CrowdUpdate, WalkMatchesReferenceOverManyFrames) { check_update("walk"); }

TEST(CrowdUpdate, WalkersStayBetweenTheirRegions) {
  const Scene scene =
      crowd_scene(std::string(R"("count": 500, "speed": 5, "behavior": "walk", )") + kSmallAtlas);
  ComputeCrowd renderer = make_renderer(scene);
  const CrowdUpdateParams p = CrowdPasses::update_params(*scene.crowd, renderer.passes().assets().atlas);
  renderer.passes().advance_to(900);
  const float slack = 2 * p.walk_step;  // a walker turns on the step that reaches a region
  for (const CrowdCharacter& c : renderer.passes().characters()) {
    EXPECT_GE(c.x, p.region_min - slack);
    EXPECT_LE(c.x, p.region_max + slack);
  }
}

TEST(CrowdUpdate, StaticCrowdRunsNoUpdate) {
  const Scene scene =
      crowd_scene(std::string(R"("count": 100, "behavior": "stand", "animate": false, )") + kSmallAtlas);
  ComputeCrowd renderer = make_renderer(scene);
  renderer.passes().advance_to(50);
  const std::vector<CrowdCharacter> got = renderer.passes().characters(),
                                    initial = CrowdPasses::initial_characters(*scene.crowd);
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].pose, initial[i].pose);
  EXPECT_EQ(renderer.passes().assets().atlas.parameters.frames, 1);
  EXPECT_TRUE(contains(renderer.skipped().front(), "update: static crowd"));
}

// ---- rendering ----------------------------------------------------------------------------------------

const char* kCloseCamera =
    R"({"position": [0, 2.5, 14], "target": [0, 1, 0], "width": 200, "height": 150, "far": 100})";

// A renderer's frame 5 after it drew another view first, into that view's Framebuffer: the
// passes that shade a frame also clear its visibility buffer for the next, so a pixel they
// missed would show here, as would any pixel the reused storage kept.
Framebuffer render_after_a_detour(ComputeCrowd& renderer, const Scene& scene) {
  Camera aside = scene.camera;
  aside.position += glm::vec3(1.5f, 0.5f, 2.0f);
  renderer.set_camera(aside);
  Framebuffer fb = renderer.render(9);
  renderer.set_camera(scene.camera);
  renderer.render(5, fb);
  return fb;
}

// The same image twice, with the two-pass depth test, and with the near geometry in batches
// (walked again to shade instead of shaded by the tile pass), and with every billboard binned
// to the tiles or every one drawn into the visibility buffer (two rasterizations of a
// billboard, which must agree to the bit), and with small billboards set up again in the
// tiles instead of their texels read from the visibility buffer; each also after another view.
void expect_same_image_every_way(const Scene& scene, std::uint32_t min_geometry,
                                 std::uint32_t min_impostors) {
  ComputeCrowd a = make_renderer(scene);
  ComputeCrowd::Options fallback;
  fallback.force_depth_fallback = true;
  ComputeCrowd b = make_renderer(scene, fallback);
  if (!a.uses_64bit_atomics()) GTEST_SKIP() << "the device has no 64-bit atomics: only the fallback runs";
  ASSERT_FALSE(b.uses_64bit_atomics());
  ComputeCrowd::Options batched;
  batched.screen_bytes = 5 * 16 * 2000;  // five near walkers per batch
  ComputeCrowd c = make_renderer(scene, batched);
  ComputeCrowd::Options all_binned, none_binned;
  all_binned.small_billboard_pixels = 0;
  none_binned.small_billboard_pixels = 1 << 30;
  ComputeCrowd d = make_renderer(scene, all_binned), e = make_renderer(scene, none_binned);
  ComputeCrowd::Options no_texel_keys;
  no_texel_keys.texel_keys = false;
  ComputeCrowd g = make_renderer(scene, no_texel_keys);
  EXPECT_FALSE(contains(a.variant(), "-DCROWD_TEXEL_BITS=0")) << a.variant();
  EXPECT_TRUE(contains(g.variant(), "-DCROWD_TEXEL_BITS=0")) << g.variant();
  const Framebuffer fa = a.render(5), fa2 = render_after_a_detour(a, scene),
                    fb = render_after_a_detour(b, scene), fc = render_after_a_detour(c, scene),
                    fd = render_after_a_detour(d, scene), fe = render_after_a_detour(e, scene),
                    fg = render_after_a_detour(g, scene);
  if (min_impostors) {  // by default some billboards go each way
    EXPECT_GT(a.bin_entries(), 0u) << "no billboard binned by default";
    EXPECT_GT(d.bin_entries(), a.bin_entries()) << "no billboard small by default";
  }
  EXPECT_EQ(e.bin_entries(), 0u) << "no billboard binned";
  EXPECT_EQ(a.geometry_batches(), 1u) << "every near vertex fits the default screen buffer";
  EXPECT_GE(c.geometry_batches(), 2u) << "five near walkers per batch";
  const CrowdCounts counts = a.select();
  EXPECT_GE(counts.geometry, min_geometry);
  EXPECT_GE(counts.impostors, min_impostors);
  expect_finite(fa);
  ASSERT_EQ(fa.color.size(), fb.color.size());
  for (std::size_t i = 0; i < fa.color.size(); ++i) {
    ASSERT_EQ(fa.color[i], fa2.color[i]) << "pixel " << i;
    ASSERT_EQ(fa.color[i], fb.color[i]) << "pixel " << i;
    ASSERT_EQ(fa.color[i], fc.color[i]) << "pixel " << i << ": batched near geometry differs";
    ASSERT_EQ(fa.color[i], fd.color[i]) << "pixel " << i << ": every billboard binned differs";
    ASSERT_EQ(fa.color[i], fe.color[i]) << "pixel " << i << ": no billboard binned differs";
    ASSERT_EQ(fa.color[i], fg.color[i]) << "pixel " << i << ": small billboards set up again differ";
  }
  for (std::size_t i = 0; i < fa.instance_id.size(); ++i) {  // where the scene asks for them
    ASSERT_EQ(fa.instance_id[i], fb.instance_id[i]) << "pixel " << i;
    ASSERT_EQ(fa.instance_id[i], fd.instance_id[i]) << "pixel " << i;
    ASSERT_EQ(fa.instance_id[i], fg.instance_id[i]) << "pixel " << i;
  }
  for (std::size_t i = 0; i < fa.depth.size(); ++i) {
    ASSERT_EQ(fa.depth[i], fc.depth[i]) << "pixel " << i;
    ASSERT_EQ(fa.depth[i], fe.depth[i]) << "pixel " << i;
    ASSERT_EQ(fa.depth[i], fg.depth[i]) << "pixel " << i;
  }
}

// The close crowd of the next test; `effects` as given.
Scene close_crowd_scene(const std::string& effects) {
  return parse_scene(std::string(R"({"camera": )") + kCloseCamera + effects + R"(,
    "crowd": {"count": 3000, "area": {"min": [-15, -40], "max": [15, 12]}, )" +
                         kSmallAtlas + "}}",
                     "crowd.json");
}

// A small billboard's texel rides in the visibility buffer beside its id only where both fit
// below bit 31: a one-view atlas of 512-texel cells needs 18 bits a texel, leaving 13 for ids.
TEST(CrowdRender, TexelKeysOnlyWhereIdsAndTexelsFit) {
  const std::string atlas = R"(, "atlas": {"slices": 1, "stacks": 1, "frames": 1, "cell": 512})";
  for (const auto& [count, bits] : {std::pair{8192, 18}, {8193, 0}}) {
    ComputeCrowd renderer = make_renderer(crowd_scene(R"("count": )" + std::to_string(count) + atlas));
    EXPECT_TRUE(contains(renderer.variant(), "-DCROWD_TEXEL_BITS=" + std::to_string(bits) + " "))
        << count << ": " << renderer.variant();
    bool said = false;
    for (const std::string& s : renderer.skipped()) said |= contains(s, "texel keys");
    EXPECT_EQ(said, bits == 0) << count;
  }
}

TEST(CrowdRender, SameImageEveryRunWithTheFallbackDepthTestAndInBatches) {
  expect_same_image_every_way(close_crowd_scene(R"(, "effects": {"outputs": ["instance_id", "depth"]})"), 10,
                              100);
}

TEST(CrowdRender, ColourAloneIsTheSameEveryWayAndAsWithEveryOutput) {
  // Colour alone out, the tile pass writes a column's pixels from lanes and ground and sky as
  // one colour each (the flat backdrop): every way through the passes, and the same colours as
  // where every pixel is written with its depth and id.
  const Scene colour = close_crowd_scene("");
  expect_same_image_every_way(colour, 10, 100);
  const Framebuffer alone = make_renderer(colour).render(5);
  const Framebuffer all =
      make_renderer(close_crowd_scene(R"(, "effects": {"outputs": ["instance_id", "depth"]})")).render(5);
  ASSERT_EQ(alone.color.size(), all.color.size());
  for (std::size_t i = 0; i < alone.color.size(); ++i)
    ASSERT_EQ(alone.color[i], all.color[i]) << "pixel " << i;
}

TEST(CrowdRender, GeometryCutByTheNearPlaneIsTheSameEveryWay) {
  // Standing among characters drawn as geometry: the nearest are clipped to the near plane,
  // and their pixels shaded from the whole triangle on every path through the passes.
  expect_same_image_every_way(
      parse_scene(std::string(R"({"camera": {"position": [0, 1.1, 0.2], "target": [0, 1.0, -10], "width": 160,
      "height": 120, "near": 0.25, "far": 40}, "effects": {"outputs": ["instance_id", "depth"]},
      "crowd": {"count": 60, "behavior": "stand", "area": {"min": [-1.5, -6], "max": [1.5, 0.6]},
      "lod": {"threshold": 0.0, "magnification": 0}, )") +
                      kSmallAtlas + "}}",
                  "crowd.json"),
      10, 0);
}

// One character drawn as geometry and as a billboard. Seen from far along one of the atlas's
// view directions, the billboard is the mesh's projection along that view, so the two
// silhouettes agree up to edge texels: this checks the atlas projection, the view selection
// and the quad against the mesh. From an arbitrary direction they differ by up to half a
// view step of rotation, which `tolerance` allows.
double silhouette_mismatch(const std::string& model, int slice, int stack, float off_view_deg = 0) {
  const std::string crowd =
      R"("count": 1, "area": {"min": [-0.001, -0.001], "max": [0.001, 0.001]}, "behavior": "stand",
    "animate": false, "color": false, "ground": false, "model": ")" +
      model + R"(", "atlas": {"cell": 128})";
  const std::string head = R"({"effects": {"outputs": ["instance_id"]}, "crowd": {)" + crowd;
  const Scene near_scene =
      parse_scene(head + R"(, "lod": {"threshold": 0, "magnification": 0}}})", "one.json");
  const Scene far_scene = parse_scene(head + R"(, "lod": {"tiers": 1}}})", "one.json");
  ComputeCrowd geometry = make_renderer(near_scene), billboard = make_renderer(far_scene);
  const CrowdCharacter c = geometry.passes().characters()[0];
  const float heading = float(c.pose >> 16) * glm::two_pi<float>() / 65536.0f;
  glm::vec3 m = billboard.passes().assets().atlas.view_direction(slice, stack);
  const float turn = glm::radians(off_view_deg);  // about the vertical, away from the view
  m = glm::vec3(m.x * std::cos(turn) + m.z * std::sin(turn), m.y,
                -m.x * std::sin(turn) + m.z * std::cos(turn));
  const glm::vec3 world(m.x * std::cos(heading) + m.z * std::sin(heading), m.y,
                        -m.x * std::sin(heading) + m.z * std::cos(heading));
  Camera camera;
  camera.target = glm::vec3(c.x, geometry.frame_params().center_y, c.z);
  camera.position = camera.target + 60.0f * world;
  camera.up = std::abs(world.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  camera.fov_y_deg = 2.2f;
  camera.width = camera.height = 160;
  camera.near_plane = 1;
  camera.far_plane = 200;
  geometry.set_camera(camera);
  billboard.set_camera(camera);
  const Framebuffer g = geometry.render(0), b = billboard.render(0);
  EXPECT_EQ(geometry.select().geometry, 1u);
  EXPECT_EQ(billboard.select().impostors, 1u);
  std::size_t both = 0, either = 0;
  double color_difference = 0;
  for (std::size_t i = 0; i < g.instance_id.size(); ++i) {
    EXPECT_TRUE(g.instance_id[i] == -1 || g.instance_id[i] == 0);
    const bool in_both = g.instance_id[i] == 0 && b.instance_id[i] == 0;
    both += in_both;
    either += g.instance_id[i] == 0 || b.instance_id[i] == 0;
    if (in_both)
      color_difference += glm::length(glm::vec3(g.color[i]) - glm::vec3(b.color[i])) / std::sqrt(3.0f);
  }
  // The tiers shade alike: the atlas stores the albedo and normals the mesh has.
  const double mean_difference = color_difference / double(std::max<std::size_t>(both, 1));
  if (off_view_deg == 0) {
    EXPECT_LT(mean_difference, 0.04);
  }
  EXPECT_GT(either, 400u);
  const double mismatch = 1.0 - double(both) / double(either);
  std::printf(
      "silhouette of %s from view %d,%d (+%g degrees): %zu pixels, mismatch %.4f, colour difference %.4f\n",
      model.c_str(), slice, stack, off_view_deg, either, mismatch, mean_difference);
  return mismatch;
}

TEST(CrowdRender, BillboardSilhouetteMatchesGeometryAlongAtlasViews) {
  for (auto [slice, stack] : {std::pair{0, 4}, {3, 5}, {10, 2}, {7, 7}})
    EXPECT_LT(silhouette_mismatch("builtin:walker", slice, stack), 0.05) << slice << "," << stack;
}
TEST(CrowdRender, BillboardSilhouetteBetweenViews) {
  EXPECT_LT(silhouette_mismatch("builtin:walker", 2, 4, 5.0f), 0.2);
}
TEST(CrowdRender, BillboardSilhouetteMatchesGeometryCesiumMan) {
  const std::string model = std::string(TRIVIEW_SHARED_MODELS) + "/CesiumMan.gltf";
  if (!std::filesystem::exists(model))
    GTEST_SKIP() << model << " is absent: the shared test models are not beside this checkout";
  EXPECT_LT(silhouette_mismatch(model, 5, 4), 0.05);
}

TEST(CrowdRender, EmptyCrowdRendersTheGround) {
  const Scene scene =
      parse_scene(R"({"camera": {"position": [0, 3, 10], "target": [0, 0, 0], "width": 64, "height": 48},
    "effects": {"outputs": ["depth", "instance_id"]}, "render": {"background": [0, 0, 1, 1]},
    "crowd": {"count": 0, "color": false, "ground": [0.5, 0.5, 0.5]}})",
                  "empty.json");
  ComputeCrowd renderer = make_renderer(scene);
  const Framebuffer fb = renderer.render(3);
  expect_finite(fb);
  EXPECT_EQ(renderer.select().impostors, 0u);
  int ground = 0;
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x) {
      const std::size_t i = std::size_t(y) * fb.width + x;
      ASSERT_EQ(fb.instance_id[i], -1);
      // The horizon of a camera 3 up looking 0.29 rad down lies above the image centre.
      if (y > fb.height / 2) {
        ASSERT_NE(fb.color[i], glm::vec4(0, 0, 1, 1)) << "ground expected at " << x << "," << y;
        ++ground;
      }
    }
  EXPECT_GT(ground, 0);
}

TEST(CrowdRender, OneCharacterLandsWhereItStands) {
  const Scene scene = parse_scene(
      R"({"camera": {"position": [0, 1, 12], "target": [0, 1, 0], "width": 120, "height": 120, "fov_y": 30},
    "effects": {"outputs": ["instance_id", "depth"]},
    "crowd": {"count": 1, "area": {"min": [2.999, -0.001], "max": [3.001, 0.001]}, "behavior": "stand", "atlas": {"frames": 2}}})",
      "one.json");
  ComputeCrowd renderer = make_renderer(scene);
  const Framebuffer fb = renderer.render(0);
  expect_finite(fb);
  // x = 3 at distance 12 with a 30 degree field: screen x = (3 / 12 / tan 15 + 1) / 2 * 120.
  const float expected_x = (3.0f / 12.0f / std::tan(glm::radians(15.0f)) + 1) * 0.5f * 120;
  double sum_x = 0, min_depth = INFINITY;
  int hits = 0;
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x)
      if (fb.instance_id[std::size_t(y) * fb.width + x] == 0) {
        sum_x += x + 0.5;
        ++hits;
        min_depth = std::min<double>(min_depth, fb.depth[std::size_t(y) * fb.width + x]);
      }
  ASSERT_GT(hits, 50);
  EXPECT_NEAR(sum_x / hits, expected_x, 3.0);
  EXPECT_NEAR(min_depth, 12.0, 0.5);
}

TEST(CrowdRender, MillionCharacters) {
  const Scene scene =
      parse_scene(std::string(R"({"camera": {"position": [0, 30, 420], "target": [0, 0, 0], "width": 256,
    "height": 160, "far": 1200}, "effects": {"outputs": ["instance_id", "depth", "normal"]},
    "crowd": {"count": 1048576, "area": {"min": [-400, -400], "max": [400, 400]}, )") +
                      kSmallAtlas + "}}",
                  "million.json");
  ComputeCrowd renderer = make_renderer(scene);
  const Framebuffer fb = renderer.render(1);
  expect_finite(fb);
  const CrowdCounts counts = renderer.select();
  EXPECT_GT(counts.impostors, 100000u);
  EXPECT_LE(counts.impostors + counts.geometry, 1048576u);
  std::size_t covered = 0;
  for (std::int32_t id : fb.instance_id) covered += id >= 0 && id < 1048576;
  EXPECT_GT(covered, fb.instance_id.size() / 10);
  EXPECT_LE(renderer.passes().bytes_per_character(), 32.0);
}

// ---- skinning and the atlas ------------------------------------------------------------------

TEST(CrowdSkinning, CesiumManRestPoseIsItsBindPose) {
  const std::string model = std::string(TRIVIEW_SHARED_MODELS) + "/CesiumMan.gltf";
  if (!std::filesystem::exists(model))
    GTEST_SKIP() << model << " is absent: the shared test models are not beside this checkout";
  SkinnedModel m = load_skinned_model(model);
  ASSERT_TRUE(m.skinned());
  ASSERT_TRUE(m.animated());
  EXPECT_EQ(m.joint_nodes.size(), 19u);
  const Mesh moving = m.pose(0.37f * m.duration), wrapped = m.pose(0.37f * m.duration + 2 * m.duration);
  const Mesh start = m.pose(0);
  double moved = 0;
  for (std::size_t v = 0; v < moving.vertex_count(); ++v) {
    ASSERT_NEAR(glm::distance(moving.positions[v], wrapped.positions[v]), 0.0f, 1e-4f);
    moved = std::max<double>(moved, glm::distance(moving.positions[v], start.positions[v]));
  }
  EXPECT_GT(moved, 0.05) << "the animation should move some vertex";
  // Without the animation every joint sits at its rest transform, and the inverse bind
  // matrices (independent data in the file) undo it: the bind pose comes back.
  // CesiumMan's inverse bind matrices leave out its root node (the z-up to y-up rotation
  // above both the mesh and the skeleton), so the rest pose is the bind mesh under that node.
  m.channels.clear();
  m.duration = 0;
  const Mesh rest = m.pose(0);
  const SkinnedModel::Node& root = m.nodes[0];
  ASSERT_EQ(root.parent, -1);
  const glm::mat4 root_matrix = glm::translate(glm::mat4(1), root.translation) *
                                glm::mat4_cast(root.rotation) * glm::scale(glm::mat4(1), root.scale);
  for (std::size_t v = 0; v < rest.vertex_count(); ++v)
    ASSERT_NEAR(glm::distance(rest.positions[v], glm::vec3(root_matrix * glm::vec4(m.mesh.positions[v], 1))),
                0.0f, 2e-3f)
        << "vertex " << v;
}

// Two triangles, each bound to its own skin of one joint, and two animations: "still" (joint
// A keeps its rotation for 1 s) and "lift" (joint B rises 2 units over 2 s).
std::string two_skins_gltf() {
  std::string bin;
  auto floats = [&bin](std::initializer_list<float> values) {
    for (float v : values) bin.append(reinterpret_cast<const char*>(&v), 4);
  };
  floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 2, 1, 0});  // 0: positions, two triangles
  bin.append(24, '\0');                                            // 72: joints, all joint 0
  for (int v = 0; v < 6; ++v) floats({1, 0, 0, 0});                // 96: weights
  floats({0, 1, 0, 0, 0, 1, 0, 0, 0, 1});                          // 192: still's times, rotations
  floats({0, 2, 0, 0, 0, 0, 2, 0});                                // 232: lift's times, translations
  const std::string uri = "data:application/octet-stream;base64," + OIIO::Strutil::base64_encode(bin);
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1, 2, 3]}],
    "nodes": [{"name": "A"}, {"name": "B"}, {"mesh": 0, "skin": 0}, {"mesh": 1, "skin": 1}],
    "skins": [{"joints": [0]}, {"joints": [1]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "JOINTS_0": 1, "WEIGHTS_0": 2}}]},
               {"primitives": [{"attributes": {"POSITION": 3, "JOINTS_0": 4, "WEIGHTS_0": 5}}]}],
    "animations": [
      {"name": "still", "samplers": [{"input": 6, "output": 7}],
       "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}]},
      {"name": "lift", "samplers": [{"input": 8, "output": 9}],
       "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]}],
    "buffers": [{"uri": ")" +
         uri + R"(", "byteLength": 264}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 264}],
    "accessors": [
      {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 0, "byteOffset": 72, "componentType": 5121, "count": 3, "type": "VEC4"},
      {"bufferView": 0, "byteOffset": 96, "componentType": 5126, "count": 3, "type": "VEC4"},
      {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3", "min": [2, 0, 0], "max": [3, 1, 0]},
      {"bufferView": 0, "byteOffset": 84, "componentType": 5121, "count": 3, "type": "VEC4"},
      {"bufferView": 0, "byteOffset": 144, "componentType": 5126, "count": 3, "type": "VEC4"},
      {"bufferView": 0, "byteOffset": 192, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
      {"bufferView": 0, "byteOffset": 200, "componentType": 5126, "count": 2, "type": "VEC4"},
      {"bufferView": 0, "byteOffset": 232, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [2]},
      {"bufferView": 0, "byteOffset": 240, "componentType": 5126, "count": 2, "type": "VEC3"}]})";
}

TEST(CrowdSkinning, EverySkinIsPosedAndTheAnimationIsChosenByNameOrIndex) {
  const std::string dir = temp_dir("two-skins");
  const std::string file = dir + "/two.gltf";
  write_file(file, two_skins_gltf());
  const SkinnedModel first = load_skinned_model(file);
  EXPECT_EQ(first.mesh.triangle_count(), 2u) << "both skins' meshes";
  EXPECT_EQ(first.duration, 1.0f) << "the first animation by default";
  for (const std::string& wanted : {std::string("lift"), std::string("1")}) {
    const SkinnedModel lift = load_skinned_model(file, wanted);
    EXPECT_EQ(lift.duration, 2.0f) << wanted;
    // Halfway through, joint B (skin 1, the second triangle) is 1 unit up; A's is where it was.
    const Mesh posed = lift.pose(1.0f);
    const std::size_t b = posed.triangles[1].x, a = posed.triangles[0].x;
    EXPECT_NEAR(posed.positions[b].y - lift.mesh.positions[b].y, 1.0f, 1e-5f) << wanted;
    EXPECT_NEAR(glm::length(posed.positions[a] - lift.mesh.positions[a]), 0.0f, 1e-6f) << wanted;
  }
  try {
    load_skinned_model(file, "run", "crowd.json: crowd.animation");
    FAIL() << "an unknown animation was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "crowd.json: crowd.animation: " + file +
                                       " has no animation 'run' (it has 0 'still', 1 'lift')"))
        << e.what();
  }
  // A skin without joints is refused, naming the file.
  std::string jointless = two_skins_gltf();
  jointless.replace(jointless.find(R"({"joints": [1]})"), 15, R"({"joints": []})");
  write_file(dir + "/jointless.gltf", jointless);
  try {
    load_skinned_model(dir + "/jointless.gltf");
    FAIL() << "a skin without joints was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "jointless.gltf: skin 1 has no joints")) << e.what();
  }
  // The scene field reaches the bake.
  const Scene scene = parse_scene(R"({"crowd": {"count": 4, "model": "two.gltf", "animation": "lift",
      "atlas": {"slices": 4, "stacks": 2, "frames": 2, "cell": 8}}})",
                                  dir + "/crowd.json");
  EXPECT_EQ(load_crowd_assets(*scene.crowd, "crowd.json").atlas.cycle_seconds, 2.0f);
  const Scene by_index =
      parse_scene(R"({"crowd": {"model": "two.gltf", "animation": 0}})", dir + "/crowd.json");
  EXPECT_EQ(by_index.crowd->animation, "0");
}

TEST(CrowdSkinning, WalkerLimbsKeepTheirLengthsAndTheCycleLoops) {
  const SkinnedModel m = walker_model();
  ASSERT_TRUE(m.animated());
  const Mesh a = m.pose(0.25f), b = m.pose(1.25f), c = m.pose(0.75f);
  double differs = 0;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    ASSERT_NEAR(glm::distance(a.positions[v], b.positions[v]), 0.0f, 1e-5f);
    differs = std::max<double>(differs, glm::distance(a.positions[v], c.positions[v]));
    ASSERT_NEAR(glm::length(a.normals[v]), 1.0f, 1e-4f);
  }
  EXPECT_GT(differs, 0.2) << "legs should swing between a quarter and three quarters of the cycle";
  // A vertex bound to one bone alone keeps its distance to every other such vertex of that bone.
  std::vector<std::size_t> rigid;
  for (std::size_t v = 0; v < m.weights.size(); ++v)
    if (m.weights[v].x == 1.0f && m.joints[v].x == 4) rigid.push_back(v);  // the left shin
  ASSERT_GT(rigid.size(), 10u);
  for (std::size_t k = 1; k < rigid.size(); ++k)
    EXPECT_NEAR(glm::distance(a.positions[rigid[0]], a.positions[rigid[k]]),
                glm::distance(m.mesh.positions[rigid[0]], m.mesh.positions[rigid[k]]), 1e-4f);
}

// The atlas of a sphere: each cell must be the sphere's projection along the cell's view
// onto the vertical plane, computed here by casting the view's ray at every texel centre.
TEST(CrowdAtlas, SphereCellsMatchRayCasts) {
  AtlasParameters p;
  p.slices = 6;
  p.stacks = 5;
  p.frames = 1;
  p.cell = 40;
  const SkinnedModel sphere = load_skinned_model("builtin:sphere");
  const std::vector<Mesh> poses = pose_cycle(sphere, 1, 2.0f);  // radius 1, centred at y = 1
  const BillboardAtlas atlas = bake_billboard_atlas(poses, p, 0, "builtin:sphere");
  ASSERT_EQ(atlas.width(), 240);
  ASSERT_EQ(atlas.height(), 200);
  int checked = 0;
  for (int stack = 0; stack < p.stacks; ++stack)
    for (int slice = 0; slice < p.slices; ++slice) {
      const glm::vec3 d = atlas.view_direction(slice, stack);
      const float a = glm::two_pi<float>() * slice / p.slices;
      const glm::vec3 r(std::cos(a), 0, -std::sin(a));
      const glm::vec2 v = atlas.stack_v[stack];
      for (int y = 0; y < p.cell; ++y)
        for (int x = 0; x < p.cell; ++x) {
          const float u = -atlas.half_width + (x + 0.5f) / p.cell * 2 * atlas.half_width;
          const float height = v.y - (y + 0.5f) / p.cell * (v.y - v.x);
          const glm::vec3 on_plane = u * r + glm::vec3(0, height, 0);
          // Distance from the sphere's centre to the line through on_plane along d.
          const glm::vec3 to_centre = glm::vec3(0, 1, 0) - on_plane;
          const float miss = glm::length(to_centre - glm::dot(to_centre, d) * d);
          const float texel = std::max(2 * atlas.half_width, v.y - v.x) / p.cell;
          if (std::abs(miss - 1.0f) < 1.5f * texel) continue;  // the rim: polygonal sphere, sampling
          const glm::vec4 c =
              atlas.color[std::size_t(stack * p.cell + y) * atlas.width() + slice * p.cell + x];
          ASSERT_EQ(c.a > 0.5f, miss < 1.0f)
              << "cell " << slice << "," << stack << " texel " << x << "," << y;
          ++checked;
          if (miss < 0.9f) {  // inside: the stored normal faces the viewer
            const glm::vec3 n =
                atlas.normal[std::size_t(stack * p.cell + y) * atlas.width() + slice * p.cell + x];
            EXPECT_GT(glm::dot(n, d), 0.3f);
          }
        }
    }
  EXPECT_GT(checked, 20000);
}

// The walker's atlas at a small size, for the file tests.
BillboardAtlas small_walker_atlas(int slices, int stacks, int frames, int cell) {
  AtlasParameters p;
  p.slices = slices;
  p.stacks = stacks;
  p.frames = frames;
  p.cell = cell;
  const SkinnedModel walker = walker_model();
  return bake_billboard_atlas(pose_cycle(walker, frames, 1.8f), p, walker.duration, "builtin:walker");
}

// An ordinary image (no triview metadata) at `path` is refused, naming the file.
void expect_not_an_atlas(const std::string& path) {
  Framebuffer fb;
  fb.width = fb.height = 4;
  fb.color.assign(16, glm::vec4(1));
  write_framebuffer(path, fb);
  try {
    read_billboard_atlas(path);
    FAIL() << "a plain image was accepted: " << path;
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), path + ": not a triview billboard atlas")) << e.what();
  }
}

TEST(CrowdAtlas, FileRoundTripsAndRejectsBadMetadata) {
  const std::string dir = temp_dir("atlas");
  const BillboardAtlas atlas = small_walker_atlas(4, 2, 3, 8);
  write_billboard_atlas(dir + "/a.exr", atlas);
  const BillboardAtlas back = read_billboard_atlas(dir + "/a.exr");
  EXPECT_EQ(back.parameters.slices, 4);
  EXPECT_EQ(back.parameters.frames, 3);
  EXPECT_EQ(back.half_width, atlas.half_width);
  EXPECT_EQ(back.cycle_seconds, 1.0f);
  ASSERT_EQ(back.stack_v.size(), 2u);
  EXPECT_EQ(back.stack_v[1], atlas.stack_v[1]);
  ASSERT_EQ(back.color.size(), atlas.color.size());
  for (std::size_t t = 0; t < back.color.size(); ++t) {
    ASSERT_EQ(back.color[t], atlas.color[t]);
    ASSERT_EQ(back.normal[t], atlas.normal[t]);
  }
  // The same bake twice: the same bytes.
  write_billboard_atlas(dir + "/b.exr", small_walker_atlas(4, 2, 3, 8));
  EXPECT_EQ(read_file(dir + "/a.exr"), read_file(dir + "/b.exr"));
  expect_not_an_atlas(dir + "/plain.exr");  // nor is a 3-view impostor file or any other EXR
}

// A bake whose model leaves float range has a half width, height or cycle that is not finite:
// an error, never a file `info` refuses. And an atlas larger than the memory budget is
// refused from its header, before its pixels are read.
TEST(CrowdAtlas, NonFiniteAtlasIsNotWrittenAndTheBudgetHoldsOnReading) {
  const std::string dir = temp_dir("atlas-values");
  BillboardAtlas wide = small_walker_atlas(2, 1, 1, 4);
  wide.half_width = INFINITY;
  BillboardAtlas endless = small_walker_atlas(2, 1, 1, 4);
  endless.cycle_seconds = INFINITY;
  BillboardAtlas dark = small_walker_atlas(2, 1, 1, 4);
  dark.color[3].g = NAN;
  for (const BillboardAtlas& bad : {wide, endless, dark})
    for (const char* name : {"/bad.exr", "/bad.png"}) {
      try {
        write_billboard_atlas(dir + name, bad);
        FAIL() << "written";
      } catch (const InputError& e) {
        EXPECT_TRUE(contains(e.what(), std::string(name).substr(1) + ": not written")) << e.what();
      }
      EXPECT_FALSE(std::filesystem::exists(dir + name));
    }
  write_billboard_atlas(dir + "/a.exr", small_walker_atlas(4, 2, 3, 8));
  const std::uint64_t budget = memory_budget();
  set_memory_budget(16 << 10);
  try {
    read_billboard_atlas(dir + "/a.exr");
    ADD_FAILURE() << "read within a 16 KiB budget";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "a.exr: the atlas: 1536 elements")) << e.what();
  }
  set_memory_budget(budget);
  EXPECT_NO_THROW(read_billboard_atlas(dir + "/a.exr"));
}

// The PNG form: 16-bit, so colour (sRGB-coded), coverage and normals come back within a step
// of 1/65535 of their code; metadata exactly; a PNG without the metadata is no atlas.
TEST(CrowdAtlas, PngRoundTripsWithinItsPrecision) {
  const std::string dir = temp_dir("atlas-png");
  const BillboardAtlas atlas = small_walker_atlas(4, 3, 2, 12);
  write_billboard_atlas(dir + "/a.png", atlas);
  const BillboardAtlas back = read_billboard_atlas(dir + "/a.png");
  EXPECT_EQ(back.parameters.slices, 4);
  EXPECT_EQ(back.parameters.stacks, 3);
  EXPECT_EQ(back.parameters.frames, 2);
  EXPECT_EQ(back.parameters.cell, 12);
  EXPECT_EQ(back.half_width, atlas.half_width);
  EXPECT_EQ(back.model_height, atlas.model_height);
  EXPECT_EQ(back.cycle_seconds, atlas.cycle_seconds);
  EXPECT_EQ(back.source, "builtin:walker");
  ASSERT_EQ(back.stack_v.size(), 3u);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(back.stack_v[std::size_t(j)], atlas.stack_v[std::size_t(j)]);
  ASSERT_EQ(back.color.size(), atlas.color.size());
  std::size_t covered = 0;
  for (std::size_t t = 0; t < back.color.size(); ++t) {
    ASSERT_NEAR(back.color[t].a, atlas.color[t].a, 0.6 / 65535) << "texel " << t;
    if (atlas.color[t].a == 0) continue;
    ++covered;
    for (int k = 0; k < 3; ++k) {
      // One code of sRGB is at most 1/65535 / (12.92 in the linear segment) and less above.
      ASSERT_NEAR(back.color[t][k], atlas.color[t][k], 1e-4) << "texel " << t;
      ASSERT_NEAR(back.normal[t][k], atlas.normal[t][k], 1e-4) << "texel " << t;
    }
  }
  EXPECT_GT(covered, 100u);
  write_billboard_atlas(dir + "/b.png", atlas);
  EXPECT_EQ(read_file(dir + "/a.png"), read_file(dir + "/b.png"));
  // A crowd drawn from either file: the same silhouettes, colours to an 8-bit step.
  write_billboard_atlas(dir + "/a.exr", atlas);
  std::vector<Framebuffer> frames;
  for (const char* file : {"a.exr", "a.png"}) {
    const Scene scene = parse_scene(std::string(
                                        R"({"effects": {"outputs": ["depth", "instance_id"]},
        "camera": {"position": [0, 4, 14], "target": [0, 0.8, 0], "width": 160, "height": 120},
        "crowd": {"count": 120, "area": {"min": [-5, -5], "max": [5, 5]}, "lod": {"tiers": 1}, "atlas": {"file": ")") +
                                        file + R"("}}})",
                                    dir + "/crowd.json");
    frames.push_back(make_renderer(scene).render(0));
  }
  const FrameComparison c = compare_frames(frames[0], frames[1]);
  EXPECT_GT(c.both, 1000u);
  EXPECT_EQ(c.silhouette_mismatch_percent, 0.0);
  EXPECT_GT(c.color_psnr, 45.0);
  expect_not_an_atlas(dir + "/plain.png");
}

// ---- scene fields -----------------------------------------------------------------------------------

TEST(CrowdScene, FieldsAndDefaults) {
  const Scene s = parse_scene(
      R"({"crowd": {"count": 7, "area": {"min": [-1, -2], "max": [3, 4]}, "seed": 5, "color": false,
    "behavior": "walk", "model": "m.gltf", "speed": 2, "fps": 24, "height": 1.5,
    "lod": {"tiers": 1, "threshold": 0.9, "visibility": 0.1, "map_size": 64}, "ground": false,
    "atlas": {"slices": 4, "stacks": 2, "frames": 3, "cell": 8, "hemisphere": true}}})",
      "/scenes/c.json");
  ASSERT_TRUE(s.crowd);
  EXPECT_TRUE(s.objects.empty());
  EXPECT_EQ(s.crowd->count, 7);
  EXPECT_EQ(s.crowd->area_max, glm::vec2(3, 4));
  EXPECT_EQ(s.crowd->behavior, CrowdBehavior::walk);
  EXPECT_EQ(s.crowd->model, "/scenes/m.gltf");
  EXPECT_FALSE(s.crowd->color);
  EXPECT_EQ(s.crowd->tiers, 1);
  EXPECT_EQ(s.crowd->lod_size, 64);
  EXPECT_TRUE(s.crowd->atlas.hemisphere);
  const Scene d = parse_scene(R"({"crowd": {}})", "d.json");
  EXPECT_EQ(d.crowd->model, "builtin:walker");
  EXPECT_EQ(d.crowd->threshold, 0.95f);
  EXPECT_EQ(d.crowd->atlas.slices, 16);
  EXPECT_EQ(d.crowd->atlas.stacks, 8);
}

TEST(CrowdScene, BadFieldsAreNamed) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"crowd": {"count": -1}})", "crowd.count: must be in [0, 2147483647], got -1"},
      {R"({"crowd": {"behavior": "run"}})", "crowd.behavior: must be one of stand | spin | walk, got 'run'"},
      {R"({"crowd": {"area": {"min": [1, 0], "max": [0, 1]}}})", "crowd.area: min must be less than max"},
      {R"({"crowd": {"lod": {"tiers": 3}}})", "crowd.lod.tiers: must be in [1, 2], got 3"},
      {R"({"crowd": {"lod": {"threshold": 0.1, "visibility": 0.5}}})",
       "crowd.lod: visibility must not exceed threshold"},
      {R"({"crowd": {"atlas": {"file": "a.exr", "slices": 4}}})",
       "crowd.atlas.slices: comes from the atlas file"},
      {R"({"crowd": {"colour": true}})", "crowd.colour: unknown field"},
      {R"({"crowd": {"animation": true}})", "crowd.animation: must be an animation's name or index"},
      {R"({"crowd": {"animation": ""}})", "crowd.animation: must name an animation (or give its index)"},
      {R"({"crowd": {"lod": {"magnification": -1}}})",
       "crowd.lod.magnification: must be in [0, 1e+06], got -1"},
      {R"({"crowd": {}, "objects": [{"mesh": "builtin:sphere"}]})",
       "objects: a scene has objects or a crowd, not both"},
  };
  for (const auto& [json, message] : cases) {
    try {
      parse_scene(json, "bad.json");
      ADD_FAILURE() << "accepted: " << json;
    } catch (const InputError& e) {
      EXPECT_TRUE(contains(e.what(), "bad.json: " + message)) << e.what();
    }
  }
}

TEST(CrowdScene, WalkNeedsAnAnimatedModelUnlessStatic) {
  const Scene walk = parse_scene(R"({"crowd": {"behavior": "walk", "model": "builtin:sphere"}})", "w.json");
  try {
    load_crowd_assets(*walk.crowd, "w.json");
    FAIL() << "a static model walked";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "w.json: crowd.model: builtin:sphere has no animation")) << e.what();
  }
  const Scene still = parse_scene(
      R"({"crowd": {"behavior": "walk", "animate": false, "model": "builtin:sphere", "atlas": {"cell": 4}}})",
      "w.json");
  EXPECT_EQ(load_crowd_assets(*still.crowd, "w.json").atlas.parameters.frames, 1);
}

TEST(CrowdScene, CountBeyondMemoryIsRefusedWithTheAmount) {
  const Scene scene = crowd_scene(std::string(R"("count": 2147483647, )") + kSmallAtlas);
  try {
    make_renderer(scene);
    if (context().info().global_memory / 2 < std::uint64_t(29.1 * 2147483647.0)) FAIL() << "not refused";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "crowd.count: 2147483647 characters need")) << e.what();
    EXPECT_TRUE(contains(e.what(), "MiB")) << e.what();
  }
}

}  // namespace
}  // namespace triview::test
