// The dithered crossfade of a crowd's characters between their near geometry and their
// billboard (effects.crossfade with crowd.lod.tiers 2): detail selection's share against a
// CPU reference of the bound, a fading character in both lists, each of its pixels exactly the
// geometry's or the billboard's as kernels/common/crossfade.h picks, on the compute path and
// the raster path alike; with nothing in the band, the bytes of no crossfade.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "display/raster/raster_crowd.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/render/compute_crowd.hpp"
#include "host/scene/scene.hpp"
#include "tests/crowd_support.hpp"
#include "tests/gl_support.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"
#include "threeview/trace_shared.h"
// The pattern is the specification the kernels and shaders are held to.
#include "common/crossfade.h"

namespace triview::test {
namespace {

// A few characters well apart and six units tall, seen from above at an angle so that they
// stand from about 25 to 73 units away: with threshold 0.6 and far 100 the geometry bound is
// at 40 units and a band of 0.6 runs from 28 to 52.
Scene spaced_crowd(const std::string& lod, float crossfade) {
  const std::string scene = R"({"camera": {"position": [0, 25, 45], "target": [0, 0, 0], "width": 240,
        "height": 160, "far": 100, "fov_y": 50},
      "effects": {"outputs": ["depth", "instance_id", "lod"], "crossfade": )" +
                            std::to_string(crossfade) + R"(},
      "crowd": {"count": 20, "seed": 3, "area": {"min": [-24, -25], "max": [24, 30]}, "height": 6,
                "behavior": "stand", "animate": false, "lod": )" +
                            lod + ", " + kSmallAtlas + "}}";
  return parse_scene(scene, "crowd.json");
}
constexpr const char* kBanded = R"({"threshold": 0.6, "magnification": 0})";

Framebuffer render(const Scene& scene, int frame, std::vector<std::uint8_t>* tiers = nullptr) {
  ComputeCrowd renderer = make_renderer(scene);
  const Framebuffer fb = renderer.render(frame);
  expect_finite(fb);
  if (tiers) *tiers = renderer.passes().tiers();
  return fb;
}

TEST(CrowdCrossfade, EachPixelIsTheGeometryOrTheBillboardAsThePatternPicks) {
  // All geometry (every visible weight above 0), all billboard (none above 1), and faded.
  const Scene geometry_scene = spaced_crowd(R"({"threshold": 0, "magnification": 0})", 0);
  const Scene billboard_scene = spaced_crowd(R"({"threshold": 1, "magnification": 0})", 0);
  const Scene faded_scene = spaced_crowd(kBanded, 0.6f);
  int fading = 0, geometry = 0, billboard = 0;
  for (const int frame : {0, 3}) {
    const Framebuffer near = render(geometry_scene, frame), far_tier = render(billboard_scene, frame);
    std::vector<std::uint8_t> tiers;
    const Framebuffer faded = render(faded_scene, frame, &tiers);
    std::size_t far_pixels = 0, both_pixels = 0, overlaps = 0, covered = 0;
    for (int y = 0, p = 0; y < faded.height; ++y)
      for (int x = 0; x < faded.width; ++x, ++p) {
        // Where two characters overlap, which one each path shows is a matter of both
        // silhouettes: left out, and counted.
        if (near.instance_id[p] >= 0 && far_tier.instance_id[p] >= 0 &&
            near.instance_id[p] != far_tier.instance_id[p]) {
          ++overlaps;
          continue;
        }
        covered += near.instance_id[p] >= 0 || far_tier.instance_id[p] >= 0;
        const std::int32_t id = std::max(near.instance_id[p], far_tier.instance_id[p]);
        const std::uint8_t byte = id < 0 ? 0 : tiers[std::size_t(id)];
        const bool crossfading = TRIVIEW_TIER_OF(byte) == CROWD_TIER_CROSSFADE;
        const bool far = TRIVIEW_TIER_OF(byte) == CROWD_TIER_IMPOSTOR ||
                         (crossfading && tv_fade_far(x, y, id, frame, TRIVIEW_FADE_SHARE(byte)));
        const Framebuffer& expected = far ? far_tier : near;
        ASSERT_EQ(faded.instance_id[p], expected.instance_id[p]) << x << "," << y << " frame " << frame;
        ASSERT_EQ(faded.color[p], expected.color[p]) << x << "," << y << " frame " << frame;
        ASSERT_EQ(faded.depth[p], expected.depth[p]) << x << "," << y << " frame " << frame;
        if (expected.instance_id[p] >= 0) {
          ASSERT_EQ(int(faded.lod[p]), far ? TRIVIEW_TIER_BILLBOARD : TRIVIEW_TIER_GEOMETRY)
              << "the lod output names the tier drawn";
        }
        if (crossfading && near.instance_id[p] >= 0 && far_tier.instance_id[p] >= 0)
          ++both_pixels, far_pixels += far;
      }
    for (std::uint8_t b : tiers) {
      fading += TRIVIEW_TIER_OF(b) == CROWD_TIER_CROSSFADE;
      geometry += b == CROWD_TIER_GEOMETRY;
      billboard += b == CROWD_TIER_IMPOSTOR;
    }
    EXPECT_LT(double(overlaps), 0.03 * double(covered)) << "characters stand apart in this scene";
    EXPECT_GT(both_pixels, 100u) << "frame " << frame;
    EXPECT_GT(far_pixels, 0u);
    EXPECT_LT(far_pixels, both_pixels);
  }
  EXPECT_GT(fading, 0);
  EXPECT_GT(geometry, 0);
  EXPECT_GT(billboard, 0);
}

TEST(CrowdCrossfade, SharesFollowTheBoundAsACpuReferenceSays) {
  // Both bounds: the weight threshold and (magnification 1) the depth at which a character
  // stands taller than its cell's texels.
  for (const char* lod : {kBanded, R"({"threshold": 0.2, "magnification": 0.5})"}) {
    const Scene scene = crowd_scene(R"("count": 3003, "lod": )" + std::string(lod) + ", " + kSmallAtlas,
                                    R"({"position": [0, 8, 40], "target": [0, 0, 0], "width": 160,
                                        "height": 120, "far": 100})");
    Scene faded = scene;
    faded.effects.crossfade = 0.5f;
    ComputeCrowd renderer = make_renderer(faded);
    const CrowdCounts counts = renderer.select();
    const std::vector<std::uint8_t> tiers = renderer.passes().tiers();
    const std::vector<CrowdCharacter> characters = renderer.passes().characters();
    const std::vector<float> map = renderer.passes().lod_map();
    const CrowdFrame f = renderer.frame_params();
    const int size = f.lod_size;
    const glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
    std::uint32_t fading = 0, checked = 0;
    std::vector<int> shares;
    for (std::size_t i = 0; i < characters.size(); ++i) {
      auto texel = [&](float v, int axis) {
        return std::clamp(
            int(std::floor((v - f.area_min[axis]) / (f.area_max[axis] - f.area_min[axis]) * size)), 0,
            size - 1);
      };
      const double w = map[std::size_t(texel(characters[i].z, 1)) * size + texel(characters[i].x, 0)];
      const double depth =
          glm::dot(glm::vec3(characters[i].x, f.center_y, characters[i].z) - scene.camera.position, forward);
      const double r = std::max(std::isinf(f.geometry_depth) ? 0.0 : depth / f.geometry_depth,
                                (1 - w) / (1 - double(f.threshold)));
      const double lo = 1 - 0.25, hi = 1 + 0.25, exact = 32 * (r - lo) / (hi - lo);
      // A share on a rounding edge, or a ratio on a bound, may go either way.
      // (Culled characters, w at most visibility, are culled whatever r is.)
      const bool in_band = r >= lo - 1e-5 && r < hi + 1e-5;
      if (w > f.visibility && ((in_band && std::abs(exact - std::floor(exact) - 0.5) < 1e-3) ||
                               std::abs(r - lo) < 1e-5 || std::abs(r - hi) < 1e-5 || std::abs(r - 1) < 1e-5))
        continue;
      ++checked;
      const int share = int(std::lround(exact));
      int expected = r < 1 ? CROWD_TIER_GEOMETRY : w > f.visibility ? CROWD_TIER_IMPOSTOR : CROWD_TIER_CULLED;
      if (r >= lo && r < hi && w > f.visibility && share > 0 && share < 32)
        expected = TRIVIEW_TIER_BYTE(CROWD_TIER_CROSSFADE, share);
      ASSERT_EQ(int(tiers[i]), expected) << "character " << i << " at r " << r << " (" << lod << ")";
      fading += TRIVIEW_TIER_OF(expected) == CROWD_TIER_CROSSFADE;
      if (TRIVIEW_TIER_OF(expected) == CROWD_TIER_CROSSFADE) shares.push_back(share);
    }
    EXPECT_GT(checked, 2900u);
    EXPECT_EQ(counts.fading, std::uint32_t(std::count_if(tiers.begin(), tiers.end(), [](std::uint8_t b) {
                return TRIVIEW_TIER_OF(b) == CROWD_TIER_CROSSFADE;
              })));
    EXPECT_GT(fading, 20u) << lod;
    std::sort(shares.begin(), shares.end());
    EXPECT_GT(std::unique(shares.begin(), shares.end()) - shares.begin(), 10)
        << "many blends across the band";

    // Both lists hold a fading character, each in ascending order.
    const std::vector<std::int32_t> list = renderer.passes().list();
    ASSERT_EQ(list.size(), 2 * characters.size()) << "room for every character in both lists";
    std::vector<std::int32_t> impostors, geometry;
    for (std::size_t i = 0; i < tiers.size(); ++i) {
      const int tier = TRIVIEW_TIER_OF(tiers[i]);
      if (tier == CROWD_TIER_IMPOSTOR || tier == CROWD_TIER_CROSSFADE) impostors.push_back(std::int32_t(i));
      if (tier == CROWD_TIER_GEOMETRY || tier == CROWD_TIER_CROSSFADE) geometry.push_back(std::int32_t(i));
    }
    ASSERT_EQ(counts.impostors, impostors.size());
    ASSERT_EQ(counts.geometry, geometry.size());
    for (std::size_t k = 0; k < impostors.size(); ++k) ASSERT_EQ(list[k], impostors[k]);
    for (std::size_t k = 0; k < geometry.size(); ++k) ASSERT_EQ(list[list.size() - 1 - k], geometry[k]);
  }
}

TEST(CrowdCrossfade, WithNothingInTheBandTheBytesOfNoCrossfade) {
  // The bound 1 unit away: no character comes near the band.
  const char* lod = R"({"threshold": 0.99, "magnification": 0})";
  const Framebuffer plain = render(spaced_crowd(lod, 0), 2), faded = render(spaced_crowd(lod, 0.6f), 2);
  EXPECT_EQ(plain.color, faded.color);
  EXPECT_EQ(plain.depth, faded.depth);
  EXPECT_EQ(plain.instance_id, faded.instance_id);
  EXPECT_EQ(plain.lod, faded.lod);
}

TEST(CrowdCrossfade, ComputeAndRasterPickTheSamePixels) {
  gl_context();
  Scene scene = crowd_scene(
      R"("count": 4000, "lod": {"threshold": 0.7, "magnification": 0}, )" + std::string(kSmallAtlas),
      R"({"position": [0, 6, 36], "target": [0, 0, 0], "width": 200, "height": 140,
                                "far": 90})");
  scene.effects.crossfade = 0.6f;
  scene.effects.outputs.instance_id = scene.effects.outputs.lod = scene.effects.outputs.depth = true;
  const CrowdAssets assets = load_crowd_assets(*scene.crowd, "crowd.json");
  auto passes = std::make_shared<CrowdPasses>(context(), scene, assets);
  ComputeCrowd compute(context(), scene, passes);
  RasterCrowd raster(passes, scene);
  const Framebuffer a = compute.render(4), b = raster.render(4);
  expect_finite(a);
  expect_finite(b);
  EXPECT_GT(passes->last_counts().fading, 50u);
  EXPECT_TRUE(contains(compute.summary().front(), " of them crossfading")) << compute.summary().front();
  const FrameComparison c = compare_frames(a, b);
  EXPECT_LE(c.silhouette_mismatch_percent, 1.0);
  EXPECT_GE(c.color_psnr, 35.0);
  std::size_t both = 0, same_tier = 0, geometry = 0, billboard = 0;
  const std::vector<std::uint8_t> tiers = passes->tiers();
  for (std::size_t p = 0; p < a.lod.size(); ++p)
    if (a.instance_id[p] >= 0 && a.instance_id[p] == b.instance_id[p] &&
        TRIVIEW_TIER_OF(tiers[std::size_t(a.instance_id[p])]) == CROWD_TIER_CROSSFADE) {
      ++both, same_tier += a.lod[p] == b.lod[p];
      geometry += a.lod[p] == TRIVIEW_TIER_GEOMETRY;
      billboard += a.lod[p] == TRIVIEW_TIER_BILLBOARD;
    }
  EXPECT_GT(geometry, 100u);
  EXPECT_GT(billboard, 100u);
  // The raster path's lod output comes from the same ids and pattern; what matters is that
  // its fragments were kept where the compute path drew that character.
  EXPECT_EQ(same_tier, both);
  std::size_t fading_pixels = 0, agreeing = 0;
  for (std::size_t p = 0; p < a.lod.size(); ++p)
    if (a.instance_id[p] >= 0 &&
        TRIVIEW_TIER_OF(tiers[std::size_t(a.instance_id[p])]) == CROWD_TIER_CROSSFADE)
      ++fading_pixels, agreeing += a.instance_id[p] == b.instance_id[p];
  EXPECT_GE(double(agreeing), 0.97 * double(fading_pixels)) << "a fading character's pixels on both paths";
}

TEST(CrowdCrossfade, BadFieldsAreNamed) {
  auto error_of = [](const std::string& crowd_lod) {
    try {
      parse_scene(R"({"effects": {"crossfade": 0.3}, "crowd": {"count": 10, "lod": )" + crowd_lod + "}}",
                  "scene.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_TRUE(contains(error_of(R"({"tiers": 1})"), "scene.json: effects.crossfade: fades an object"))
      << error_of(R"({"tiers": 1})");
  EXPECT_TRUE(contains(error_of(R"({"tiers": 1})"), "crowd.lod.tiers 2")) << error_of(R"({"tiers": 1})");
  EXPECT_EQ(error_of(R"({"tiers": 2})"), "(no error)");
}

TEST(CrowdCrossfadeCli, SameBytesAtAnyThreadCountAndTheEffectsTableSaysItIsOn) {
  const std::string dir = temp_dir("crowd-crossfade-cli");
  write_file(dir + "/crowd.json", R"({
    "camera": {"position": [0, 6, 36], "target": [0, 0, 0], "width": 200, "height": 140, "far": 90},
    "effects": {"outputs": ["depth", "instance_id", "lod"], "crossfade": 0.5},
    "crowd": {"count": 3000, "lod": {"threshold": 0.7, "magnification": 0},
              "atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 16}}
  })");
  const std::string scene = dir + "/crowd.json";
  expect_same_render_at_one_and_two_threads(scene, dir);
  const Process stats = run_triview("render " + scene + " --stats -o " + dir + "/s.png");
  ASSERT_EQ(stats.exit_code, 0) << stats.output;
  EXPECT_TRUE(effect_row(stats.output, "crowd crossfade")
                  .starts_with("on   CROSSFADE=1 (geometry to billboard over 0.75 to 1.25 times"))
      << stats.output;
  EXPECT_TRUE(contains(stats.output, " of them crossfading")) << stats.output;
}

}  // namespace
}  // namespace triview::test
