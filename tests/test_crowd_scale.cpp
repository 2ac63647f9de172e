// Per-character scale (crowd.scale): absent, the same bytes as before it existed, on both
// paths; present, each character's size is the one its hash gives, recomputed here from the
// hash and the model's vertices, on both tiers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>

#include "display/raster/raster_crowd.hpp"
#include "host/render/compute_crowd.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene.hpp"
#include "tests/crowd_support.hpp"
#include "tests/gl_support.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"

namespace triview::test {
namespace {

// FNV-1a over the bytes of every buffer a frame has.
std::uint64_t frame_digest(const Framebuffer& fb) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto add = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  };
  add(fb.color.data(), fb.color.size() * sizeof(glm::vec4));
  add(fb.depth.data(), fb.depth.size() * sizeof(float));
  add(fb.normal.data(), fb.normal.size() * sizeof(glm::vec3));
  add(fb.instance_id.data(), fb.instance_id.size() * sizeof(std::int32_t));
  return h;
}

// Both tiers, walking and animated, every output the passes write.
Scene digest_scene(const std::string& extra) {
  return parse_scene(R"({"camera": {"position": [0, 4, 20], "target": [0, 0.8, 0], "width": 160,
      "height": 120, "far": 100}, "effects": {"outputs": ["depth", "normal", "instance_id"]},
      "crowd": {"count": 500, "behavior": "walk", "area": {"min": [-10, -20], "max": [10, 8]},
      "lod": {"threshold": 0.85}, )" +
                         std::string(kSmallAtlas) + extra + "}}",
                     "crowd.json");
}

TEST(CrowdScale, AbsentIsTheSameBytesAsBeforeScaleExisted) {
  // The digests of frame 3 as the passes drew it before crowd.scale existed: with the field
  // absent (or [1, 1]) no scale is compiled in and not a bit changes.
  for (const std::string extra : {"", R"(, "scale": [1, 1])"}) {
    const Scene scene = digest_scene(extra);
    gl_context();
    auto passes =
        std::make_shared<CrowdPasses>(context(), scene, load_crowd_assets(*scene.crowd, "crowd.json"));
    ComputeCrowd compute(context(), scene, passes);
    EXPECT_TRUE(contains(compute.variant(), "-DCROWD_SCALE=0")) << compute.variant();
    const Framebuffer a = compute.render(3);
    RasterCrowd raster(passes, scene);
    const Framebuffer b = raster.render(3);
    std::printf("digests: compute %016llx raster %016llx\n", (unsigned long long)frame_digest(a),
                (unsigned long long)frame_digest(b));
    EXPECT_GT(compute.select().geometry, 0u);
    EXPECT_EQ(frame_digest(a), 0xf6f71f5c8e47a4c0ull) << extra;
    EXPECT_EQ(frame_digest(b), 0x04684a1830917c58ull) << extra;
  }
}

// The scale character `id` gets, recomputed from the hash: min + (max - min) u with u the
// low 16 bits of its variation over 2^16.
float expected_scale(const CrowdSpec& crowd, std::uint32_t id) {
  const std::uint32_t h = crowd_variation(crowd.seed, id, CROWD_VARY_SCALE);
  return crowd.scale[0] + (crowd.scale[1] - crowd.scale[0]) * (float(h & 0xffffu) / 65536.0f);
}

struct PixelBox {
  float x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  void add(float x, float y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  bool empty() const { return x0 > x1; }
  bool overlaps(const PixelBox& o, float margin) const {
    return x0 - margin <= o.x1 && o.x0 <= x1 + margin && y0 - margin <= o.y1 && o.y0 <= y1 + margin;
  }
};

// Character c's posed bind mesh (frame 0) at size s, turned by its heading and placed,
// projected to the screen as a pinhole camera sees it: its box in pixels (y down), empty when
// any vertex is behind the near plane.
PixelBox projected_box(const Scene& scene, const Mesh& mesh, const CrowdCharacter& c, float s) {
  const Camera& cam = scene.camera;
  const glm::dmat4 view = glm::lookAt(glm::dvec3(cam.position), glm::dvec3(cam.target), glm::dvec3(cam.up));
  const double t = std::tan(glm::radians(double(cam.fov_y_deg)) / 2), aspect = double(cam.width) / cam.height;
  const double a = double(c.pose >> 16) * 2 * glm::pi<double>() / 65536, cs = std::cos(a), sn = std::sin(a);
  PixelBox box;
  for (const glm::vec3& m : mesh.positions) {
    const glm::dvec3 world(c.x + s * (m.x * cs + m.z * sn), s * m.y, c.z + s * (-m.x * sn + m.z * cs));
    const glm::dvec4 v = view * glm::dvec4(world, 1.0);
    if (-v.z < cam.near_plane) return PixelBox{};
    const double px = (v.x / (-v.z * t * aspect) + 1) / 2 * cam.width,
                 py = (1 - v.y / (-v.z * t)) / 2 * cam.height;
    box.add(float(px), float(py));
  }
  return box;
}

// Each character drawn apart from the others (its box, 3 pixels wider, touching no other's
// and inside the frame) covers the pixels its scaled mesh's box does, within `tolerance`
// pixels plus `relative` of its height at each edge checked (all four, or the top and bottom
// alone where `sides` is false); its unscaled box would not, for most of them.
void expect_sizes_from_the_hash(const Scene& scene, float tolerance, float relative, bool sides) {
  ComputeCrowd renderer = make_renderer(scene);
  const Framebuffer fb = renderer.render(0);
  expect_finite(fb);
  const std::vector<CrowdCharacter> characters = renderer.passes().characters();
  const Mesh& mesh = renderer.passes().assets().poses.front();
  std::vector<PixelBox> drawn(characters.size()), scaled(characters.size()), unscaled(characters.size());
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x)
      if (const std::int32_t id = fb.instance_id[std::size_t(y) * fb.width + x]; id >= 0)
        drawn[std::size_t(id)].add(x + 0.5f, y + 0.5f);
  for (std::size_t i = 0; i < characters.size(); ++i) {
    scaled[i] = projected_box(scene, mesh, characters[i], expected_scale(*scene.crowd, std::uint32_t(i)));
    unscaled[i] = projected_box(scene, mesh, characters[i], 1.0f);
  }
  int checked = 0, told_apart = 0;
  for (std::size_t i = 0; i < characters.size(); ++i) {
    const PixelBox& b = scaled[i];
    if (b.empty() || b.x0 < 3 || b.y0 < 3 || b.x1 > fb.width - 3 || b.y1 > fb.height - 3) continue;
    bool apart = true;
    for (std::size_t j = 0; j < characters.size(); ++j)
      apart &= j == i || scaled[j].empty() || !b.overlaps(scaled[j], 3);
    if (!apart) continue;
    ASSERT_FALSE(drawn[i].empty()) << "character " << i << " not drawn";
    ++checked;
    auto within = [&](const PixelBox& want) {
      const float tol = tolerance + relative * (want.y1 - want.y0);
      const bool vertical = std::abs(drawn[i].y0 - want.y0) <= tol && std::abs(drawn[i].y1 - want.y1) <= tol;
      return vertical &&
             (!sides || (std::abs(drawn[i].x0 - want.x0) <= tol && std::abs(drawn[i].x1 - want.x1) <= tol));
    };
    EXPECT_TRUE(within(b)) << "character " << i << " at scale "
                           << expected_scale(*scene.crowd, std::uint32_t(i)) << ": drawn x " << drawn[i].x0
                           << ".." << drawn[i].x1 << " y " << drawn[i].y0 << ".." << drawn[i].y1
                           << ", its mesh x " << b.x0 << ".." << b.x1 << " y " << b.y0 << ".." << b.y1;
    told_apart += !within(unscaled[i]);
  }
  std::printf("%d characters apart checked, %d of them unlike their unscaled size\n", checked, told_apart);
  EXPECT_GE(checked, 6);
  EXPECT_GT(2 * told_apart, checked) << "the range should make most characters another size";
}

std::string apart_crowd(const std::string& lod) {
  return R"({"camera": {"position": [0, 8, 26], "target": [0, 0.5, 0], "width": 480, "height": 320,
      "far": 100}, "effects": {"outputs": ["instance_id"]},
      "crowd": {"count": 30, "seed": 3, "behavior": "stand", "animate": false, "scale": [0.5, 1.6],
      "area": {"min": [-14, -12], "max": [14, 10]},
      "atlas": {"slices": 16, "stacks": 8, "hemisphere": true, "frames": 1, "cell": 48}, )" +
         lod + "}}";
}

TEST(CrowdScale, NearGeometryIsTheSizeItsHashGives) {
  const Scene scene =
      parse_scene(apart_crowd(R"("lod": {"threshold": 0.0, "magnification": 0})"), "crowd.json");
  ComputeCrowd renderer = make_renderer(scene);
  EXPECT_TRUE(contains(renderer.variant(), "-DCROWD_SCALE=1")) << renderer.variant();
  EXPECT_GT(renderer.select().geometry, 10u);
  expect_sizes_from_the_hash(scene, 1.5f, 0.0f, true);
}

TEST(CrowdScale, BillboardsAreTheSizeTheirHashGives) {
  // A billboard is the atlas view nearest the view direction, its texels a few pixels each:
  // its top and bottom within a texel or so of the mesh's.
  const Scene scene = parse_scene(apart_crowd(R"("lod": {"tiers": 1})"), "crowd.json");
  EXPECT_EQ(make_renderer(scene).select().geometry, 0u);
  expect_sizes_from_the_hash(scene, 2.0f, 0.08f, false);
}

TEST(CrowdScale, NoCharacterWhoseScaledSphereTouchesTheFrustumIsCulled) {
  // One tier and two: every character whose sphere, scaled about its base, touches the view
  // frustum is drawn (impostor or geometry), with the model's own radius worked out here.
  for (const char* tiers : {"1", "2"}) {
    const Scene scene = parse_scene(std::string(R"({"camera": {"position": [0, 2, 30], "target": [0, 0.5, 0],
        "width": 160, "height": 120, "far": 200}, "crowd": {"count": 4000, "scale": [0.3, 3],
        "area": {"min": [-40, -40], "max": [40, 40]}, "lod": {"tiers": )") +
                                        tiers + R"(, "map_size": 1024}, )" + kSmallAtlas + "}}",
                                    "crowd.json");
    ComputeCrowd renderer = make_renderer(scene);
    renderer.select();
    const std::vector<std::uint8_t> tiers_of = renderer.passes().tiers();
    const std::vector<CrowdCharacter> characters = renderer.passes().characters();
    const CrowdFrame f = renderer.frame_params();
    float y_min = INFINITY, y_max = -INFINITY, radius = 0;
    for (const Mesh& m : renderer.passes().assets().poses)
      for (const glm::vec3& p : m.positions) y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
    const float cy = (y_min + y_max) / 2;
    for (const Mesh& m : renderer.passes().assets().poses)
      for (const glm::vec3& p : m.positions) radius = std::max(radius, glm::length(p - glm::vec3(0, cy, 0)));
    // A character reads the map texel it stands in, tested at the texel's centre: half a
    // texel's diagonal either way.
    const float margin = std::string(tiers) == "2"
                             ? 0.5f * std::hypot((f.area_max[0] - f.area_min[0]) / f.lod_size,
                                                 (f.area_max[1] - f.area_min[1]) / f.lod_size)
                             : 0.0f;
    int touching = 0, drawn_big = 0;
    for (std::size_t i = 0; i < characters.size(); ++i) {
      const float s = expected_scale(*scene.crowd, std::uint32_t(i));
      const glm::vec3 c(characters[i].x, cy * s, characters[i].z);
      bool touches = true;
      for (const auto& p : f.planes)
        touches &= p[0] * c.x + p[1] * c.y + p[2] * c.z + p[3] >= margin - radius * s;
      if (!touches) continue;
      ++touching;
      ASSERT_NE(int(tiers_of[i]), CROWD_TIER_CULLED)
          << "character " << i << " at scale " << s << ", tiers " << tiers;
      drawn_big += s > 2;
    }
    EXPECT_GT(touching, 100);
    EXPECT_GT(drawn_big, 10);
  }
}

}  // namespace
}  // namespace triview::test
