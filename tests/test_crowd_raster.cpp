// The crowd on the raster path against the compute path: the same pass buffers drawn by GL
// (instanced billboards, instanced posed meshes) and by the OpenCL rasterizer agree in
// silhouette, depth, ids and colour, on both tiers, over animation frames and with the
// shared CesiumMan; the command line's crowd raster render and compare, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "display/raster/raster_crowd.hpp"
#include "host/core/frame_compare.hpp"
#include "host/render/compute_crowd.hpp"
#include "host/scene/scene.hpp"
#include "tests/gl_support.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"

namespace triview::test {
namespace {

const char* kSmallAtlas = R"("atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 16})";

Scene crowd_scene(const std::string& crowd, const std::string& camera = R"({"position": [0, 5, 24],
    "target": [0, 0.5, 0], "width": 160, "height": 120, "far": 120})") {
  return parse_scene(R"({"camera": )" + camera +
                         R"(, "effects": {"outputs": ["depth", "normal", "instance_id"]}, "crowd": {)" +
                         crowd + "}}",
                     "crowd.json");
}

struct Agreement {
  FrameComparison comparison;
  double same_id_fraction = 0;  // of the pixels either path covers
  CrowdCounts counts;
};

// Renders `frames` of the scene on both paths; the worst frame's figures.
Agreement agreement(const Scene& scene, std::vector<int> frames = {0}) {
  gl_context();
  const CrowdAssets assets = load_crowd_assets(*scene.crowd, "crowd.json");
  // One set of passes 1-4 for both paths, as every command shares them.
  auto passes = std::make_shared<CrowdPasses>(context(), scene, assets);
  ComputeCrowd compute(context(), scene, passes);
  RasterCrowd raster(passes, scene);
  Agreement worst;
  worst.same_id_fraction = 1;
  for (int frame : frames) {
    const Framebuffer a = compute.render(frame), b = raster.render(frame);
    expect_finite(a);
    expect_finite(b);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(b.instance_id.size(), a.instance_id.size());
    std::size_t either = 0, same = 0;
    for (std::size_t i = 0; i < a.instance_id.size(); ++i)
      if (a.instance_id[i] >= 0 || b.instance_id[i] >= 0) {
        ++either;
        same += a.instance_id[i] == b.instance_id[i];
      }
    const FrameComparison c = compare_frames(a, b);
    if (c.silhouette_mismatch_percent >= worst.comparison.silhouette_mismatch_percent) worst.comparison = c;
    if (either) worst.same_id_fraction = std::min(worst.same_id_fraction, double(same) / double(either));
    worst.counts = raster.last_counts();
    EXPECT_EQ(worst.counts.impostors, compute.select().impostors);
  }
  return worst;
}

void print_agreement(const char* what, const Agreement& g) {
  std::printf("%s: silhouette mismatch %.3f%%, same ids %.4f, colour PSNR %.1f dB\n", what,
              g.comparison.silhouette_mismatch_percent, g.same_id_fraction, g.comparison.color_psnr);
}

void expect_agreement(const Agreement& g, bool want_geometry) {
  EXPECT_GT(g.counts.impostors, 0u);
  if (want_geometry) {
    EXPECT_GT(g.counts.geometry, 0u);
  }
  EXPECT_GT(g.comparison.both, 500u) << "too few character pixels to compare";
  EXPECT_LE(g.comparison.silhouette_mismatch_percent, 1.0);
  EXPECT_GT(g.same_id_fraction, 0.97);
  EXPECT_LT(g.comparison.depth_rmse, 0.1);
  EXPECT_GT(g.comparison.color_psnr, 30.0);
}

TEST(CrowdRaster, WalkerBothTiersAgreeWithComputeOverAnimationFrames) {
  const Scene scene = crowd_scene(std::string(R"("count": 600, "area": {"min": [-12, -30], "max": [12, 12]},
      "lod": {"threshold": 0.85}, )") +
                                  kSmallAtlas);
  expect_agreement(agreement(scene, {0, 5, 13}), true);
}

TEST(CrowdRaster, ScaledCharactersAgreeWithComputeOnBothTiers) {
  // crowd.scale on both paths: the same size, view and tier for each character.
  const Scene scene = crowd_scene(std::string(R"("count": 600, "area": {"min": [-12, -30], "max": [12, 12]},
      "scale": [0.6, 1.5], "lod": {"threshold": 0.85}, )") +
                                  kSmallAtlas);
  const Agreement both = agreement(scene, {0, 5, 13});
  print_agreement("scaled, both tiers", both);
  expect_agreement(both, true);
  const Scene walkers = crowd_scene(std::string(R"("count": 500, "behavior": "walk", "scale": [0.5, 2],
      "area": {"min": [-12, -30], "max": [12, 12]}, "lod": {"tiers": 1}, )") +
                                    kSmallAtlas);
  const Agreement one = agreement(walkers, {0, 9});
  print_agreement("scaled walkers, one tier", one);
  expect_agreement(one, false);
}

TEST(CrowdRaster, ScaledNearGeometryOnlyAgrees) {
  const Scene scene = crowd_scene(std::string(R"("count": 40, "area": {"min": [-4, -6], "max": [4, 4]},
      "scale": [0.7, 1.4], "lod": {"threshold": 0.0, "magnification": 0}, )") +
                                      kSmallAtlas,
                                  R"({"position": [0, 3, 10], "target": [0, 0.8, 0], "width": 160,
      "height": 120, "far": 60})");
  const Agreement g = agreement(scene, {0, 3});
  print_agreement("scaled, near geometry only", g);
  EXPECT_GT(g.counts.geometry, 0u);
  EXPECT_GT(g.comparison.both, 500u);
  EXPECT_LE(g.comparison.silhouette_mismatch_percent, 1.0);
  EXPECT_GT(g.same_id_fraction, 0.97);
  EXPECT_GT(g.comparison.color_psnr, 30.0);
}

TEST(CrowdRaster, WalkersWalkingUntintedOneTier) {
  const Scene scene = crowd_scene(std::string(R"("count": 500, "behavior": "walk", "color": false,
      "area": {"min": [-12, -30], "max": [12, 12]}, "lod": {"tiers": 1}, )") +
                                  kSmallAtlas);
  const Agreement g = agreement(scene, {0, 9});
  EXPECT_EQ(g.counts.geometry, 0u);
  expect_agreement(g, false);
}

TEST(CrowdRaster, NearGeometryOnlyAgrees) {
  // Every visible character above the threshold 0: the whole picture is posed meshes.
  const Scene scene = crowd_scene(std::string(R"("count": 40, "area": {"min": [-4, -6], "max": [4, 4]},
      "lod": {"threshold": 0.0, "magnification": 0}, )") +
                                      kSmallAtlas,
                                  R"({"position": [0, 3, 10], "target": [0, 0.8, 0], "width": 160,
      "height": 120, "far": 60})");
  const Agreement g = agreement(scene, {0, 3});
  EXPECT_GT(g.counts.geometry, 0u);
  EXPECT_GT(g.comparison.both, 500u);
  EXPECT_LE(g.comparison.silhouette_mismatch_percent, 1.0);
  EXPECT_GT(g.same_id_fraction, 0.97);
  EXPECT_GT(g.comparison.color_psnr, 30.0);
}

TEST(CrowdRaster, NearGeometryCutByTheNearPlaneIsClippedAsGlClipsIt) {
  // A camera at chest height among standing characters drawn as geometry: the nearest ones
  // reach through the near plane and are drawn clipped to it on both paths.
  const Scene scene = crowd_scene(
      std::string(R"("count": 60, "behavior": "stand", "area": {"min": [-1.5, -6], "max": [1.5, 0.6]},
      "lod": {"threshold": 0.0, "magnification": 0}, )") +
          kSmallAtlas,
      R"({"position": [0, 1.1, 0.2], "target": [0, 1.0, -10], "width": 160,
      "height": 120, "near": 0.25, "far": 40})");
  const Agreement g = agreement(scene, {0});
  EXPECT_GT(g.counts.geometry, 10u);
  EXPECT_GT(g.comparison.both, 5000u) << "the near characters should fill much of the frame";
  // Dropping the cut triangles instead, as this path once did, leaves 26.5 dB here.
  EXPECT_LE(g.comparison.silhouette_mismatch_percent, 0.1);
  EXPECT_GT(g.same_id_fraction, 0.99);
  EXPECT_GT(g.comparison.color_psnr, 45.0);
}

// The characters whose billboards the near plane cuts: some corner of the quad (over every
// stack's rows) lies nearer than it, some farther.
std::vector<bool> cut_by_the_near_plane(ComputeCrowd& renderer) {
  const CrowdFrame f = renderer.frame_params();
  const BillboardAtlas& atlas = renderer.passes().assets().atlas;
  float bottom = INFINITY, top = -INFINITY;
  for (const glm::vec2 rows : atlas.stack_v) bottom = std::min(bottom, rows.x), top = std::max(top, rows.y);
  const glm::vec3 eye(f.position[0], f.position[1], f.position[2]),
      forward(f.forward[0], f.forward[1], f.forward[2]);
  std::vector<bool> cut;
  for (const CrowdCharacter& c : renderer.passes().characters()) {
    const glm::vec2 n = glm::normalize(glm::vec2(eye.x - c.x, eye.z - c.z));
    const glm::vec3 qx(n.y, 0, -n.x);
    float nearest = INFINITY, farthest = -INFINITY;
    for (float a : {-atlas.half_width, atlas.half_width})
      for (float h : {bottom, top}) {
        const float depth = glm::dot(glm::vec3(c.x, h, c.z) + a * qx - eye, forward);
        nearest = std::min(nearest, depth), farthest = std::max(farthest, depth);
      }
    cut.push_back(nearest < f.near_plane && farthest > f.near_plane + 0.1f);
  }
  return cut;
}

TEST(CrowdRaster, CameraAmongTheCrowdClipsBillboardsAtTheNearPlane) {
  // Characters beside the camera reach through the near plane: GL clips their quads, and the
  // compute path draws the same part of them (it once dropped such quads, on both paths).
  const Scene scene = crowd_scene(std::string(R"("count": 800, "area": {"min": [-10, -10], "max": [10, 10]},
      "lod": {"tiers": 1}, )") + kSmallAtlas,
                                  R"({"position": [0, 1.2, 0], "target": [0, 1.0, -10], "width": 160,
      "height": 120, "near": 0.3, "far": 60})");
  expect_agreement(agreement(scene), false);
  gl_context();
  const CrowdAssets assets = load_crowd_assets(*scene.crowd, "crowd.json");
  auto passes = std::make_shared<CrowdPasses>(context(), scene, assets);
  ComputeCrowd compute(context(), scene, passes);
  RasterCrowd raster(passes, scene);
  const Framebuffer a = compute.render(0), b = raster.render(0);
  const std::vector<bool> cut = cut_by_the_near_plane(compute);
  std::size_t cut_pixels = 0, cut_same = 0;
  for (std::size_t i = 0; i < a.instance_id.size(); ++i) {
    const std::int32_t id = a.instance_id[i];
    if (id >= 0 && cut[std::size_t(id)]) ++cut_pixels, cut_same += b.instance_id[i] == id;
  }
  std::printf("pixels of billboards cut by the near plane: %zu, %zu of them the same on GL\n", cut_pixels,
              cut_same);
  EXPECT_GT(cut_pixels, 300u);
  EXPECT_GT(double(cut_same), 0.97 * double(cut_pixels));
}

TEST(CrowdRaster, EmptyCrowdIsTheSameGround) {
  const Scene scene = crowd_scene(R"("count": 0)");
  gl_context();
  const CrowdAssets assets = load_crowd_assets(*scene.crowd, "crowd.json");
  auto passes = std::make_shared<CrowdPasses>(context(), scene, assets);
  ComputeCrowd compute(context(), scene, passes);
  RasterCrowd raster(passes, scene);
  const Framebuffer a = compute.render(0), b = raster.render(0);
  expect_finite(b);
  const FrameComparison c = compare_frames(a, b);
  EXPECT_EQ(c.covered_a, 0u);
  EXPECT_EQ(c.covered_b, 0u);
  // The ground and the sky, pixel for pixel to rounding.
  double worst = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::abs(a.color[i][k] - b.color[i][k])));
  EXPECT_LT(worst, 1e-3);
}

TEST(CrowdRaster, CesiumManAgreesWithCompute) {
  const std::string model = std::string(TRIVIEW_SHARED_MODELS) + "/CesiumMan.gltf";
  if (!std::filesystem::exists(model))
    GTEST_SKIP() << model << " is absent: the shared test models are not beside this checkout";
  const Scene scene = crowd_scene(
      R"("count": 300, "model": ")" + model +
      R"(", "area": {"min": [-10, -24], "max": [10, 10]}, "lod": {"threshold": 0.85}, )" + kSmallAtlas);
  expect_agreement(agreement(scene, {0, 7}), true);
}

// ---- the command line ---------------------------------------------------------------------

std::string write_scene(const std::string& dir, const std::string& crowd) {
  const std::string path = dir + "/crowd.json";
  write_file(
      path,
      R"({"camera": {"position": [0, 4, 20], "target": [0, 0.5, 0], "width": 96, "height": 72, "far": 100},
    "crowd": {"count": 300, "area": {"min": [-10, -20], "max": [10, 5]}, "atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 16})" +
          crowd + "}}");
  return path;
}

TEST(CrowdRasterCli, RenderStatsAndBatch) {
  const std::string dir = temp_dir("crowd-raster-cli");
  const std::string scene = write_scene(dir, "");
  const Process p = run_triview("render " + scene + " --path raster --stats --repeat 2 -o " + dir + "/r.png");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "on the raster path")) << p.output;
  EXPECT_TRUE(contains(p.output, "5-6 GL draw")) << p.output;
  EXPECT_TRUE(effect_row(p.output, "tint").starts_with("on   TINT=1")) << p.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/r.png"));
  const Process batch =
      run_triview("render " + scene + " --path raster --frames 0-2 -o " + dir + "/f_%04d.png");
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  for (const char* f : {"/f_0000.png", "/f_0001.png", "/f_0002.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + f));
  // The same frames again: the raster path is deterministic too.
  const Process again =
      run_triview("render " + scene + " --path raster --frames 1-1 --overwrite -o " + dir + "/g_%04d.png");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read_file(dir + "/g_0001.png"), read_file(dir + "/f_0001.png"));
  // And at one thread, for OpenCL and for llvmpipe alike.
  const Process one = run_triview("render " + scene + " --path raster --frames 1-1 -o " + dir + "/h_%04d.png",
                                  "POCL_MAX_PTHREAD_COUNT=1 LP_NUM_THREADS=1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(read_file(dir + "/h_0001.png"), read_file(dir + "/f_0001.png"));
  // Two shards of the range: together the same files as the one run, byte for byte.
  for (int shard = 0; shard < 2; ++shard) {
    const Process part = run_triview("render " + scene + " --path raster --frames 0-2 --shard " +
                                     std::to_string(shard) + "/2 -o " + dir + "/s_%04d.png");
    ASSERT_EQ(part.exit_code, 0) << part.output;
  }
  for (const char* f : {"_0000.png", "_0001.png", "_0002.png"})
    EXPECT_EQ(read_file(dir + "/s" + f), read_file(dir + "/f" + f)) << f;
  EXPECT_NE(read_file(dir + "/f_0000.png"), read_file(dir + "/f_0002.png")) << "the crowd should move";
}

TEST(CrowdRasterCli, CompareReportsTheCrowdPair) {
  const std::string dir = temp_dir("crowd-compare-cli");
  const std::string scene = write_scene(dir, "");
  const Process p = run_triview("compare " + scene + " --repeat 1 -o " + dir + "/out");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "compute vs raster crowd")) << p.output;
  // The ground truth of a crowd: every character drawn as posed geometry.
  EXPECT_TRUE(contains(p.output, "compute vs posed geometry")) << p.output;
  EXPECT_TRUE(contains(p.output, "raster vs posed geometry")) << p.output;
  EXPECT_FALSE(contains(p.output, "skipped")) << p.output;
  for (const char* f : {"/out/compute.png", "/out/raster.png", "/out/geometry.png",
                        "/out/diff_compute_raster.png", "/out/diff_raster_geometry.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + f)) << f;
}

TEST(CrowdRasterCli, BadInputExitsTwoAndWritesNothing) {
  const std::string dir = temp_dir("crowd-raster-bad");
  const std::string scene = write_scene(dir, "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render " + scene + " --path raster --frames x -o " + dir + "/f_%04d.png", "--frames: 'x'"},
      {"render " + scene + " --path raster --shard 0/2 -o " + dir + "/f.png", "--shard: needs --frames"},
  };
  for (const auto& [args, message] : cases) {
    const Process p = run_triview(args);
    EXPECT_EQ(p.exit_code, 2) << args << "\n" << p.output;
    EXPECT_TRUE(contains(p.output, message)) << args << "\n" << p.output;
  }
  write_file(dir + "/walk.json", R"({"crowd": {"behavior": "walk", "model": "builtin:torus"}})");
  for (const std::string& command : {"render " + dir + "/walk.json --path raster -o " + dir + "/w.png",
                                     "compare " + dir + "/walk.json -o " + dir + "/cmp"}) {
    const Process p = run_triview(command);
    EXPECT_EQ(p.exit_code, 2) << command << "\n" << p.output;
    EXPECT_TRUE(contains(p.output, "crowd.model: builtin:torus has no animation")) << p.output;
  }
  write_file(dir + "/huge.json", R"({"crowd": {"count": 2000000000}})");
  const Process huge = run_triview("render " + dir + "/huge.json --path raster -o " + dir + "/h.png");
  EXPECT_EQ(huge.exit_code, 2) << huge.output;
  EXPECT_TRUE(contains(huge.output, "crowd.count")) << huge.output;
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"crowd.json", "huge.json", "walk.json"}));
}

}  // namespace
}  // namespace triview::test
