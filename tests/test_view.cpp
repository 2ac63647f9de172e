// `triview view` under a virtual X display (Xvfb): the window shows what `triview render`
// writes, on each path; without a display it exits 1 with a message.
#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "tests/test_support.hpp"

namespace triview::test {
namespace {

bool have_xvfb() { return run_command("command -v xvfb-run && command -v Xvfb").exit_code == 0; }

// Each test process searches for a free server number from its own start, so tests run in
// parallel do not race for the same one.
std::string xvfb(const std::string& arguments) {
  return "xvfb-run -a -n " + std::to_string(100 + ::getpid() % 3000) + " -s '-screen 0 640x480x24' " +
         std::string(TRIVIEW_EXE) + " " + arguments;
}

std::string bunny_like_scene(const std::string& dir) {
  const std::string path = dir + "/scene.json";
  write_file(path, R"({"camera": {"position": [2.2, 1.4, 2.6], "width": 120, "height": 90},
    "render": {"background": [0.1, 0.1, 0.15, 1]},
    "objects": [{"mesh": "builtin:interlocked_tori", "bake": {"res": 48}}]})");
  return path;
}

std::vector<unsigned char> pixels(const std::string& file, OIIO::ImageSpec& spec) {
  OIIO::ImageBuf image(file);
  if (!image.read(0, 0, true, OIIO::TypeDesc::UINT8)) return {};
  spec = image.spec();
  std::vector<unsigned char> p(spec.image_bytes());
  image.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, p.data());
  return p;
}

// Largest difference of any 8-bit channel; -1 when the images differ in size or do not read.
int max_difference(const std::string& a, const std::string& b) {
  OIIO::ImageBuf image_a(a), image_b(b);
  if (!image_a.read(0, 0, true, OIIO::TypeDesc::UINT8) || !image_b.read(0, 0, true, OIIO::TypeDesc::UINT8))
    return -1;
  const OIIO::ImageSpec &sa = image_a.spec(), &sb = image_b.spec();
  if (sa.width != sb.width || sa.height != sb.height || sa.nchannels != sb.nchannels) return -1;
  std::vector<unsigned char> pa(sa.image_bytes()), pb(sb.image_bytes());
  image_a.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, pa.data());
  image_b.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, pb.data());
  int worst = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, std::abs(int(pa[i]) - int(pb[i])));
  return worst;
}

TEST(View, WindowShowsWhatRenderWritesOnEachPath) {
  if (!have_xvfb())
    GTEST_SKIP()
        << "xvfb-run/Xvfb are not installed (Debian: xvfb xauth): the window test needs a virtual display";
  const std::string dir = temp_dir("view");
  const std::string scene = bunny_like_scene(dir);
  const std::string env = "TRIVIEW_CACHE_DIR=" + dir + "/cache ";
  for (const char* path : {"compute", "raster"}) {
    const std::string shot = dir + "/shot_" + path + ".png", direct = dir + "/direct_" + path + ".png";
    Process p = run_command(
        env + xvfb("view " + scene + " --path " + path + " --frames 3 --no-hud --screenshot " + shot));
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_TRUE(contains(p.output, "wrote " + shot)) << p.output;
    p = run_triview("render " + scene + " -o " + direct + " --path " + path, env);
    ASSERT_EQ(p.exit_code, 0) << p.output;
    // sRGB encoded by the window's shader against the host's encoder: at most one step.
    EXPECT_LE(max_difference(shot, direct), 1) << path;
    EXPECT_GE(max_difference(shot, direct), 0) << path;
  }
  // Orbiting moves the camera: the last frame is another view.
  const std::string turned = dir + "/turned.png";
  const Process p = run_command(
      env + xvfb("view " + scene + " --path geometry --frames 2 --orbit 40 --no-hud --screenshot " + turned));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_GT(max_difference(turned, dir + "/direct_compute.png"), 40);
}

TEST(View, CrowdPlaysOnBothPaths) {
  if (!have_xvfb())
    GTEST_SKIP()
        << "xvfb-run/Xvfb are not installed (Debian: xvfb xauth): the window test needs a virtual display";
  const std::string dir = temp_dir("view-crowd");
  const std::string scene = dir + "/crowd.json";
  write_file(scene, R"({"camera": {"position": [0, 4, 12], "target": [0, 0.8, 0], "width": 120, "height": 90},
    "crowd": {"count": 200, "area": {"min": [-6, -6], "max": [6, 6]},
              "atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 16}}})");
  const std::string env = "TRIVIEW_CACHE_DIR=" + dir + "/cache ";
  for (const char* path : {"compute", "raster"}) {
    // Window frame n shows scene frame n: the third is frame 2.
    const std::string shot = dir + "/shot_" + path + ".png", direct = dir + "/direct_" + path + ".png",
                      first = dir + "/first_" + path + ".png";
    Process p = run_command(
        env + xvfb("view " + scene + " --path " + path + " --frames 3 --no-hud --screenshot " + shot));
    ASSERT_EQ(p.exit_code, 0) << p.output;
    p = run_triview("render " + scene + " --frame 2 -o " + direct + " --path " + path, env);
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_LE(max_difference(shot, direct), 1) << path;
    EXPECT_GE(max_difference(shot, direct), 0) << path;
    p = run_triview("render " + scene + " -o " + first + " --path " + path, env);
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_GT(max_difference(shot, first), 20) << path << ": the crowd should move between frames 0 and 2";
  }
  const Process geometry = run_command(env + xvfb("view " + scene + " --path geometry --frames 1"));
  EXPECT_EQ(geometry.exit_code, 2) << geometry.output;
  EXPECT_TRUE(contains(geometry.output, "a crowd has no geometry path")) << geometry.output;
}

TEST(View, HeadsUpLineShowsThePathAndTimeInTheCornerOnly) {
  if (!have_xvfb())
    GTEST_SKIP()
        << "xvfb-run/Xvfb are not installed (Debian: xvfb xauth): the window test needs a virtual display";
  const std::string dir = temp_dir("view-hud");
  const std::string scene = bunny_like_scene(dir);
  const std::string env = "TRIVIEW_CACHE_DIR=" + dir + "/cache ";
  Process p = run_command(env + xvfb("view " + scene + " --frames 2 --screenshot " + dir + "/hud.png"));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  p = run_triview("render " + scene + " -o " + dir + "/direct.png", env);
  ASSERT_EQ(p.exit_code, 0) << p.output;
  OIIO::ImageSpec sa, sb;
  const std::vector<unsigned char> hud = pixels(dir + "/hud.png", sa),
                                   direct = pixels(dir + "/direct.png", sb);
  ASSERT_EQ(hud.size(), direct.size());
  ASSERT_EQ(sa.nchannels, 4);
  // The line is 7 font pixels (plus a shadow) tall from row 4; below it, the frame as rendered.
  std::size_t white = 0;
  for (int y = 0; y < sa.height; ++y)
    for (int x = 0; x < sa.width; ++x) {
      const std::size_t i = 4 * (std::size_t(y) * sa.width + x);
      if (y < 13) {
        white += hud[i] == 255 && hud[i + 1] == 255 && hud[i + 2] == 255;
        continue;
      }
      for (int k = 0; k < 4; ++k)
        ASSERT_LE(std::abs(int(hud[i + k]) - int(direct[i + k])), 1) << x << ", " << y;
    }
  EXPECT_GT(white, 40u);
}

TEST(View, NoDisplayExitsWithOneAndAMessage) {
  const std::string dir = temp_dir("view-nodisplay");
  const std::string scene = bunny_like_scene(dir);
  const Process p = run_command("env -u DISPLAY -u WAYLAND_DISPLAY TRIVIEW_CACHE_DIR=" + dir + "/cache " +
                                std::string(TRIVIEW_EXE) + " view " + scene + " --frames 1");
  EXPECT_EQ(p.exit_code, 1) << p.output;
  EXPECT_TRUE(contains(p.output, "no display")) << p.output;
}

TEST(View, BadSceneIsReportedBeforeTheDisplay) {
  // Without a display, a crowd whose model is missing and a 3-view scene whose impostor is
  // missing are still reported as bad input: the scene is loaded before a window is opened.
  const std::string dir = temp_dir("view-badscene");
  write_file(dir + "/crowd.json", R"({"crowd": {"count": 4, "model": "missing.gltf"}})");
  write_file(dir + "/objects.json", R"({"objects": [{"impostor": "missing.exr"}]})");
  for (const char* scene : {"crowd.json", "objects.json"}) {
    const Process p = run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(TRIVIEW_EXE) + " view " +
                                  dir + "/" + scene + " --frames 1");
    EXPECT_EQ(p.exit_code, 2) << p.output;
    EXPECT_TRUE(contains(p.output, "missing.")) << p.output;
    EXPECT_FALSE(contains(p.output, "no display")) << p.output;
  }
}

TEST(View, GeometryWithoutMeshesIsAnInputError) {
  const std::string dir = temp_dir("view-nomesh");
  Process p = run_triview("bake builtin:torus --res 32 -o " + dir + "/torus.exr");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  write_file(dir + "/scene.json", R"({"objects": [{"impostor": "torus.exr"}]})");
  p = run_triview("view " + dir + "/scene.json --path geometry --frames 1");
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "--path geometry: ")) << p.output;
  EXPECT_TRUE(contains(p.output, "objects[0].mesh")) << p.output;
}

TEST(View, ScreenshotNeedsFrames) {
  const std::string dir = temp_dir("view-usage");
  const Process p = run_triview("view " + bunny_like_scene(dir) + " --screenshot " + dir + "/x.png");
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(contains(p.output, "--frames")) << p.output;
}

}  // namespace
}  // namespace triview::test
