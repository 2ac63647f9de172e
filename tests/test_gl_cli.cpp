// The GL commands from the command line: render --present (the same bytes as the direct
// write), render --path raster, compare (metrics and images), their bad input and a machine
// without GL.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_support.hpp"

namespace triview::test {
namespace {

std::string tori_scene(const std::string& dir, const std::string& extra_object = "") {
  const std::string path = dir + "/scene.json";
  write_file(path, R"({"camera": {"position": [2.2, 1.4, 2.6], "width": 97, "height": 64},
    "effects": {"outputs": ["color", "depth", "normal", "iterations", "instance_id"]},
    "objects": [{"name": "tori", "mesh": "builtin:interlocked_tori", "bake": {"res": 48}})" +
                       extra_object + R"(]})");
  return path;
}

// Each test bakes into its own cache, so runs never share state.
std::string cache(const std::string& dir) { return "TRIVIEW_CACHE_DIR=" + dir + "/cache"; }

TEST(GlCli, PresentWritesTheSameBytesAsTheDirectWrite) {
  const std::string dir = temp_dir("gl-present");
  const std::string scene = tori_scene(dir);
  for (const char* extension : {".exr", ".png"}) {
    const std::string direct = dir + "/direct" + extension, shown = dir + "/shown" + extension;
    Process p = run_triview("render " + scene + " -o " + direct, cache(dir));
    ASSERT_EQ(p.exit_code, 0) << p.output;
    p = run_triview("render " + scene + " -o " + shown + " --present", cache(dir));
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_TRUE(contains(p.output, "through the GL display layer")) << p.output;
    EXPECT_EQ(read_file(direct), read_file(shown)) << extension;
    EXPECT_GT(read_file(direct).size(), 100u);
  }
}

TEST(GlCli, RasterPathOnEglAndOsmesaGivesTheSameImage) {
  const std::string dir = temp_dir("gl-raster");
  const std::string scene = tori_scene(dir);
  const Process egl =
      run_triview("--gl egl render " + scene + " -o " + dir + "/egl.exr --path raster --stats", cache(dir));
  ASSERT_EQ(egl.exit_code, 0) << egl.output;
  EXPECT_TRUE(contains(egl.output, "gl          EGL")) << egl.output;
  EXPECT_TRUE(contains(egl.output, "draw ")) << egl.output;
  const Process osmesa = run_triview("render " + scene + " -o " + dir + "/osmesa.exr --path raster --stats",
                                     cache(dir) + " TRIVIEW_GL=osmesa");
  ASSERT_EQ(osmesa.exit_code, 0) << osmesa.output;
  EXPECT_TRUE(contains(osmesa.output, "gl          OSMesa")) << osmesa.output;
  EXPECT_GT(read_file(dir + "/egl.exr").size(), 1000u);
  // The same rasterizer behind both gives the same bytes; a GPU behind EGL would not.
  if (contains(egl.output, "llvmpipe") && contains(osmesa.output, "llvmpipe")) {
    EXPECT_EQ(read_file(dir + "/egl.exr"), read_file(dir + "/osmesa.exr"));
  }
}

TEST(GlCli, RasterPathGivesTheSameBytesAtAnyThreadCount) {
  const std::string dir = temp_dir("gl-threads");
  const std::string scene = tori_scene(dir);
  for (const char* threads : {"1", "2"}) {
    const Process p =
        run_triview("render " + scene + " -o " + dir + "/t" + threads + ".exr --path raster",
                    cache(dir) + " LP_NUM_THREADS=" + threads + " POCL_MAX_PTHREAD_COUNT=" + threads);
    ASSERT_EQ(p.exit_code, 0) << p.output;
  }
  EXPECT_GT(read_file(dir + "/t1.exr").size(), 1000u);
  EXPECT_EQ(read_file(dir + "/t1.exr"), read_file(dir + "/t2.exr"));
}

TEST(GlCli, NoGlExitsWithOneNamingWhatIsMissing) {
  const std::string dir = temp_dir("gl-none");
  const std::string scene = tori_scene(dir);
  // glvnd with no EGL vendor library: what a machine without Mesa's EGL looks like.
  const Process p = run_triview("--gl egl render " + scene + " -o " + dir + "/out.png --path raster",
                                cache(dir) + " __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  EXPECT_EQ(p.exit_code, 1) << p.output;
  EXPECT_TRUE(contains(p.output, "no OpenGL 4.5 core context: EGL")) << p.output;
  EXPECT_TRUE(contains(p.output, "libegl-mesa0")) << p.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));
}

TEST(GlCli, NeitherBackendNamesBoth) {
  const std::string dir = temp_dir("gl-neither");
  const std::string scene = tori_scene(dir);
  const Process p = run_triview("compare " + scene + " -o " + dir + "/out",
                                cache(dir) + " __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json" +
                                    " TRIVIEW_OSMESA_LIBRARY=/nonexistent/libOSMesa.so.8");
  EXPECT_EQ(p.exit_code, 1) << p.output;
  EXPECT_TRUE(contains(p.output, "no OpenGL 4.5 core context: EGL: ")) << p.output;
  EXPECT_TRUE(contains(p.output, "; OSMesa: /nonexistent/libOSMesa.so.8 not found")) << p.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST(GlCli, BadGlBackendAndPathExitWithTwo) {
  const std::string dir = temp_dir("gl-bad");
  const std::string scene = tori_scene(dir);
  Process p =
      run_triview("--gl vulkan render " + scene + " -o " + dir + "/out.png --path raster", cache(dir));
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "--gl")) << p.output;
  p = run_triview("render " + scene + " -o " + dir + "/out.png --path sideways", cache(dir));
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "--path")) << p.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));
}

TEST(GlCli, ComparePrintsEveryPairAndWritesTheImages) {
  const std::string dir = temp_dir("gl-compare");
  const std::string scene = tori_scene(dir);
  const Process p = run_triview("compare " + scene + " -o " + dir + "/out --repeat 2", cache(dir));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const char* line :
       {"compute 3-view", "raster 3-view", "geometry  ", "compute vs raster 3-view", "compute vs geometry",
        "raster vs geometry", "silhouette", "IoU", "depth RMSE", "colour PSNR"})
    EXPECT_TRUE(contains(p.output, line)) << line << "\n" << p.output;
  for (const char* image : {"compute", "raster", "geometry", "side_by_side", "diff_compute_raster",
                            "diff_compute_geometry", "diff_raster_geometry"})
    EXPECT_GT(std::filesystem::file_size(dir + "/out/" + image + ".png"), 100u) << image;
  // Nothing but the seven pictures.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir + "/out"), {}), 7);
}

TEST(GlCli, CompareWithoutAMeshNamesTheObject) {
  const std::string dir = temp_dir("gl-compare-nomesh");
  Process p = run_triview("bake builtin:torus --res 32 -o " + dir + "/torus.exr");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const std::string scene = tori_scene(dir, R"(, {"name": "only_impostor", "impostor": "torus.exr"})");
  p = run_triview("compare " + scene + " -o " + dir + "/out", cache(dir));
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "objects[1].mesh")) << p.output;
  EXPECT_TRUE(contains(p.output, "only_impostor")) << p.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST(GlCli, RasterPathRefusesTrueImpostorsNamingTheField) {
  const std::string dir = temp_dir("gl-technique");
  write_file(dir + "/scene.json", R"({"objects": [{"mesh": "builtin:torus", "bake": {"res": 32}}],
    "render": {"technique": "true_impostor"}, "camera": {"width": 64, "height": 48}})");
  const Process p =
      run_triview("render " + dir + "/scene.json -o " + dir + "/out.png --path raster", cache(dir));
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "render.technique")) << p.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));
  // compare holds the True Impostors against the geometry, and says why the raster path is not
  // among them.
  const Process c = run_triview("compare " + dir + "/scene.json --repeat 1 -o " + dir + "/out", cache(dir));
  EXPECT_EQ(c.exit_code, 0) << c.output;
  EXPECT_TRUE(contains(c.output, "compute vs geometry")) << c.output;
  EXPECT_TRUE(contains(c.output, "raster pairs                skipped: ")) << c.output;
  EXPECT_TRUE(contains(c.output, "render.technique")) << c.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/raster.png"));
}

TEST(GlCli, BenchRasterPrintsRatiosAndWritesCsv) {
  const std::string dir = temp_dir("gl-bench");
  const Process p =
      run_triview("bench raster --mesh builtin:torus --count 1 4 --res 32 --size 48 --repeat 1 --csv " + dir +
                  "/raster.csv");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const char* row : {"raster_geometry", "compute_threeview", "raster_threeview", "vs geom", "1.00x"})
    EXPECT_TRUE(contains(p.output, row)) << row << " in " << p.output;
  const std::string csv = read_file(dir + "/raster.csv");
  EXPECT_EQ(
      csv.rfind("case,impl,median_ms,min_ms,max_ms,repeats,ratio_vs_geometry,silhouette_iou_vs_geometry", 0),
      0u)
      << csv;
  EXPECT_TRUE(contains(csv, "builtin:torus x4,raster_threeview")) << csv;
}

// The crowd bench on both paths: a row per path and count, the tier counts of the scene, fps
// ordered min <= median <= max, the laps it was asked for; a lap count of 0 is refused.
TEST(GlCli, BenchCrowdTimesBothPathsOverItsLaps) {
  const std::string dir = temp_dir("gl-bench-crowd");
  const Process p = run_triview(
      "bench crowd --counts 0,300 --frames 2 --laps 2 --width 64 --height 48 --csv " + dir + "/crowd.csv",
      cache(dir));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "each the fastest of 2 laps")) << p.output;
  std::istringstream csv(read_file(dir + "/crowd.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "count,path,width,height,frames,laps,min_fps,median_fps,max_fps,median_ms,impostors,geometry,"
            "bytes_per_character");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 13u) << line;
    rows.push_back(cells[0] + " " + cells[1]);
    EXPECT_EQ(cells[2] + "x" + cells[3] + " " + cells[4] + " " + cells[5], "64x48 2 2") << line;
    const double min_fps = std::stod(cells[6]), median_fps = std::stod(cells[7]),
                 max_fps = std::stod(cells[8]);
    EXPECT_TRUE(std::isfinite(max_fps)) << line;
    EXPECT_GT(min_fps, 0) << line;
    EXPECT_LE(min_fps, median_fps) << line;
    EXPECT_LE(median_fps, max_fps) << line;
    EXPECT_NEAR(std::stod(cells[9]), 1000 / median_fps, 0.01 * std::stod(cells[9]) + 0.002) << line;
    EXPECT_EQ(cells[10] == "0", cells[0] == "0") << line;  // impostors: none in an empty crowd only
  }
  EXPECT_EQ(rows, (std::vector<std::string>{"0 compute", "0 raster", "300 compute", "300 raster"}));
  const Process bad = run_triview("bench crowd --laps 0 --counts 0", cache(dir));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(contains(bad.output, "--laps")) << bad.output;
}

}  // namespace
}  // namespace triview::test
