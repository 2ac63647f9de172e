// The dithered crossfade between an object's 3-view and billboard tiers (effects.crossfade):
// the pattern of kernels/common/crossfade.h, each pixel of a crossfading instance exactly
// the 3-view's or the billboard's as that pattern picks, on the compute path and the raster
// path alike; off, or with nothing in the band, the bytes of no crossfade at all.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "bake/bake.hpp"
#include "bake/billboard_atlas.hpp"
#include "bake/mesh/procedural.hpp"
#include "display/renderers.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/core/strprintf.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/trace_assets.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"
#include "threeview/trace_shared.h"
// The pattern is the specification the kernels and shaders are held to.
#include "common/crossfade.h"

namespace triview::test {
namespace {

TEST(CrossfadePattern, EveryEightByEightWindowGivesTheFarTierTwiceItsShare) {
  for (tv_uint id : {0u, 1u, 7u, 123456u})
    for (tv_uint frame : {0u, 1u, 30u})
      for (tv_uint share = 0; share <= TV_FADE_LEVELS; ++share)
        for (tv_uint x0 : {0u, 3u, 13u})
          for (tv_uint y0 : {0u, 5u, 8u}) {
            int far = 0;
            for (tv_uint y = y0; y < y0 + 8; ++y)
              for (tv_uint x = x0; x < x0 + 8; ++x) far += tv_fade_far(x, y, id, frame, share);
            ASSERT_EQ(far, int(2 * share)) << "id " << id << " frame " << frame << " share " << share;
          }
}

TEST(CrossfadePattern, HalfAndHalfIsACheckerboardAndThePatternMovesWithIdAndFrame) {
  for (tv_uint y = 0; y < 16; ++y)
    for (tv_uint x = 0; x < 16; ++x)
      ASSERT_NE(tv_fade_far(x, y, 5, 2, 16), tv_fade_far(x + 1, y, 5, 2, 16)) << x << "," << y;
  auto pattern = [](tv_uint id, tv_uint frame) {
    std::array<int, 64> far{};
    for (tv_uint k = 0; k < 64; ++k) far[k] = tv_fade_far(k % 8, k / 8, id, frame, 9);
    return far;
  };
  int differing_ids = 0, differing_frames = 0;
  for (tv_uint id = 1; id < 17; ++id) differing_ids += pattern(id, 0) != pattern(0, 0);
  for (tv_uint frame = 1; frame < 17; ++frame) differing_frames += pattern(3, frame) != pattern(3, 0);
  EXPECT_GE(differing_ids, 12) << "neighbours should seldom fade in one pattern";
  EXPECT_GE(differing_frames, 12);
}

const Impostor& torus() {
  static const Impostor impostor = [] {
    BakeParameters parameters;
    parameters.resolution = 24;
    return bake_impostor(context(), procedural_mesh("torus"), parameters);
  }();
  return impostor;
}

TraceAssets torus_with_billboard() {
  TraceAssets assets = pack_assets({torus()});
  const Mesh mesh = procedural_mesh("torus");
  const Bounds box = bounds_of(mesh);
  const glm::vec3 axis(0.5f * (box.min.x + box.max.x), 0, 0.5f * (box.min.z + box.max.z));
  Mesh centred = mesh;
  for (glm::vec3& p : centred.positions) p -= axis;
  add_billboard(assets, 0, bake_billboard_atlas({centred}, LevelOfDetail{}.atlas, 0, "torus"), axis);
  return assets;
}

// Three tori (2 wide) side by side, far enough apart that no pixel's ray comes near two, seen
// from `distance`.
Scene three_tori(float distance) {
  Scene scene = one_object_scene({0, 1, distance}, {0, 0, 0}, 120, 64, 40);
  scene.effects.outputs.depth = scene.effects.outputs.instance_id = scene.effects.outputs.lod = true;
  scene.objects[0].instances.clear();
  for (int i = 0; i < 3; ++i)
    scene.objects[0].instances.push_back(glm::translate(glm::mat4(1), glm::vec3(2.6f * (i - 1), 0, 0)));
  return scene;
}

Framebuffer render(const Scene& scene, int frame, ComputeThreeView::Tiers* tiers = nullptr) {
  ComputeThreeView renderer(context(), scene, torus_with_billboard());
  const Framebuffer fb = renderer.render(frame);
  expect_finite(fb);
  if (tiers) *tiers = renderer.tiers();
  return fb;
}

TEST(Crossfade, EachPixelIsTheThreeViewsOrTheBillboardsAsThePatternPicks) {
  constexpr float kBound = 40, kBand = 0.5f;
  std::array<int, TRIVIEW_TIERS> instances_by_tier{};
  std::vector<int> shares_seen;
  // From all 3-view, across the band, to all billboard.
  for (const float distance : {4.5f, 5.5f, 6.3f, 7.2f, 8.2f, 10.0f}) {
    for (const int frame : {0, 3}) {
      Scene scene = three_tori(distance);
      const Framebuffer threeview = render(scene, frame);
      scene.lod.billboard_below = 1e5f;
      const Framebuffer billboard = render(scene, frame);
      scene.lod.billboard_below = kBound;
      scene.effects.crossfade = kBand;
      ComputeThreeView::Tiers tiers;
      const Framebuffer faded = render(scene, frame, &tiers);

      int far_pixels = 0, both_pixels = 0;
      for (int y = 0, p = 0; y < faded.height; ++y)
        for (int x = 0; x < faded.width; ++x, ++p) {
          const std::int32_t id = std::max(threeview.instance_id[p], billboard.instance_id[p]);
          ASSERT_TRUE(threeview.instance_id[p] < 0 || billboard.instance_id[p] < 0 ||
                      threeview.instance_id[p] == billboard.instance_id[p])
              << "one instance per pixel in this scene";
          const std::uint8_t tier_byte = id < 0 ? 0 : tiers.tier[std::size_t(id)];
          const bool far = TRIVIEW_TIER_OF(tier_byte) == TRIVIEW_TIER_BILLBOARD ||
                           (TRIVIEW_TIER_OF(tier_byte) == TRIVIEW_TIER_CROSSFADE &&
                            tv_fade_far(x, y, id, frame, TRIVIEW_FADE_SHARE(tier_byte)));
          const Framebuffer& expected = far ? billboard : threeview;
          ASSERT_EQ(faded.instance_id[p], expected.instance_id[p]) << x << "," << y << " at " << distance;
          ASSERT_EQ(faded.color[p], expected.color[p]) << x << "," << y << " at " << distance;
          ASSERT_EQ(faded.depth[p], expected.depth[p]) << x << "," << y << " at " << distance;
          const int tier = id < 0 || expected.instance_id[p] < 0 ? 0
                           : far                                 ? TRIVIEW_TIER_BILLBOARD
                                                                 : TRIVIEW_TIER_THREEVIEW;
          ASSERT_EQ(int(faded.lod[p]), tier) << "the lod output names the tier drawn";
          if (TRIVIEW_TIER_OF(tier_byte) == TRIVIEW_TIER_CROSSFADE && threeview.instance_id[p] >= 0 &&
              billboard.instance_id[p] >= 0)
            ++both_pixels, far_pixels += far;
        }
      for (std::uint8_t b : tiers.tier) {
        ++instances_by_tier[TRIVIEW_TIER_OF(b)];
        if (TRIVIEW_TIER_OF(b) == TRIVIEW_TIER_CROSSFADE) shares_seen.push_back(TRIVIEW_FADE_SHARE(b));
      }
      // Where both tiers cover a pixel the billboard's share holds roughly over the shape.
      if (both_pixels > 200 && TRIVIEW_FADE_SHARE(tiers.tier[0]) > 0) {
        EXPECT_NEAR(double(far_pixels) / both_pixels, TRIVIEW_FADE_SHARE(tiers.tier[0]) / 32.0, 0.12)
            << "at " << distance;
      }
    }
  }
  EXPECT_GT(instances_by_tier[TRIVIEW_TIER_THREEVIEW], 0);
  EXPECT_GT(instances_by_tier[TRIVIEW_TIER_BILLBOARD], 0);
  EXPECT_GT(instances_by_tier[TRIVIEW_TIER_CROSSFADE], 0);
  std::sort(shares_seen.begin(), shares_seen.end());
  shares_seen.erase(std::unique(shares_seen.begin(), shares_seen.end()), shares_seen.end());
  EXPECT_GE(shares_seen.size(), 3u) << "several blends across the band";
  for (int share : shares_seen) EXPECT_TRUE(share > 0 && share < 32) << share;
}

TEST(Crossfade, TheShareFallsAcrossTheBandAsACpuReferenceSays) {
  // Instances going away in a row: the projected diameter of the bounding sphere at each
  // centre's depth, in double, gives the tier and share the selection must pick.
  Scene scene = one_object_scene({0, 2, 0}, {0, 0, -30}, 160, 90, 40);
  scene.camera.far_plane = 5000;
  scene.objects[0].instances.clear();
  for (int i = 0; i < 200; ++i)
    scene.objects[0].instances.push_back(
        glm::translate(glm::mat4(1), glm::vec3(0.3f * (i % 7 - 3), 0, -4.0f - 0.15f * i)));
  scene.lod.billboard_below = 30;
  scene.effects.crossfade = 0.6f;
  ComputeThreeView::Tiers tiers;
  render(scene, 0, &tiers);
  const Bounds box = torus().box;
  const glm::dvec3 centre = 0.5 * (glm::dvec3(box.min) + glm::dvec3(box.max));
  const double radius = 0.5 * glm::length(glm::dvec3(box.max) - glm::dvec3(box.min));
  const double focal = scene.camera.height / (2 * std::tan(glm::radians(double(scene.camera.fov_y_deg)) / 2));
  const glm::dvec3 eye(scene.camera.position),
      forward = glm::normalize(glm::dvec3(scene.camera.target) - eye);
  const double lo = 30 * (1 - 0.3), hi = 30 * (1 + 0.3);
  int checked = 0, fading = 0;
  for (std::size_t i = 0; i < tiers.tier.size(); ++i) {
    const glm::dvec3 c = glm::dvec3(glm::dmat4(scene.objects[0].instances[i]) * glm::dvec4(centre, 1));
    const double measure = 2 * radius * focal / glm::dot(c - eye, forward);
    const double share = 32 * (hi - measure) / (hi - lo);
    const int tier = TRIVIEW_TIER_OF(tiers.tier[i]);
    if (tier == TRIVIEW_TIER_CULLED) continue;
    if (std::abs(measure - lo) < 1e-3 || std::abs(measure - hi) < 1e-3 ||
        std::abs(share - std::floor(share) - 0.5) < 1e-3)
      continue;  // too close to a bound or a rounding edge for float
    ++checked;
    if (measure >= hi || std::lround(share) <= 0) {
      EXPECT_EQ(tier, TRIVIEW_TIER_THREEVIEW) << i << ": measure " << measure;
    } else if (measure < lo || std::lround(share) >= 32) {
      EXPECT_EQ(tier, TRIVIEW_TIER_BILLBOARD) << i << ": measure " << measure;
    } else {
      ++fading;
      EXPECT_EQ(tier, TRIVIEW_TIER_CROSSFADE) << i << ": measure " << measure;
      EXPECT_EQ(int(TRIVIEW_FADE_SHARE(tiers.tier[i])), int(std::lround(share)))
          << i << ": measure " << measure;
    }
  }
  EXPECT_GT(checked, 150);
  EXPECT_GT(fading, 20);
}

TEST(Crossfade, WithNothingInTheBandTheBytesOfNoCrossfade) {
  // Near and far rows, none of them within the band: the crossfade variant draws what the
  // plain one draws.
  Scene scene = one_object_scene({0, 2, 0}, {0, 0, -30}, 128, 72, 40);
  scene.effects.outputs.depth = scene.effects.outputs.instance_id = scene.effects.outputs.lod = true;
  scene.camera.far_plane = 5000;
  scene.objects[0].instances.clear();
  for (int i = 0; i < 40; ++i)
    scene.objects[0].instances.push_back(
        glm::translate(glm::mat4(1), glm::vec3(0.9f * (i % 5 - 2), 0, (i < 20 ? -4.0f : -60.0f) - 0.3f * i)));
  scene.lod.billboard_below = 12;
  ComputeThreeView::Tiers plain_tiers;
  const Framebuffer plain = render(scene, 1, &plain_tiers);
  scene.effects.crossfade = 0.1f;
  ComputeThreeView::Tiers faded_tiers;
  const Framebuffer faded = render(scene, 1, &faded_tiers);
  ASSERT_EQ(std::count(faded_tiers.tier.begin(), faded_tiers.tier.end(), TRIVIEW_TIER_CROSSFADE), 0);
  EXPECT_EQ(plain_tiers.tier, faded_tiers.tier);
  EXPECT_GT(std::count(plain_tiers.tier.begin(), plain_tiers.tier.end(), TRIVIEW_TIER_BILLBOARD), 10);
  EXPECT_EQ(plain.color, faded.color);
  EXPECT_EQ(plain.depth, faded.depth);
  EXPECT_EQ(plain.instance_id, faded.instance_id);
  EXPECT_EQ(plain.lod, faded.lod);
}

// Tori out to the horizon, a wide band about the billboard bound.
const char* kFadingField = R"({
  "camera": {"position": [0, 4, 30], "target": [0, 0, 0], "width": 320, "height": 200, "far": 800},
  "effects": {"outputs": ["depth", "instance_id", "lod"], "crossfade": 0.6},
  "objects": [{"mesh": "builtin:torus", "bake": {"res": 32},
               "instances": {"random": {"count": 2000, "seed": 4, "min": [-60, 0, -400], "max": [60, 0, 20]}}}],
  "lod": {"splat_below": 2, "billboard_below": 20},
  "render": {"background": [0.5, 0.6, 0.8, 1]}
})";

TEST(Crossfade, ComputeAndRasterPickTheSamePixels) {
  const Scene scene = parse_scene(kFadingField, "fading.json");
  SceneRenderers renderers(context(), scene);
  const std::unique_ptr<Renderer> compute_path = renderers.make(RenderPath::compute);
  const std::unique_ptr<Renderer> raster_path = renderers.make(RenderPath::raster);
  const Framebuffer compute = compute_path->render(5), raster = raster_path->render(5);
  expect_finite(raster);
  const std::string tiers = compute_path->summary().front();
  EXPECT_EQ(tiers, raster_path->summary().front()) << "the same selection";
  EXPECT_FALSE(contains(tiers, " 0 crossfading")) << tiers;
  EXPECT_TRUE(contains(tiers, "crossfading")) << tiers;
  const FrameComparison c = compare_frames(compute, raster);
  EXPECT_LE(c.silhouette_mismatch_percent, 1.0);
  EXPECT_GE(c.color_psnr, 35.0);
  int same_tier = 0, both = 0, billboard = 0, threeview = 0;
  for (std::size_t p = 0; p < raster.lod.size(); ++p)
    if (compute.instance_id[p] >= 0 && compute.instance_id[p] == raster.instance_id[p]) {
      ++both, same_tier += compute.lod[p] == raster.lod[p];
      billboard += compute.lod[p] == TRIVIEW_TIER_BILLBOARD;
      threeview += compute.lod[p] == TRIVIEW_TIER_THREEVIEW;
    }
  EXPECT_EQ(same_tier, both) << "a pixel shows the one tier the pattern picks on both paths";
  EXPECT_GT(billboard, 100);
  EXPECT_GT(threeview, 100);
}

TEST(Crossfade, BadFieldsAreNamed) {
  auto error_of = [](const std::string& effects, const std::string& lod) {
    try {
      parse_scene(R"({"objects": [{"mesh": "builtin:torus"}], "effects": )" + effects + lod + "}",
                  "scene.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string with_bound = R"(, "lod": {"billboard_below": 10})";
  EXPECT_TRUE(contains(error_of(R"({"crossfade": 1.5})", with_bound), "effects.crossfade: must be in [0, 1]"))
      << error_of(R"({"crossfade": 1.5})", with_bound);
  EXPECT_TRUE(
      contains(error_of(R"({"crossfade": "wide"})", with_bound), "effects.crossfade: must be a number"));
  EXPECT_TRUE(contains(error_of(R"({"crossfade": 0.2})", ""), "effects.crossfade: fades an object"))
      << error_of(R"({"crossfade": 0.2})", "");
  EXPECT_EQ(error_of(R"({"crossfade": 0.2})", with_bound), "(no error)");
}

TEST(CrossfadeCli, SameBytesAtAnyThreadCountAndTheEffectsTableSaysItIsOn) {
  const std::string dir = temp_dir("crossfade-cli");
  write_file(dir + "/fading.json", kFadingField);
  const std::string scene = dir + "/fading.json";
  expect_same_render_at_one_and_two_threads(scene, dir);
  const Process stats = run_triview("render " + scene + " --stats -o " + dir + "/s.png");
  ASSERT_EQ(stats.exit_code, 0) << stats.output;
  EXPECT_TRUE(effect_row(stats.output, "crossfade")
                  .starts_with("on   CROSSFADE=1 (3-view to billboard over 14 to 26)"))
      << stats.output;
  EXPECT_TRUE(contains(stats.output, "crossfading")) << stats.output;
  write_file(dir + "/bad.json", R"({"objects": [{"mesh": "builtin:torus"}], "effects": {"crossfade": 0.5}})");
  const Process bad = run_triview("render " + dir + "/bad.json -o " + dir + "/bad.png");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(contains(bad.output, "effects.crossfade")) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png"));
}

}  // namespace
}  // namespace triview::test
