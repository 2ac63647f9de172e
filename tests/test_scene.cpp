// Scene files: every field read, every bad field named; `triview render` from the outside.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "host/core/errors.hpp"
#include "host/scene/scene.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

Scene parse(const std::string& json) { return parse_scene(json, "/scenes/test.json"); }

// The error a bad scene raises.
std::string error_of(const std::string& json) {
  try {
    parse(json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kMinimal = R"({"objects": [{"mesh": "builtin:torus"}]})";

TEST(Scene, DefaultsForAMinimalScene) {
  const Scene scene = parse(kMinimal);
  EXPECT_EQ(scene.camera.width, 512);
  EXPECT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.effects.shading, Shading::lambert);
  EXPECT_TRUE(scene.effects.outputs.color);
  EXPECT_FALSE(scene.effects.outputs.depth);
  EXPECT_EQ(scene.render.mode, TraceMode::cylinder);
  EXPECT_EQ(scene.render.max_iterations, 256);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].mesh, "builtin:torus");
  EXPECT_EQ(scene.objects[0].instances.size(), 1u);
}

TEST(Scene, EveryField) {
  const Scene scene = parse(R"({
    "camera": {"position": [1, 2, 3], "target": [0, 1, 0], "up": [0, 1, 0], "fov_y": 30,
               "width": 320, "height": 200, "near": 0.5, "far": 50},
    "lights": [{"type": "directional", "direction": [0, -2, 0], "color": [0.5, 0.5, 1]}],
    "effects": {"shading": "phong", "texture": false, "outputs": ["depth", "iterations"], "ambient": [0, 0, 0]},
    "objects": [{"name": "bunny", "impostor": "bunny.exr", "mesh": "models/bunny.obj",
                 "bake": {"res": 128, "radius": 10, "epsilon": 0.01, "cube": true},
                 "transform": {"translate": [1, 0, 0], "rotate_deg": [0, 90, 0], "scale": 2},
                 "instances": {"grid": {"count": [3, 1, 2], "spacing": [2, 2, 2]}}},
                {"mesh": "builtin:tree", "instances": {"random": {"count": 5, "seed": 7, "min": [-1, 0, -1], "max": [1, 0, 1]}}}],
    "render": {"technique": "threeview", "mode": "df", "max_iterations": 64, "min_step": 0.5,
               "background": [0.1, 0.2, 0.3, 1]}
  })");
  EXPECT_EQ(scene.render.technique, Technique::threeview);
  EXPECT_EQ(scene.render.linear_steps, 10);  // the paper's True Impostors defaults
  EXPECT_EQ(scene.render.binary_steps, 8);
  EXPECT_EQ(scene.camera.height, 200);
  EXPECT_FLOAT_EQ(scene.camera.fov_y_deg, 30);
  EXPECT_FLOAT_EQ(scene.lights[0].direction.y, -1);  // normalized
  EXPECT_EQ(scene.effects.shading, Shading::phong);
  EXPECT_FALSE(scene.effects.texture);
  EXPECT_TRUE(scene.effects.outputs.depth && scene.effects.outputs.iterations && scene.effects.outputs.color);
  EXPECT_FALSE(scene.effects.outputs.normal);
  EXPECT_EQ(scene.objects[0].impostor, std::filesystem::path("/scenes/bunny.exr"));  // relative to the scene
  EXPECT_EQ(scene.objects[0].mesh, "/scenes/models/bunny.obj");
  EXPECT_EQ(scene.objects[0].bake.resolution, 128);
  EXPECT_TRUE(scene.objects[0].bake.cube);
  EXPECT_EQ(scene.objects[0].instances.size(), 6u);
  EXPECT_EQ(scene.objects[1].instances.size(), 5u);
  EXPECT_EQ(scene.render.mode, TraceMode::df);
  EXPECT_FLOAT_EQ(scene.render.min_step, 0.5f);
  // Scale 2 and a grid offset: the first instance's origin sits at translate + offset.
  const glm::vec4 origin = scene.objects[0].instances[0] * glm::vec4(0, 0, 0, 1);
  EXPECT_FLOAT_EQ(origin.x, 1 - 2);
  EXPECT_FLOAT_EQ(origin.z, -1);
}

TEST(Scene, LevelOfDetailFields) {
  EXPECT_EQ(parse(R"({"objects": [{"mesh": "x"}]})").lod.splat_below, 0.0f);
  const Scene scene = parse(R"({"lod": {"splat_below": 1.5, "splat": "none"}, "objects": [{"mesh": "x"}]})");
  EXPECT_EQ(scene.lod.splat_below, 1.5f);
  EXPECT_FALSE(scene.lod.splats);
  EXPECT_EQ(scene.lod.metric, LodMetric::pixels);
  EXPECT_EQ(
      parse(R"({"lod": {"metric": "weight", "splat_below": 0.2}, "objects": [{"mesh": "x"}]})").lod.metric,
      LodMetric::weight);
}

TEST(Scene, RandomPlacementIsSeeded) {
  const char* json =
      R"({"objects": [{"mesh": "builtin:sphere", "instances": {"random": {"count": 20, "seed": 3}}}]})";
  EXPECT_EQ(parse(json).objects[0].instances, parse(json).objects[0].instances);
}

TEST(Scene, BadFieldsAreNamed) {
  const std::pair<std::string, std::string> cases[] = {
      {"{", "not valid JSON"},
      {"[]", "must be an object"},
      {"{}", "objects: missing"},
      {R"({"objects": []})", "objects: needs at least one object"},
      {R"({"objects": [{}]})", "objects[0]: needs an impostor file, a mesh, or both"},
      {R"({"objects": [{"mesh": 3}]})", "objects[0].mesh: must be a string"},
      {R"({"camera": {"fov_y": 190}, "objects": [{"mesh": "x"}]})",
       "camera.fov_y: must be in (0, 180), got 190"},
      {R"({"camera": {"width": 0}, "objects": [{"mesh": "x"}]})",
       "camera.width: must be in [1, 16384], got 0"},
      {R"({"camera": {"position": [1, 2]}, "objects": [{"mesh": "x"}]})",
       "camera.position: must be an array of 3"},
      {R"({"camera": {"position": [0, 0, 0], "target": [0, 0, 0]}, "objects": [{"mesh": "x"}]})",
       "camera: position and target must differ"},
      {R"({"camera": {"near": 2, "far": 1}, "objects": [{"mesh": "x"}]})",
       "camera: far must be greater than near"},
      {R"({"camara": {}, "objects": [{"mesh": "x"}]})", "camara: unknown field"},
      {R"({"effects": {"shading": "toon"}, "objects": [{"mesh": "x"}]})",
       "effects.shading: must be one of none | lambert | phong, got 'toon'"},
      {R"({"effects": {"outputs": ["colour"]}, "objects": [{"mesh": "x"}]})",
       "effects.outputs[0]: must be one of"},
      {R"({"lights": [{"direction": [0, 0, 0]}], "objects": [{"mesh": "x"}]})",
       "lights[0]: direction must not be zero"},
      {R"({"render": {"mode": "sphere"}, "objects": [{"mesh": "x"}]})",
       "render.mode: must be one of df | cdf | cylinder"},
      {R"({"render": {"technique": "billboard"}, "objects": [{"mesh": "x"}]})",
       "render.technique: must be one of"},
      {R"({"render": {"max_iterations": 1.5}, "objects": [{"mesh": "x"}]})",
       "render.max_iterations: must be an integer"},
      {R"({"objects": [{"mesh": "x", "transform": {"scale": [1, 0, 1]}}]})",
       "objects[0].transform.scale: no component may be zero"},
      {R"({"objects": [{"mesh": "x", "instances": {}}]})",
       "objects[0].instances: give exactly one of grid or random"},
      {R"({"objects": [{"mesh": "x", "instances": {"random": {"count": 0}}}]})",
       "objects[0].instances.random.count: must be in [1, 1048576], got 0"},
      {R"({"objects": [{"mesh": "x", "bake": {"res": 0}}]})",
       "objects[0].bake.res: must be in [1, 16384], got 0"},
      {R"({"objects": [{"mesh": "x", "bake": {"layers": 6}}]})",
       "objects[0].bake.layers: must be a multiple of 4"},
      {R"({"render": {"technique": "true_impostor", "linear_steps": 0}, "objects": [{"mesh": "x"}]})",
       "render.linear_steps: must be in [1, 65536], got 0"},
      {R"({"render": {"binary_steps": -1}, "objects": [{"mesh": "x"}]})",
       "render.binary_steps: must be in [0, 64], got -1"},
      {R"({"lod": {"splat_below": -1}, "objects": [{"mesh": "x"}]})",
       "lod.splat_below: must be in [0, 1e+06]"},
      {R"({"lod": {"splat": "dot"}, "objects": [{"mesh": "x"}]})",
       "lod.splat: must be one of none | average"},
      {R"({"lod": {"billboard": 3}, "objects": [{"mesh": "x"}]})", "lod.billboard: unknown field"},
      {R"({"lod": {"metric": "distance"}, "objects": [{"mesh": "x"}]})",
       "lod.metric: must be one of pixels | weight"},
      {R"({"lod": {"metric": "weight", "billboard_below": 24}, "objects": [{"mesh": "x"}]})",
       "lod.billboard_below: must be in [0, 1]"},
  };
  for (const auto& [json, expected] : cases) {
    const std::string error = error_of(json);
    EXPECT_TRUE(contains(error, "/scenes/test.json: ")) << error;
    EXPECT_TRUE(contains(error, expected)) << json << "\n  gave: " << error;
  }
}

// Numbers beyond a double, beyond a float, or beyond the signed range of JSON integers are
// named with the file and the field, never escape as a JSON library's exception or wrap.
TEST(Scene, NumbersOutOfRangeAreNamedWithTheirField) {
  const std::pair<std::string, std::string> cases[] = {
      {R"({"objects": [{"mesh": "x", "transform": {"translate": [0, 1e400, 0]}}]})",
       "objects[0].transform.translate[1]: the number 1e400 is beyond what a double holds"},
      {R"({"camera": {"fov_y": -1e999}, "objects": [{"mesh": "x"}]})",
       "camera.fov_y: the number -1e999 is beyond"},
      {R"({"objects": [{"mesh": "x", "transform": {"translate": [0, 0, 1e300]}}]})",
       "objects[0].transform.translate[2]: must be within float range"},
      {R"({"objects": [{"mesh": "x", "transform": {"scale": 1e39}}]})",
       "objects[0].transform.scale: must be within float range"},
      {R"({"camera": {"width": 18446744073709551615}, "objects": [{"mesh": "x"}]})",
       "camera.width: must be in [1, 16384], got 18446744073709551615"},
      {R"({"camera": {"width": 9223372036854775808}, "objects": [{"mesh": "x"}]})",
       "got 9223372036854775808"},
      {R"({"objects": [{"mesh": "x", "instances": {"random": {"count": 18446744073709551615}}}]})",
       "got 18446744073709551615"},
      {R"({"objects": [{"mesh": "x"}], "lights": [{"direction": [1, 2, 3)",
       "not valid JSON in lights[0].direction"},
  };
  for (const auto& [json, expected] : cases) {
    const std::string error = error_of(json);
    EXPECT_TRUE(contains(error, "/scenes/test.json: ")) << error;
    EXPECT_TRUE(contains(error, expected)) << json << "\n  gave: " << error;
  }
}

TEST(Scene, NestingTwentyThousandDeepIsRefused) {
  const std::string deep = std::string(20000, '[') + std::string(20000, ']');
  EXPECT_TRUE(contains(error_of(R"({"objects": [{"mesh": "x"}], "extra": )" + deep + "}"),
                       "JSON nested deeper than 256 levels"));
}

// 2^20 instances is the whole scene's budget, not each object's: 33 objects of 2^20 are
// refused at the second, before its instances are made.
TEST(Scene, InstancesHaveOneBudgetForTheWholeScene) {
  std::string objects;
  for (int i = 0; i < 33; ++i)
    objects +=
        std::string(i ? ", " : "") + R"({"mesh": "x", "instances": {"grid": {"count": [1024, 1024, 1]}}})";
  const std::string error = error_of(R"({"objects": [)" + objects + "]}");
  EXPECT_TRUE(
      contains(error, "objects[1].instances.grid.count: the scene's objects would have 2097152 instances"))
      << error;
  const std::string random =
      error_of(R"({"objects": [{"mesh": "x", "instances": {"random": {"count": 1048576}}}, {"mesh": "y"}]})");
  EXPECT_TRUE(contains(random, "objects[1]: the scene's objects would have more than 1048576")) << random;
}

// Both outputs or neither: a heat map that cannot be written (its folder is missing, or a
// directory stands under its name) leaves no image under -o, and no temporary of either.
TEST(RenderCli, FailingHeatMapLeavesNoImageBehind) {
  const std::string dir = temp_dir("render-heat-fails");
  write_file(dir + "/scene.json", R"({"camera": {"width": 24, "height": 16},)"
                                  R"( "objects": [{"mesh": "builtin:sphere", "bake": {"res": 16}}]})");
  std::filesystem::create_directories(dir + "/out");
  std::filesystem::create_directories(dir + "/out/taken.png");
  const std::string cache = "TRIVIEW_CACHE_DIR=off";
  for (const std::string& heat :
       {dir + "/out/missing/heat.png", dir + "/out/taken.png", dir + "/out/heat.xyz"}) {
    const Process p =
        run_triview("render " + dir + "/scene.json -o " + dir + "/out/image.png --heat-map " + heat, cache);
    EXPECT_NE(p.exit_code, 0) << heat << ": " << p.output;
    EXPECT_TRUE(contains(p.output, heat.substr(0, heat.find("/heat.png")))) << p.output;
    std::set<std::string> left;
    for (const auto& entry : std::filesystem::directory_iterator(dir + "/out"))
      left.insert(entry.path().filename().string());
    EXPECT_EQ(left, std::set<std::string>{"taken.png"}) << heat << ": " << p.output;
  }
  // And with a heat map that can be written, both files.
  const Process ok = run_triview(
      "render " + dir + "/scene.json -o " + dir + "/out/image.png --heat-map " + dir + "/out/heat.png",
      cache);
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/image.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/heat.png"));
}

TEST(RenderCli, WritesPngAndExrWithTheRequestedOutputs) {
  const std::string dir = temp_dir("render-cli");
  write_file(dir + "/scene.json", R"({
    "camera": {"position": [2, 1.5, 2.5], "target": [0, 0, 0], "width": 48, "height": 32},
    "effects": {"outputs": ["color", "depth", "normal", "iterations", "instance_id"]},
    "objects": [{"mesh": "builtin:interlocked_tori", "bake": {"res": 48}}]
  })");
  const std::string cache = "TRIVIEW_CACHE_DIR=" + dir + "/cache";
  Process p = run_triview("render " + dir + "/scene.json -o " + dir +
                              "/out.png --stats --repeat 2 --heat-map " + dir + "/heat.png",
                          cache);
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const char* line : {"variant", "-DOUT_NORMAL=1", "passes", "traced", "iterations  average"})
    EXPECT_TRUE(contains(p.output, line)) << line << " in " << p.output;
  // The effects table: objects have a texture and iterations; no crowd, so no tint.
  EXPECT_TRUE(effect_row(p.output, "texture").starts_with("on   TEXTURE=1")) << p.output;
  EXPECT_TRUE(effect_row(p.output, "output iterations").starts_with("on   OUT_ITERATIONS=1")) << p.output;
  EXPECT_TRUE(effect_row(p.output, "output normal").starts_with("on   OUT_NORMAL=1")) << p.output;
  EXPECT_EQ(effect_row(p.output, "tint"), "") << p.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/heat.png"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir + "/cache"), {}), 1)
      << "the bake is cached";
  p = run_triview("render " + dir + "/scene.json -o " + dir + "/out.exr --width 20 --height 10", cache);
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "(20x10)")) << p.output;
  const Process info = run_command("oiiotool --info -v " + dir + "/out.exr");
  for (const char* channel : {"Z", "gl_depth", "N.X", "iterations", "instance_id"})
    EXPECT_TRUE(contains(info.output, channel)) << channel << " in " << info.output;
}

TEST(RenderCli, SameBytesWithOneAndTwoThreads) {
  const std::string dir = temp_dir("render-threads");
  write_file(dir + "/scene.json", R"({
    "camera": {"position": [2, 1.5, 2.5], "target": [0, 0, 0], "width": 64, "height": 64},
    "effects": {"outputs": ["color", "depth", "normal", "iterations", "instance_id"]},
    "objects": [{"mesh": "builtin:tree", "bake": {"res": 48}, "instances": {"grid": {"count": [2, 1, 2]}}}]
  })");
  for (int threads = 1; threads <= 2; ++threads) {
    const Process p =
        run_triview("render " + dir + "/scene.json -o " + dir + "/t" + std::to_string(threads) + ".exr",
                    "TRIVIEW_CACHE_DIR=off POCL_MAX_PTHREAD_COUNT=" + std::to_string(threads));
    ASSERT_EQ(p.exit_code, 0) << p.output;
  }
  EXPECT_EQ(read_file(dir + "/t1.exr"), read_file(dir + "/t2.exr"));
}

TEST(RenderCli, BadScenesExitTwoAndWriteNothing) {
  const std::string dir = temp_dir("render-bad");
  write_file(dir + "/bad.json", R"({"objects": [{"mesh": "builtin:torus"}], "render": {"mode": "warp"}})");
  write_file(dir + "/missing_mesh.json", R"({"objects": [{"mesh": "nowhere.obj"}]})");
  write_file(dir + "/missing_impostor.json", R"({"objects": [{"impostor": "nowhere.exr"}]})");
  // 16384 x 16384 with every output: 14 GiB on the device and as much on the host.
  write_file(dir + "/huge.json", R"({"camera": {"width": 16384, "height": 16384},
    "effects": {"outputs": ["color", "depth", "normal", "iterations", "instance_id"]},
    "objects": [{"mesh": "builtin:sphere", "bake": {"res": 16}}]})");
  for (const std::string scene :
       {"bad.json", "missing_mesh.json", "missing_impostor.json", "absent.json", "huge.json"}) {
    const Process p =
        run_triview("render " + dir + "/" + scene + " -o " + dir + "/out.png", "TRIVIEW_CACHE_DIR=off");
    EXPECT_EQ(p.exit_code, 2) << scene << ": " << p.output;
    EXPECT_EQ(std::count(p.output.begin(), p.output.end(), '\n'), 1) << scene << ": " << p.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.png")) << scene;
  }
}

}  // namespace
}  // namespace triview::test
