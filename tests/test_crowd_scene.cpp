// The crowd's scene fields (host/scene/crowd_scene.*, crowd_assets.*): values and defaults,
// bad fields named, and what a model or the device's memory refuses.
#include <gtest/gtest.h>

#include "host/core/errors.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene.hpp"
#include "tests/crowd_support.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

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
  EXPECT_FALSE(d.crowd->scaled());
  const Scene scaled = parse_scene(R"({"crowd": {"scale": [0.8, 1.25]}})", "s.json");
  EXPECT_EQ(scaled.crowd->scale, glm::vec2(0.8f, 1.25f));
  EXPECT_TRUE(scaled.crowd->scaled());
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
      {R"({"crowd": {"scale": [2, 1]}})",
       "crowd.scale: must be [min, max] with 0.01 <= min <= max <= 100, got [2, 1]"},
      {R"({"crowd": {"scale": [0, 1]}})", "crowd.scale: must be [min, max] with 0.01 <= min"},
      {R"({"crowd": {"scale": [-1, 1]}})", "crowd.scale: must be [min, max] with 0.01 <= min"},
      {R"({"crowd": {"scale": [1, 1e39]}})", "crowd.scale[1]: must be within float range"},
      {R"({"crowd": {"scale": 1.5}})", "crowd.scale: must be an array of 2 numbers"},
      {R"({"objects": []})", "objects: needs at least one object"},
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
