// The crowd from the command line: the atlas bake, renders with --stats, batch rendering
// (determinism across thread counts and shards, resume, signals) and bad specs.
#include <gtest/gtest.h>

#include <filesystem>

#include "bake/billboard_atlas.hpp"
#include "host/cl/kernel_source.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

std::string write_crowd_scene(const std::string& dir, const std::string& crowd, int size = 96) {
  const std::string path = dir + "/crowd.json";
  write_file(path, R"({"camera": {"position": [0, 4, 20], "target": [0, 0.5, 0], "width": )" +
                       std::to_string(size) + R"(, "height": )" + std::to_string(size) + R"(, "far": 100},
    "crowd": {"count": 400, "area": {"min": [-10, -20], "max": [10, 5]}, "atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 16})" +
                       crowd + "}}");
  return path;
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(CrowdCli, BakeBillboardWritesAnAtlas) {
  const std::string dir = temp_dir("bake-billboard");
  const Process p = run_triview("bake --billboard builtin:walker -o " + dir +
                                "/walker.exr --slices 6 --stacks 3 --frames 5 --cell 12 --hemisphere");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "6x3 views x 5 frames")) << p.output;
  const BillboardAtlas atlas = read_billboard_atlas(dir + "/walker.exr");
  EXPECT_EQ(atlas.width(), 72);
  EXPECT_EQ(atlas.height(), 180);
  EXPECT_TRUE(atlas.parameters.hemisphere);
  // Every cell shows the figure.
  for (int cell = 0; cell < 6 * 3 * 5; ++cell) {
    const int x0 = (cell % 6) * 12, y0 = (cell / 6) * 12;
    int covered = 0;
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) covered += atlas.color[std::size_t(y0 + y) * 72 + x0 + x].a > 0.5f;
    EXPECT_GT(covered, 5) << "cell " << cell;
  }
  const Process info = run_triview("info " + dir + "/walker.exr");
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_TRUE(contains(info.output, "billboard atlas, format version 1")) << info.output;
  EXPECT_TRUE(contains(info.output, "6 slices x 3 stacks (upper hemisphere), 5 frames over 1 s"))
      << info.output;
  // A scene can use it.
  auto render_with_atlas = [&](const std::string& atlas) {
    const std::string scene = dir + "/s.json";
    write_file(scene,
               R"({"crowd": {"count": 50, "area": {"min": [-3, -3], "max": [3, 3]}, "atlas": {"file": ")" +
                   atlas + R"("}}, "camera": {"position": [0, 3, 12], "width": 64, "height": 64}})");
    const Process r = run_triview("render " + scene + " -o " + dir + "/s.png");
    EXPECT_EQ(r.exit_code, 0) << atlas << ": " << r.output;
  };
  render_with_atlas("walker.exr");
  // Bad flags exit 2, naming the flag.
  const Process bad = run_triview("bake --billboard builtin:walker -o " + dir + "/x.exr --slices 0");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(contains(bad.output, "--slices")) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));
  const Process jpeg = run_triview("bake --billboard builtin:walker -o " + dir + "/x.jpg");
  EXPECT_EQ(jpeg.exit_code, 2) << jpeg.output;
  EXPECT_TRUE(contains(jpeg.output, "x.jpg: the atlas file must end in .exr or .png")) << jpeg.output;
  // The PNG form bakes and renders too.
  const Process png = run_triview("bake --billboard builtin:walker -o " + dir + "/walker.png --frames 2");
  ASSERT_EQ(png.exit_code, 0) << png.output;
  render_with_atlas("walker.png");
}

TEST(CrowdCli, StatsShowPassesSkipsAndBytes) {
  const std::string dir = temp_dir("crowd-stats");
  const Process full =
      run_triview("render " + write_crowd_scene(dir, "") + " -o " + dir + "/a.png --stats --repeat 2");
  ASSERT_EQ(full.exit_code, 0) << full.output;
  for (const char* part : {"1 update", "2 LOD map", "3 detail", "4 expansion", "5 billboards", "6 geometry",
                           "tiles", "29.05 B per character", "tile bins"})
    EXPECT_TRUE(contains(full.output, part)) << part << "\n" << full.output;
  EXPECT_FALSE(contains(full.output, "(skipped)")) << full.output;
  EXPECT_TRUE(contains(full.output, "-DOUT_INSTANCE=0")) << "the crowd's statistics need no id buffer\n"
                                                         << full.output;
  const Process lean = run_triview(
      "render " +
      write_crowd_scene(dir,
                        R"(, "behavior": "stand", "animate": false, "color": false, "lod": {"tiers": 1})") +
      " -o " + dir + "/b.png --stats");
  ASSERT_EQ(lean.exit_code, 0) << lean.output;
  for (const char* part : {"update: static crowd", "LOD map and geometry: one tier", "tint: colour off",
                           "animation sampling: not animated", "1 update"})
    EXPECT_TRUE(contains(lean.output, part)) << part << "\n" << lean.output;
  EXPECT_TRUE(contains(lean.output, "-DTINT=0")) << lean.output;
}

TEST(CrowdCli, StatsEffectsTableFollowsTheScene) {
  // Two scenes that differ in the tint, the shading and the lod output: the table says so,
  // row by row, and gives the one effect with a pass of its own that pass's time.
  const std::string dir = temp_dir("crowd-effects");
  const Process plain = run_triview("render " + write_crowd_scene(dir, "") + " -o " + dir + "/a.png --stats");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_TRUE(contains(effect_row(plain.output, "shading"), "on   SHADING=1 (lambert)")) << plain.output;
  EXPECT_TRUE(effect_row(plain.output, "tint").starts_with("on   TINT=1")) << plain.output;
  EXPECT_TRUE(effect_row(plain.output, "scale").starts_with("off  CROWD_SCALE=0")) << plain.output;
  EXPECT_TRUE(effect_row(plain.output, "output depth").starts_with("off  OUT_DEPTH=0")) << plain.output;
  EXPECT_TRUE(effect_row(plain.output, "output lod").starts_with("off")) << plain.output;
  EXPECT_TRUE(effect_row(plain.output, "output lod").ends_with(" -")) << plain.output;
  EXPECT_EQ(effect_row(plain.output, "texture"), "") << "a crowd's albedo is always its own\n"
                                                     << plain.output;
  EXPECT_FALSE(contains(plain.output, "lod output")) << plain.output;

  const std::string other = dir + "/other";
  std::filesystem::create_directories(other);
  std::string scene = read_file(write_crowd_scene(other, R"(, "color": false, "scale": [0.75, 1.5])"));
  scene.insert(scene.find(R"("crowd")"), R"("effects": {"shading": "phong", "outputs": ["lod"]}, )");
  write_file(other + "/crowd.json", scene);
  const Process changed = run_triview("render " + other + "/crowd.json -o " + dir + "/b.exr --stats");
  ASSERT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_TRUE(contains(effect_row(changed.output, "shading"), "on   SHADING=2 (phong)")) << changed.output;
  EXPECT_TRUE(effect_row(changed.output, "tint").starts_with("off  TINT=0")) << changed.output;
  EXPECT_TRUE(effect_row(changed.output, "scale").starts_with("on   CROWD_SCALE=1 (crowd.scale [0.75, 1.5])"))
      << changed.output;
  EXPECT_TRUE(contains(changed.output, "-DCROWD_SCALE=1")) << changed.output;
  EXPECT_TRUE(effect_row(changed.output, "output instance_id").starts_with("on   OUT_INSTANCE=1"))
      << "lod output comes with ids\n"
      << changed.output;
  const std::string lod = effect_row(changed.output, "output lod");
  EXPECT_TRUE(lod.starts_with("on ")) << changed.output;
  EXPECT_TRUE(contains(lod, "lod output ")) << "its own pass's time\n" << changed.output;
  EXPECT_FALSE(lod.ends_with(" -")) << changed.output;
  EXPECT_TRUE(contains(changed.output, "  lod output ")) << "in the passes too\n" << changed.output;
}

// The embedded kernels written out as a kernel directory, `edit` applied to crowd_view.h.
std::string write_kernel_dir(const std::string& dir, const std::string& from = "",
                             const std::string& to = "") {
  std::filesystem::create_directories(dir);
  for (const EmbeddedKernel& kernel : embedded_kernels()) {
    std::string text = kernel.text;
    if (!from.empty() && std::string(kernel.name) == "crowd/crowd_view.h") {
      const std::size_t at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    const std::filesystem::path path = std::filesystem::path(dir) / kernel.name;
    std::filesystem::create_directories(path.parent_path());
    write_file(path.string(), text);
  }
  return dir;
}

TEST(CrowdCli, BenchKernelsTimesTwoKernelDirectoriesAndComparesTheirImages) {
  const std::string dir = temp_dir("crowd-bench-kernels"), scene = write_crowd_scene(dir, "");
  const std::string same = write_kernel_dir(dir + "/same");
  // Another tint: the same work, another colour in every frame.
  const std::string other = write_kernel_dir(dir + "/other", "0.55f + 0.45f", "0.5f + 0.45f");
  const Process p = run_triview("bench kernels " + scene + " " + same + " " + same + " --frames 3 --csv " +
                                dir + "/ab.csv");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const char* part :
       {"billboards", "tiles", "frame", "of 3 frames", "images: the same colour in every frame"})
    EXPECT_TRUE(contains(p.output, part)) << part << "\n" << p.output;
  EXPECT_TRUE(contains(read_file(dir + "/ab.csv"), "pass,a_median_ms,b_median_ms,b_over_a\n"));
  const Process q = run_triview("bench kernels " + scene + " " + same + " " + other + " --frames 2");
  ASSERT_EQ(q.exit_code, 0) << q.output;
  EXPECT_TRUE(contains(q.output, "images: the colour differs in 2 of 2 frames (first frame 1)")) << q.output;
  for (const std::string& bad :
       {scene + " " + same + " " + dir + "/none", dir + "/none.json " + same + " " + same}) {
    const Process r = run_triview("bench kernels " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "none")) << r.output;
  }
}

TEST(CrowdCli, BatchIsTheSameAtAnyThreadCountAndAnySharding) {
  const std::string dir = temp_dir("crowd-batch");
  const std::string scene = write_crowd_scene(dir, R"(, "behavior": "walk")");
  const Process one = run_triview("render " + scene + " --frames 0-5 -o " + dir + "/one/f_%03d.png",
                                  "POCL_MAX_PTHREAD_COUNT=1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_TRUE(contains(one.output, "6 frames rendered")) << one.output;
  for (int shard = 0; shard < 3; ++shard) {
    const Process p = run_triview("render " + scene + " --frames 0-5 --shard " + std::to_string(shard) +
                                      "/3 -o " + dir + "/sharded/f_%03d.png",
                                  "POCL_MAX_PTHREAD_COUNT=2");
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_TRUE(contains(p.output, "2 frames rendered")) << p.output;
  }
  const std::vector<std::string> names = files_in(dir + "/one");
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names, files_in(dir + "/sharded"));
  for (const std::string& name : names)
    EXPECT_EQ(read_file(dir + "/one/" + name), read_file(dir + "/sharded/" + name)) << name;
  EXPECT_NE(read_file(dir + "/one/f_000.png"), read_file(dir + "/one/f_005.png")) << "walkers should move";
  // A single frame render of frame 4 is batch frame 4.
  const Process single = run_triview("render " + scene + " --frame 4 -o " + dir + "/single.png");
  ASSERT_EQ(single.exit_code, 0) << single.output;
  EXPECT_EQ(read_file(dir + "/single.png"), read_file(dir + "/one/f_004.png"));
  // Resume: complete frames are skipped, a missing one is rendered again, identically.
  const std::string before = read_file(dir + "/one/f_002.png");
  std::filesystem::remove(dir + "/one/f_002.png");
  const Process resume = run_triview("render " + scene + " --frames 0-5 -o " + dir + "/one/f_%03d.png");
  ASSERT_EQ(resume.exit_code, 0) << resume.output;
  EXPECT_TRUE(contains(resume.output, "1 frames rendered, 5 already there")) << resume.output;
  EXPECT_EQ(read_file(dir + "/one/f_002.png"), before);
}

TEST(CrowdCli, SignalsLeaveOnlyCompleteFrames) {
  const std::string dir = temp_dir("crowd-signal");
  const std::string scene = write_crowd_scene(dir, "", 64);
  for (const char* signal : {"INT", "TERM"}) {
    const std::string out = dir + "/" + signal;
    const Process p = run_command(std::string("cd ") + dir + " && (" + TRIVIEW_EXE + " render " + scene +
                                  " --frames 0-100000 -o " + out + "/f_%06d.png > /dev/null 2>&1 & pid=$!; " +
                                  "while [ ! -e " + out + "/f_000003.png ]; do sleep 0.05; done; kill -" +
                                  signal + " $pid; wait $pid; echo exit=$?)");
    const int expected = std::string(signal) == "INT" ? 130 : 143;
    EXPECT_TRUE(contains(p.output, "exit=" + std::to_string(expected))) << signal << ": " << p.output;
    const std::vector<std::string> names = files_in(out);
    ASSERT_GE(names.size(), 4u);
    ASSERT_LT(names.size(), 100000u);
    for (std::size_t k = 0; k < names.size(); ++k) {
      char expected_name[32];
      std::snprintf(expected_name, sizeof expected_name, "f_%06zu.png", k);
      ASSERT_EQ(names[k], expected_name) << "only complete frames, in order, no temporaries";
      const std::string bytes = read_file(out + "/" + names[k]);
      ASSERT_GT(bytes.size(), 8u);
      EXPECT_EQ(bytes.substr(1, 3), "PNG");
      EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND") << names[k] << " is cut short";
    }
  }
}

TEST(CrowdCli, BadBatchSpecsExitTwo) {
  const std::string dir = temp_dir("crowd-bad");
  const std::string scene = write_crowd_scene(dir, "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--frames 5-2 -o " + dir + "/f_%04d.png", "--frames: '5-2'"},
      {"--frames x -o " + dir + "/f_%04d.png", "--frames: 'x' is not a valid spec"},
      {"--frames 0-3 --shard 3/3 -o " + dir + "/f_%04d.png", "--shard: '3/3'"},
      {"--frames 0-3 --shard 1 -o " + dir + "/f_%04d.png", "--shard: '1' is not a valid spec"},
      {"--frames 0-3 -o " + dir + "/frame.png", "needs exactly one %d"},
      {"--shard 0/2 -o " + dir + "/f.png", "--shard: needs --frames"},
      {"--frames '' -o " + dir + "/f_%04d.png", "--frames"},
      {"-o " + dir + "/f.png --heat-map " + dir + "/heat.png", "--heat-map: " + scene + " is a crowd scene"},
  };
  for (const auto& [args, message] : cases) {
    const Process p = run_triview("render " + scene + " " + args);
    EXPECT_EQ(p.exit_code, 2) << args << "\n" << p.output;
    EXPECT_TRUE(contains(p.output, message)) << args << "\n" << p.output;
  }
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"crowd.json"});
  write_file(dir + "/scale.json", R"({"crowd": {"scale": [1.5, 0.5]}})");
  const Process scale = run_triview("render " + dir + "/scale.json -o " + dir + "/s.png");
  EXPECT_EQ(scale.exit_code, 2) << scale.output;
  EXPECT_TRUE(contains(scale.output, "scale.json: crowd.scale: must be [min, max]")) << scale.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/s.png"));
  write_file(dir + "/walk.json", R"({"crowd": {"behavior": "walk", "model": "builtin:torus"}})");
  const Process walk = run_triview("render " + dir + "/walk.json -o " + dir + "/w.png");
  EXPECT_EQ(walk.exit_code, 2) << walk.output;
  EXPECT_TRUE(contains(walk.output, "crowd.model: builtin:torus has no animation")) << walk.output;
}

}  // namespace
}  // namespace triview::test
