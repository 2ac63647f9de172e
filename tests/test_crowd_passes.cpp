// The crowd's passes 1-3 against CPU references (host/render/crowd_passes.*, kernels
// crowd_update.cl, crowd_lod.cl, crowd_compact.cl): the LOD map against the frustum clipped
// from the projection matrix, detail thresholds, compaction, and the update pass over many
// frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <tuple>

#include "host/render/compute_crowd.hpp"
#include "host/scene/scene.hpp"
#include "tests/crowd_support.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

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
  // The last with characters of several sizes (crowd.scale): one s times the model's height
  // stands s times as tall on screen.
  for (const auto& [visibility, magnification, scaled] :
       {std::tuple{0.0f, 0.0f, false}, {0.2f, 0.0f, false}, {0.0f, 0.5f, false}, {0.0f, 0.5f, true}}) {
    const Scene scene = crowd_scene(
        // 3003: not a multiple of the eight characters a detail work-item takes.
        std::string(R"("count": 3003, "lod": {"map_size": 4, "visibility": )") + std::to_string(visibility) +
        ", \"magnification\": " + std::to_string(magnification) + "}, " +
        (scaled ? R"("scale": [0.4, 2.5], )" : "") + kSmallAtlas);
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
    std::uint32_t impostors = 0, geometry = 0, magnified_geometry = 0, sized_apart = 0;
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
      const std::uint32_t h = crowd_variation(scene.crowd->seed, std::uint32_t(i), CROWD_VARY_SCALE);
      const float s = scene.crowd->scale[0] +
                      (scene.crowd->scale[1] - scene.crowd->scale[0]) * (float(h & 0xffffu) / 65536.0f);
      const float pixels = s * renderer.passes().assets().atlas.model_height * float(camera.height) / 2 /
                           (std::tan(glm::radians(camera.fov_y_deg) / 2) * depth);
      const float limit = float(f.cell) * magnification;
      // On the edge (to rounding) either tier is right.
      const bool edge = magnification > 0 && w > t && std::abs(pixels - limit) < 1e-3f * limit;
      const bool magnified =
          magnification == 0 || depth <= 0 || pixels > limit || (edge && tiers[i] == CROWD_TIER_GEOMETRY);
      magnified_geometry += magnification > 0 && w > t && magnified;
      sized_apart += w > t && magnified != (pixels / s > limit);  // the scale decided its tier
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
    if (scaled) {
      EXPECT_GT(sized_apart, 0u);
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

}  // namespace
}  // namespace triview::test
