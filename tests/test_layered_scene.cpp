// A scene of objects and a crowd: one frame, one depth test, ids kept apart; the same on the
// compute and the raster path, at any thread count and across shards.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <set>

#include "display/renderers.hpp"
#include "host/core/frame_compare.hpp"
#include "host/core/strprintf.hpp"
#include "host/render/layered_renderer.hpp"
#include "host/scene/scene.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"

namespace triview {
namespace {

using namespace test;

// Characters spinning on a 12 x 12 square among impostor trees standing on the same ground,
// some in front of characters and some behind them.
const char* kMixedScene = R"({
  "camera": {"position": [0, 4, 16], "target": [0, 1, 0], "fov_y": 45, "width": 160, "height": 120, "far": 100},
  "objects": [{"name": "trees", "mesh": "builtin:tree", "bake": {"res": 64},
               "transform": {"translate": [0, 1.2, 0], "scale": 1.2},
               "instances": {"random": {"count": 12, "seed": 3, "min": [-5, 0, -5], "max": [5, 0, 5]}}}],
  "crowd": {"count": 96, "area": {"min": [-6, -6], "max": [6, 6]}, "behavior": "spin", "seed": 2,
            "atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 24}},
  "effects": {"outputs": ["depth", "instance_id"]},
  "render": {"background": [0.5, 0.6, 0.8, 1]}
})";

Framebuffer layer(int width, int height) {
  Framebuffer fb;
  fb.width = width;
  fb.height = height;
  fb.outputs.depth = fb.outputs.instance_id = fb.outputs.iterations = fb.outputs.lod = true;
  const std::size_t pixels = std::size_t(width) * height;
  fb.color.assign(pixels, glm::vec4(0));
  fb.depth.assign(pixels, 1000.0f);
  fb.gl_depth.assign(pixels, 1.0f);
  fb.instance_id.assign(pixels, -1);
  fb.lod.assign(pixels, 0);
  return fb;
}

TEST(LayeredMerge, NearestWinsTheFirstOnATieIdsShiftIterationsAdd) {
  Framebuffer objects = layer(4, 1), crowd = layer(4, 1);
  objects.iterations = {3, 5, 0, 7};  // the crowd marches nothing: no iterations channel
  crowd.iterations.clear();
  // Pixel 0: only objects; 1: both, the crowd nearer; 2: only the crowd; 3: a tie.
  objects.depth = {2, 9, 1000, 4};
  objects.instance_id = {0, 1, -1, 2};
  objects.color = {glm::vec4(1, 0, 0, 1), glm::vec4(1, 0, 0, 1), glm::vec4(0), glm::vec4(1, 0, 0, 1)};
  objects.lod = {2, 2, 0, 3};
  crowd.depth = {1000, 5, 6, 4};
  crowd.instance_id = {-1, 0, 7, 1};
  crowd.color = {glm::vec4(0), glm::vec4(0, 1, 0, 1), glm::vec4(0, 1, 0, 1), glm::vec4(0, 1, 0, 1)};
  crowd.lod = {0, 4, 1, 4};
  Framebuffer out;
  out.width = 4;
  out.height = 1;
  out.outputs = objects.outputs;
  merge_nearest({&objects, &crowd}, {0, 10}, out);
  EXPECT_EQ(out.instance_id, (std::vector<std::int32_t>{0, 10, 17, 2}));
  EXPECT_EQ(out.depth, (std::vector<float>{2, 5, 6, 4}));
  EXPECT_EQ(out.lod, (std::vector<std::uint8_t>{2, 4, 1, 3}));
  EXPECT_EQ(out.iterations, (std::vector<std::int32_t>{3, 5, 0, 7}));
  EXPECT_EQ(out.color[1], glm::vec4(0, 1, 0, 1));
  EXPECT_EQ(out.color[3], glm::vec4(1, 0, 0, 1));
  Framebuffer small = layer(3, 1);
  EXPECT_THROW(merge_nearest({&objects, &small}, {0, 0}, out), RuntimeError);
}

std::int32_t object_instances(const Scene& scene) {
  std::int32_t n = 0;
  for (const SceneObject& object : scene.objects) n += std::int32_t(object.instances.size());
  return n;
}

// The mixed frame against its two parts, each a scene of its own rendered alone: every pixel
// is the nearer part's, both parts show, each in front of the other somewhere, and the ids say
// which part and which instance.
TEST(MixedScene, EveryPixelIsTheNearerPartRenderedAlone) {
  const Scene scene = parse_scene(kMixedScene, "mixed.json");
  Scene objects_only = scene, crowd_only = scene;
  objects_only.crowd.reset();
  crowd_only.objects.clear();
  const Framebuffer mixed = SceneRenderers(context(), scene).make(RenderPath::compute)->render(0);
  const Framebuffer objects = SceneRenderers(context(), objects_only).make(RenderPath::compute)->render(0);
  const Framebuffer crowd = SceneRenderers(context(), crowd_only).make(RenderPath::compute)->render(0);
  const std::int32_t first_character = object_instances(scene);
  ASSERT_EQ(first_character, 12);
  std::size_t from_objects = 0, from_crowd = 0, objects_in_front = 0, crowd_in_front = 0;
  std::set<std::int32_t> trees, characters;
  for (std::size_t i = 0; i < mixed.color.size(); ++i) {
    ASSERT_TRUE(std::isfinite(mixed.depth[i]) && std::isfinite(mixed.color[i].r)) << i;
    const bool object_nearer = !(crowd.depth[i] < objects.depth[i]);
    const Framebuffer& nearer = object_nearer ? objects : crowd;
    ASSERT_EQ(mixed.color[i], nearer.color[i]) << "pixel " << i;
    ASSERT_EQ(mixed.depth[i], nearer.depth[i]) << "pixel " << i;
    const std::int32_t id = mixed.instance_id[i];
    if (id < 0) {
      EXPECT_EQ(nearer.instance_id[i], -1);
      continue;
    }
    if (id < first_character) {
      EXPECT_TRUE(object_nearer);
      EXPECT_EQ(id, objects.instance_id[i]);
      trees.insert(id);
      ++from_objects;
      objects_in_front += crowd.instance_id[i] >= 0;
    } else {
      EXPECT_FALSE(object_nearer);
      EXPECT_EQ(id - first_character, crowd.instance_id[i]);
      characters.insert(id - first_character);
      ++from_crowd;
      crowd_in_front += objects.instance_id[i] >= 0;
    }
  }
  EXPECT_GT(from_objects, 500u);
  EXPECT_GT(from_crowd, 500u);
  EXPECT_GT(objects_in_front, 20u) << "no tree stands in front of a character";
  EXPECT_GT(crowd_in_front, 20u) << "no character stands in front of a tree";
  EXPECT_GE(trees.size(), 6u);
  EXPECT_GE(characters.size(), 20u);
  EXPECT_LT(*characters.rbegin(), 96);
}

TEST(MixedScene, ComputeAndRasterAgree) {
  const Scene scene = parse_scene(kMixedScene, "mixed.json");
  SceneRenderers renderers(context(), scene);
  const Framebuffer compute = renderers.make(RenderPath::compute)->render(0);
  const Framebuffer raster = renderers.make(RenderPath::raster)->render(0);
  const FrameComparison c = compare_frames(compute, raster);
  EXPECT_LE(c.silhouette_mismatch_percent, 1.0);
  EXPECT_GE(c.color_psnr, 35.0);
  EXPECT_GT(c.both, 2000u);
  EXPECT_FALSE(renderers.unavailable(RenderPath::geometry).empty());
}

// Tori out to the horizon in all three tiers, and the same with a crowd walking among them.
const char* kTieredScene = R"({
  "camera": {"position": [0, 4, 30], "target": [0, 0, 0], "width": 320, "height": 200, "far": 800},
  "effects": {"outputs": ["depth", "instance_id", "lod"]},
  "objects": [{"mesh": "builtin:torus", "bake": {"res": 32},
               "instances": {"random": {"count": 3000, "seed": 4, "min": [-60, 0, -600], "max": [60, 0, 20]}}}],
  "lod": {"splat_below": 3, "billboard_below": 16},
  "render": {"background": [0.5, 0.6, 0.8, 1]}%s
})";

std::array<int, TRIVIEW_TIERS> pixels_by_tier(const Framebuffer& fb) {
  std::array<int, TRIVIEW_TIERS> n{};
  for (std::uint8_t t : fb.lod) ++n[t];
  return n;
}

// The pixels where both frames show the same instance, and of those the ones where they also
// show it in the same tier.
int pixels_of_the_same_instance(const Framebuffer& a, const Framebuffer& b) {
  int n = 0;
  for (std::size_t p = 0; p < a.instance_id.size(); ++p)
    n += a.instance_id[p] >= 0 && a.instance_id[p] == b.instance_id[p];
  return n;
}
int pixels_of_the_same_tier(const Framebuffer& a, const Framebuffer& b) {
  int n = 0;
  for (std::size_t p = 0; p < a.instance_id.size(); ++p)
    n += a.instance_id[p] >= 0 && a.instance_id[p] == b.instance_id[p] && a.lod[p] == b.lod[p];
  return n;
}

TEST(RasterTiers, TheRasterPathDrawsTheComputePathsTiers) {
  const Scene scene = parse_scene(strprintf(kTieredScene, ""), "tiered.json");
  SceneRenderers renderers(context(), scene);
  const std::unique_ptr<Renderer> compute_path = renderers.make(RenderPath::compute);
  const std::unique_ptr<Renderer> raster_path = renderers.make(RenderPath::raster);
  const Framebuffer compute = compute_path->render(0), raster = raster_path->render(0);
  expect_finite(raster);
  EXPECT_EQ(compute_path->summary().front(), raster_path->summary().front()) << "the same selection";
  const std::array<int, TRIVIEW_TIERS> tiers = pixels_by_tier(raster);
  for (int t : {TRIVIEW_TIER_SPLAT, TRIVIEW_TIER_BILLBOARD, TRIVIEW_TIER_THREEVIEW})
    EXPECT_GT(tiers[t], 30) << "tier " << t << " should draw pixels on the raster path";
  const FrameComparison c = compare_frames(compute, raster);
  EXPECT_LE(c.silhouette_mismatch_percent, 1.0);
  EXPECT_GE(c.color_psnr, 35.0);
  EXPECT_EQ(pixels_of_the_same_tier(compute, raster), pixels_of_the_same_instance(compute, raster))
      << "a pixel of one instance shows its one tier on both paths";
}

TEST(RasterTiers, ObjectsInTiersAndACrowdAgreeBetweenThePaths) {
  const Scene scene = parse_scene(
      strprintf(kTieredScene, R"(, "crowd": {"count": 2000, "area": {"min": [-40, -200], "max": [40, 10]},
                                              "behavior": "walk", "seed": 5})"),
      "tiered-crowd.json");
  SceneRenderers renderers(context(), scene);
  const Framebuffer compute = renderers.make(RenderPath::compute)->render(2);
  const Framebuffer raster = renderers.make(RenderPath::raster)->render(2);
  expect_finite(raster);
  const FrameComparison c = compare_frames(compute, raster);
  EXPECT_LE(c.silhouette_mismatch_percent, 1.0);
  EXPECT_GE(c.color_psnr, 35.0);
  EXPECT_GT(c.both, 5000u);
  const std::array<int, TRIVIEW_TIERS> tiers = pixels_by_tier(raster);
  for (int t : {TRIVIEW_TIER_SPLAT, TRIVIEW_TIER_BILLBOARD, TRIVIEW_TIER_THREEVIEW})
    EXPECT_GT(tiers[t], 30) << "tier " << t;
}

TEST(RasterTiers, BothPartsCrossfadingAgreeBetweenThePaths) {
  // Each part binds its own tier bytes for its shaders' crossfade: a mix-up would show here.
  Scene scene = parse_scene(
      strprintf(kTieredScene, R"(, "crowd": {"count": 2000, "area": {"min": [-40, -200], "max": [40, 10]},
                                              "behavior": "walk", "seed": 5, "lod": {"magnification": 0}})"),
      "tiered-crowd.json");
  scene.effects.crossfade = 0.5f;
  SceneRenderers renderers(context(), scene);
  const std::unique_ptr<Renderer> compute_path = renderers.make(RenderPath::compute);
  const std::unique_ptr<Renderer> raster_path = renderers.make(RenderPath::raster);
  const Framebuffer compute = compute_path->render(2), raster = raster_path->render(2);
  expect_finite(compute);
  expect_finite(raster);
  std::string summary;
  for (const std::string& line : compute_path->summary()) summary += line + "\n";
  EXPECT_TRUE(contains(summary, "crossfading,") && !contains(summary, " 0 crossfading")) << summary;
  EXPECT_TRUE(contains(summary, " of them crossfading") && !contains(summary, " 0 of them")) << summary;
  const FrameComparison c = compare_frames(compute, raster);
  EXPECT_LE(c.silhouette_mismatch_percent, 1.0);
  EXPECT_GE(c.color_psnr, 35.0);
  const int both = pixels_of_the_same_instance(compute, raster);
  EXPECT_GT(both, 5000);
  EXPECT_EQ(pixels_of_the_same_tier(compute, raster), both)
      << "a pixel shows the one tier the pattern picks on both paths";
}

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(MixedCli, SameBytesAtAnyThreadCountAndAcrossShardsWithStatsForBothParts) {
  const std::string dir = temp_dir("mixed-cli");
  write_file(dir + "/mixed.json", kMixedScene);
  const std::string scene = dir + "/mixed.json";
  const Process one = run_triview("render " + scene + " --frames 0-3 -o " + dir + "/one/f_%02d.exr",
                                  "POCL_MAX_PTHREAD_COUNT=1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  for (int shard = 0; shard < 2; ++shard) {
    const Process p = run_triview("render " + scene + " --frames 0-3 --shard " + std::to_string(shard) +
                                      "/2 -o " + dir + "/two/f_%02d.exr",
                                  "POCL_MAX_PTHREAD_COUNT=2");
    ASSERT_EQ(p.exit_code, 0) << p.output;
  }
  const std::vector<std::string> names = names_in(dir + "/one");
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(names, names_in(dir + "/two"));
  for (const std::string& name : names)
    EXPECT_EQ(read_file(dir + "/one/" + name), read_file(dir + "/two/" + name)) << name;
  EXPECT_NE(read_file(dir + "/one/f_00.exr"), read_file(dir + "/one/f_03.exr")) << "characters should spin";

  const Process stats = run_triview("render " + scene + " --stats -o " + dir + "/s.png");
  ASSERT_EQ(stats.exit_code, 0) << stats.output;
  for (const char* part : {"compute 3-view + compute crowd", "12 instances", "96 characters", "objects/trace",
                           "crowd/1 update", "depth merge"})
    EXPECT_TRUE(contains(stats.output, part)) << part << " in\n" << stats.output;
  // The effects of both: the objects' texture and the crowd's tint and scale.
  EXPECT_TRUE(effect_row(stats.output, "texture").starts_with("on   TEXTURE=1")) << stats.output;
  EXPECT_TRUE(effect_row(stats.output, "tint").starts_with("on   TINT=1")) << stats.output;
  EXPECT_TRUE(effect_row(stats.output, "scale").starts_with("off  CROWD_SCALE=0")) << stats.output;
}

}  // namespace
}  // namespace triview
