// Ambient occlusion baked with the 3-view attributes (effects.occlusion): the hierarchy's rays
// against a double-precision test of every triangle, the baked share against geometry whose
// answer is known (a convex sphere, a floor beside a wall), and the effect on both paths.
#include <gtest/gtest.h>

#include <random>

#include "bake/bake.hpp"
#include "bake/impostor_file.hpp"
#include "bake/mesh/mesh_bvh.hpp"
#include "bake/mesh/procedural.hpp"
#include "display/renderers.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/scene/scene.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"

namespace triview::test {
namespace {

// Whether segment p q crosses triangle a b c, by the signs of tetrahedra in double: p and q on
// opposite sides of the plane, and the line through them inside the three edges.
bool segment_crosses(glm::dvec3 p, glm::dvec3 q, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  auto volume = [](glm::dvec3 o, glm::dvec3 x, glm::dvec3 y, glm::dvec3 z) {
    return glm::dot(glm::cross(x - o, y - o), z - o);
  };
  const double vp = volume(a, b, c, p), vq = volume(a, b, c, q);
  if (vp * vq > 0 || (vp == 0 && vq == 0)) return false;
  const double e0 = volume(p, q, a, b), e1 = volume(p, q, b, c), e2 = volume(p, q, c, a);
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

TEST(MeshBvh, AgreesWithEveryTriangleOnRandomSegments) {
  for (const char* name : {"interlocked_tori", "tree"}) {
    const Mesh mesh = procedural_mesh(name);
    const MeshBvh bvh(mesh);
    const Bounds box = bounds_of(mesh);
    std::mt19937 random(3);
    std::uniform_real_distribution<float> unit(0, 1);
    int disagree = 0, hits = 0;
    constexpr int kSegments = 3000;
    for (int s = 0; s < kSegments; ++s) {
      glm::vec3 origin, dir;
      for (int k = 0; k < 3; ++k)
        origin[k] = glm::mix(box.min[k], box.max[k], unit(random)), dir[k] = 2 * unit(random) - 1;
      const float length = 0.3f * glm::length(box.extent()) * unit(random);
      bool reference = false;
      for (const glm::uvec3& t : mesh.triangles)
        reference =
            reference || segment_crosses(origin, glm::dvec3(origin) + double(length) * glm::dvec3(dir),
                                         mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]);
      hits += reference;
      disagree += bvh.occluded(origin, dir, length) != reference;
    }
    EXPECT_GT(hits, kSegments / 20) << name;
    EXPECT_LT(hits, kSegments * 9 / 10) << name;
    // Only a segment grazing an edge to within float rounding may go either way.
    EXPECT_LE(disagree, 2) << name;
  }
}

Impostor bake_with_occlusion(const Mesh& mesh, int resolution) {
  BakeParameters parameters;
  parameters.resolution = resolution;
  parameters.occlusion = true;
  return bake_impostor(context(), mesh, parameters);
}

// A convex surface sees nothing of itself: every texel of every view fully open.
TEST(Occlusion, AConvexSphereIsOpenEverywhere) {
  const Impostor impostor = bake_with_occlusion(procedural_mesh("sphere"), 32);
  int covered = 0;
  for (const ImpostorView& view : impostor.views) {
    ASSERT_EQ(view.front.occlusion.size(), view.texels());
    ASSERT_EQ(view.back.occlusion.size(), view.texels());
    for (std::size_t t = 0; t < view.texels(); ++t)
      if (view.covered(t)) {
        ++covered;
        ASSERT_EQ(view.front.occlusion[t], 1.0f) << t;
        ASSERT_EQ(view.back.occlusion[t], 1.0f) << t;
      }
  }
  EXPECT_GT(covered, 1500);
}

// A floor (y = 0) and a wall (x = 0), both L on a side. Seen from above, the floor beside the
// wall has the wall over half its hemisphere: an infinite wall at distance d hides every
// direction towards it that travels less than the reach, about half the cosine-weighted
// hemisphere for d much less than the reach (L / 2). Far from the wall, within no reach of
// it, nothing is hidden; seen from below, nothing ever is.
TEST(Occlusion, AFloorBesideAWallIsHalfHiddenThereAndOpenFarFromIt) {
  constexpr float L = 4;
  Mesh mesh;
  mesh.source = "floor and wall";
  mesh.positions = {{0, 0, 0}, {L, 0, 0}, {L, 0, L}, {0, 0, L}, {0, L, 0}, {0, L, L}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  finish_and_validate(mesh);
  const Impostor impostor = bake_with_occlusion(mesh, 64);
  const ImpostorView& view = impostor.views[2];  // along y: (x, z)
  ASSERT_EQ(view.axis_d, 1);
  const int width = view.width, middle = view.height / 2;
  for (int j = middle - 8; j <= middle + 8; ++j) {
    const std::size_t beside = std::size_t(j) * width, far = beside + width - 1;
    ASSERT_TRUE(view.covered(beside) && view.covered(far));
    EXPECT_NEAR(view.back.occlusion[beside], 0.5f, 0.07f) << "row " << j;
    EXPECT_EQ(view.back.occlusion[far], 1.0f) << "row " << j;
    EXPECT_EQ(view.front.occlusion[beside], 1.0f) << "row " << j;
  }
  // Nearer the wall, more of it within reach: the share never rises towards the wall.
  for (int i = 1; i < width; ++i)
    EXPECT_GE(view.back.occlusion[std::size_t(middle) * width + i] + 0.1f,
              view.back.occlusion[std::size_t(middle) * width + i - 1])
        << i;
}

TEST(Occlusion, TheFileKeepsItAndABakeWithoutItHasNone) {
  const std::string dir = temp_dir("occlusion-file");
  const Impostor baked = bake_with_occlusion(procedural_mesh("interlocked_tori"), 24);
  write_impostor(dir + "/with.exr", baked);
  const Impostor read = read_impostor(dir + "/with.exr");
  EXPECT_TRUE(read.parameters.occlusion);
  float lowest = 1;
  for (int v = 0; v < 3; ++v) {
    EXPECT_EQ(read.views[v].front.occlusion, baked.views[v].front.occlusion);
    EXPECT_EQ(read.views[v].back.occlusion, baked.views[v].back.occlusion);
    for (std::size_t t = 0; t < baked.views[v].texels(); ++t)
      if (baked.views[v].covered(t)) lowest = std::min(lowest, baked.views[v].front.occlusion[t]);
  }
  EXPECT_LT(lowest, 0.7f) << "where the tori pass through each other";
  BakeParameters plain;
  plain.resolution = 24;
  write_impostor(dir + "/without.exr", bake_impostor(context(), procedural_mesh("interlocked_tori"), plain));
  const Impostor without = read_impostor(dir + "/without.exr");
  EXPECT_FALSE(without.parameters.occlusion);
  EXPECT_TRUE(without.views[0].front.occlusion.empty());
}

// The occlusion channels come in pairs and on every part, in [0, 1]; a file that breaks that
// is refused by name (the channel names patched in place: EXR headers carry no checksum).
TEST(Occlusion, FilesWithHalfTheChannelsOrOutOfRangeValuesAreRefused) {
  const std::string dir = temp_dir("occlusion-hostile");
  Impostor impostor = bake_with_occlusion(procedural_mesh("torus"), 12);
  write_impostor(dir + "/good.exr", impostor);
  const std::string good = read_file(dir + "/good.exr");
  auto patched = [&](const std::string& name, std::size_t occurrence) {
    std::string bytes = good;
    std::size_t at = std::string::npos;
    for (std::size_t k = 0; k <= occurrence; ++k) at = bytes.find(name + '\0', at + 1);
    EXPECT_NE(at, std::string::npos) << name << " " << occurrence;
    if (at != std::string::npos) bytes[at + name.size() - 1] = 'X';
    return bytes;
  };
  auto refusal = [&](const std::string& bytes) {
    write_file(dir + "/bad.exr", bytes);
    try {
      read_impostor(dir + "/bad.exr");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_TRUE(contains(refusal(patched("back.occlusion", 0)),
                       "bad.exr: view_z has one of the channels front.occlusion and back.occlusion but not"))
      << refusal(patched("back.occlusion", 0));
  std::string second = patched("front.occlusion", 1);
  const std::size_t back = second.find("back.occlusion", second.find("back.occlusion") + 1);
  second[back + 13] = 'X';
  EXPECT_TRUE(contains(refusal(second), "bad.exr: view_x has no occlusion channels, unlike part view_z"))
      << refusal(second);
  impostor.views[1].back.occlusion[3] = 1.5f;
  try {
    write_impostor(dir + "/over.exr", impostor);
    ADD_FAILURE() << "an occlusion of 1.5 was written";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "view_x texel 3 has an occlusion outside [0, 1]")) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/over.exr"));
}

const char* kOccludedField = R"({
  "camera": {"position": [0, 2.2, 5.5], "target": [0, 0, 0], "width": 240, "height": 160},
  "effects": {"occlusion": true, "ambient": [0.6, 0.6, 0.6], "outputs": ["depth", "instance_id"]},
  "objects": [{"mesh": "builtin:interlocked_tori", "bake": {"res": 48},
               "instances": {"grid": {"count": [2, 1, 1], "spacing": [2.8, 0, 0]}}, "transform": {"rotate_deg": [0, 35, 0]}}],
  "render": {"background": [0.2, 0.2, 0.3, 1]}
})";

TEST(Occlusion, ComputeAndRasterAgreeAndOnlyTheAmbientLightDarkens) {
  Scene scene = parse_scene(kOccludedField, "occluded.json");
  SceneRenderers renderers(context(), scene);
  const Framebuffer compute = renderers.make(RenderPath::compute)->render(0);
  const Framebuffer raster = renderers.make(RenderPath::raster)->render(0);
  expect_finite(compute);
  expect_finite(raster);
  const FrameComparison c = compare_frames(compute, raster);
  EXPECT_LE(c.silhouette_mismatch_percent, 1.0);
  EXPECT_GE(c.color_psnr, 35.0);

  scene.effects.occlusion = false;
  for (SceneObject& object : scene.objects) object.bake.occlusion = false;
  SceneRenderers plain_renderers(context(), scene);
  const Framebuffer plain = plain_renderers.make(RenderPath::compute)->render(0);
  EXPECT_EQ(plain.depth, compute.depth) << "occlusion changes colours only";
  EXPECT_EQ(plain.instance_id, compute.instance_id);
  int darker = 0, brighter = 0, covered = 0;
  for (std::size_t p = 0; p < plain.instance_id.size(); ++p) {
    if (plain.instance_id[p] < 0) continue;
    ++covered;
    const float before = plain.color[p].r + plain.color[p].g + plain.color[p].b;
    const float after = compute.color[p].r + compute.color[p].g + compute.color[p].b;
    darker += after < before - 1e-4f;
    brighter += after > before + 1e-6f;
  }
  EXPECT_EQ(brighter, 0);
  EXPECT_GT(darker, covered / 20) << "of " << covered;
  EXPECT_LT(darker, covered) << "open surfaces keep their colour";
}

TEST(Occlusion, BadFieldsAndFilesWithoutItAreNamed) {
  auto error_of = [](const std::string& scene) {
    try {
      parse_scene(scene, "scene.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_TRUE(contains(error_of(R"({"objects": [{"mesh": "builtin:torus"}], "effects": {"occlusion": 1}})"),
                       "effects.occlusion: must be true or false"))
      << error_of(R"({"objects": [{"mesh": "builtin:torus"}], "effects": {"occlusion": 1}})");
  EXPECT_TRUE(contains(error_of(R"({"objects": [{"mesh": "builtin:torus"}], "effects": {"occlusion": true},
                                    "render": {"technique": "true_impostor"}})"),
                       "effects.occlusion: is baked with 3-view impostors"));

  const std::string dir = temp_dir("occlusion-cli");
  // A torus baked with `flags`, then a scene of it that asks for occlusion, rendered.
  auto bake_and_render = [&](const std::string& name, const std::string& flags, const std::string& render) {
    const Process bake =
        run_triview("bake builtin:torus --res 16 " + flags + " -o " + dir + "/" + name + ".exr");
    EXPECT_EQ(bake.exit_code, 0) << bake.output;
    write_file(dir + "/" + name + ".json",
               R"({"objects": [{"impostor": ")" + name + R"(.exr"}], "effects": {"occlusion": true}})");
    return run_triview("render " + dir + "/" + name + ".json " + render + " -o " + dir + "/" + name + ".png");
  };
  const Process plain = bake_and_render("plain", "", "");
  EXPECT_EQ(plain.exit_code, 2) << plain.output;
  EXPECT_TRUE(contains(plain.output, "effects.occlusion")) << plain.output;
  EXPECT_TRUE(contains(plain.output, "bake --occlusion")) << plain.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/plain.png"));
  const Process occluded = bake_and_render("occluded", "--occlusion", "--stats");
  ASSERT_EQ(occluded.exit_code, 0) << occluded.output;
  EXPECT_TRUE(effect_row(occluded.output, "occlusion").starts_with("on   OCCLUSION=1")) << occluded.output;
  // The scene asks for no iteration output, but --stats compiles it in, and the table says so.
  EXPECT_TRUE(effect_row(occluded.output, "output iterations").starts_with("on   OUT_ITERATIONS=1"))
      << occluded.output;

  const Process billboard =
      run_triview("bake --billboard builtin:walker --occlusion -o " + dir + "/atlas.exr");
  EXPECT_EQ(billboard.exit_code, 2) << billboard.output;
  EXPECT_TRUE(contains(billboard.output, "--occlusion: bakes with a 3-view impostor, not with --billboard"))
      << billboard.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/atlas.exr"));
}

}  // namespace
}  // namespace triview::test
