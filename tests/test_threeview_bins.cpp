// Level of detail and binning of the 3-view tracer on the device (kernels/threeview/
// threeview_bins.cl) against CPU references in double: every box a pixel's ray enters is in
// its tile's bin, nearest first; each instance's tier from its projected size; splats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "bake/bake.hpp"
#include "bake/billboard_atlas.hpp"
#include "bake/mesh/procedural.hpp"
#include "host/core/frame_compare.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/scene/trace_assets.hpp"
#include "tests/test_support.hpp"
#include "tests/trace_support.hpp"

namespace triview::test {
namespace {

const Impostor& torus() {
  static const Impostor impostor = [] {
    BakeParameters parameters;
    parameters.resolution = 24;
    return bake_impostor(context(), procedural_mesh("torus"), parameters);
  }();
  return impostor;
}

// `count` instances of the torus scattered about the camera's view, some behind it, some
// beyond the screen's edges, rotated and scaled (mirrored too), from a fixed seed.
Scene scattered_scene(int count, unsigned seed, int width = 96, int height = 64) {
  Scene scene = one_object_scene({0, 3, 12}, {0, 0, 0}, width, height, 50);
  scene.camera.far_plane = 40;
  scene.objects[0].instances.clear();
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < count; ++i) {
    glm::mat4 m = glm::translate(glm::mat4(1), glm::vec3(14 * u(random), 3 * u(random), 18 * u(random)));
    m = glm::rotate(m, 3.0f * u(random), glm::normalize(glm::vec3(u(random), u(random), u(random)) + 0.01f));
    m = glm::scale(m, glm::vec3(0.4f + 0.3f * u(random), 0.5f, u(random) < 0 ? -0.6f : 0.6f));
    scene.objects[0].instances.push_back(m);
  }
  return scene;
}

glm::dmat4 to_world(const Scene& scene, std::size_t i) { return glm::dmat4(scene.objects[0].instances[i]); }

// The camera-axis depth of the box's nearest corner, in double.
double nearest_corner_depth(const Scene& scene, std::size_t i, const Bounds& box) {
  const Camera& c = scene.camera;
  const glm::dvec3 eye(c.position), forward = glm::normalize(glm::dvec3(c.target) - eye);
  double nearest = INFINITY;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec4 corner(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y,
                            k & 4 ? box.max.z : box.min.z, 1.0);
    nearest = std::min(nearest, glm::dot(glm::dvec3(to_world(scene, i) * corner) - eye, forward));
  }
  return nearest;
}

TEST(ThreeViewBins, EveryBoxAPixelsRayEntersIsInItsTileNearestFirst) {
  const Scene scene = scattered_scene(300, 7);
  ComputeThreeView renderer(context(), scene, pack_assets({torus()}));
  const ComputeThreeView::Bins bins = renderer.bins();
  const ComputeThreeView::Tiers tiers = renderer.tiers();
  const int tile = renderer.tile(), tiles_x = (scene.camera.width + tile - 1) / tile;
  const Bounds& box = torus().box;
  const Camera& c = scene.camera;
  const glm::dvec3 eye(c.position), forward = glm::normalize(glm::dvec3(c.target) - eye);
  // Each bin nearest first, and each entry's depth a lower bound of its box's.
  for (std::size_t t = 0; t + 1 < bins.offsets.size(); ++t)
    for (std::uint32_t k = bins.offsets[t]; k < bins.offsets[t + 1]; ++k) {
      const std::size_t i = std::size_t(TRIVIEW_ITEM_INDEX(bins.items[k]));
      EXPECT_LE(bins.depths[k], std::max(0.0, nearest_corner_depth(scene, i, box)) + 1e-4) << i;
      if (k > bins.offsets[t]) {
        EXPECT_TRUE(bins.depths[k - 1] < bins.depths[k] ||
                    (bins.depths[k - 1] == bins.depths[k] &&
                     TRIVIEW_ITEM_INDEX(bins.items[k - 1]) < TRIVIEW_ITEM_INDEX(bins.items[k])))
            << "tile " << t << " entry " << k;
      }
    }
  std::size_t entered = 0;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const int t = (y / tile) * tiles_x + x / tile;
      for (std::size_t i = 0; i < scene.objects[0].instances.size(); ++i) {
        const glm::dmat4 to_object = glm::inverse(to_world(scene, i));
        const OracleRay ray = pixel_ray(scene, x, y, to_object);
        const auto [t0, t1] = box_span(box, ray);
        if (!(t0 <= t1)) continue;
        // The part of the span between the near and far planes, as world camera depth.
        const double scale =
            glm::length(glm::dvec3(to_object * glm::dvec4(pixel_ray(scene, x, y, glm::dmat4(1)).dir, 0)));
        const double cos_axis = glm::dot(pixel_ray(scene, x, y, glm::dmat4(1)).dir, forward);
        const double z0 = t0 / scale * cos_axis, z1 = t1 / scale * cos_axis;
        if (z1 < c.near_plane * 1.001 || z0 > c.far_plane * 0.999) continue;
        // Away from the rectangle's edges by a little, where float and double may round apart.
        const glm::ivec4 r = tiers.rect[i];
        ++entered;
        bool found = false;
        for (std::uint32_t k = bins.offsets[t]; k < bins.offsets[t + 1] && !found; ++k)
          found = std::size_t(TRIVIEW_ITEM_INDEX(bins.items[k])) == i;
        EXPECT_TRUE(found) << "pixel " << x << "," << y << " enters instance " << i << "'s box";
        EXPECT_TRUE(x >= r.x && x <= r.z && y >= r.y && y <= r.w)
            << "pixel " << x << "," << y << " instance " << i;
      }
    }
  EXPECT_GT(entered, 1000u) << "the scene should put boxes in front of many pixels";
}

TEST(ThreeViewBins, TiersAtAndAroundTheSplatBoundMatchACpuReference) {
  // A row of instances going away from the camera: their projected size falls through the
  // bound at some distance.
  Scene scene = one_object_scene({0, 0, 0}, {0, 0, -1}, 160, 90, 40);
  scene.camera.far_plane = 5000;
  scene.objects[0].instances.clear();
  for (int i = 0; i < 400; ++i)
    scene.objects[0].instances.push_back(
        glm::translate(glm::mat4(1), glm::vec3(0.05f * (i % 7 - 3), 0, -3.0f - 1.0f * i)));
  scene.lod.splat_below = 4;
  ComputeThreeView renderer(context(), scene, pack_assets({torus()}));
  const ComputeThreeView::Tiers tiers = renderer.tiers();
  const Bounds& box = torus().box;
  const double focal = scene.camera.height / (2 * std::tan(glm::radians(double(scene.camera.fov_y_deg)) / 2));
  int splats = 0, traced = 0, ambiguous = 0;
  for (std::size_t i = 0; i < tiers.tier.size(); ++i) {
    const glm::dvec3 center =
        glm::dvec3(to_world(scene, i) * glm::dvec4((glm::dvec3(box.min) + glm::dvec3(box.max)) / 2.0, 1));
    double radius = 0;
    for (int k = 0; k < 8; ++k) {
      const glm::dvec4 corner(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y,
                              k & 4 ? box.max.z : box.min.z, 1.0);
      radius = std::max(radius, glm::length(glm::dvec3(to_world(scene, i) * corner) - center));
    }
    const double size = 2 * radius * focal / -center.z;  // the camera looks down -z
    if (std::abs(size - 4) < 1e-4) {
      ++ambiguous;
      continue;
    }
    const int expected = size < 4 ? TRIVIEW_TIER_SPLAT : TRIVIEW_TIER_THREEVIEW;
    EXPECT_EQ(int(tiers.tier[i]), expected) << "instance " << i << " of " << size << " pixels";
    splats += tiers.tier[i] == TRIVIEW_TIER_SPLAT;
    traced += tiers.tier[i] == TRIVIEW_TIER_THREEVIEW;
  }
  EXPECT_GT(splats, 50);
  EXPECT_GT(traced, 50);
  EXPECT_LT(ambiguous, 3);
  // With "splat": "none" the same instances are culled instead; nothing else changes.
  scene.lod.splats = false;
  ComputeThreeView none(context(), scene, pack_assets({torus()}));
  const ComputeThreeView::Tiers culled = none.tiers();
  for (std::size_t i = 0; i < tiers.tier.size(); ++i)
    EXPECT_EQ(int(culled.tier[i]),
              tiers.tier[i] == TRIVIEW_TIER_SPLAT ? TRIVIEW_TIER_CULLED : int(tiers.tier[i]));
}

TEST(ThreeViewBins, EveryInstanceIsDrawnOnceOrCulledForAReason) {
  for (const int count : {1, 2, 1000}) {
    Scene scene = scattered_scene(count, 11);
    scene.lod.splat_below = 3;
    ComputeThreeView renderer(context(), scene, pack_assets({torus()}));
    const ComputeThreeView::Tiers tiers = renderer.tiers();
    ASSERT_EQ(tiers.tier.size(), std::size_t(count));
    const ComputeThreeView::Bins bins = renderer.bins();
    std::vector<int> seen_as(count, -1);
    for (const std::int32_t item : bins.items) {
      const int i = TRIVIEW_ITEM_INDEX(item), tier = TRIVIEW_ITEM_TIER(item);
      EXPECT_TRUE(seen_as[i] == -1 || seen_as[i] == tier) << "instance " << i << " in two tiers";
      seen_as[i] = tier;
    }
    const Camera& c = scene.camera;
    for (int i = 0; i < count; ++i) {
      EXPECT_EQ(seen_as[i] == -1 ? TRIVIEW_TIER_CULLED : seen_as[i], int(tiers.tier[i])) << i;
      if (tiers.tier[i] != TRIVIEW_TIER_CULLED) continue;
      // Culled: beyond the far plane, or no pixel centre of the screen can see it.
      const double nearest = nearest_corner_depth(scene, std::size_t(i), torus().box);
      bool seen_by_a_pixel = false;
      for (int y = 0; y < c.height && !seen_by_a_pixel && nearest <= c.far_plane; ++y)
        for (int x = 0; x < c.width && !seen_by_a_pixel; ++x) {
          const auto [t0, t1] =
              box_span(torus().box, pixel_ray(scene, x, y, glm::inverse(to_world(scene, i))));
          seen_by_a_pixel = t0 <= t1 && t1 > 0.05;
        }
      EXPECT_FALSE(seen_by_a_pixel && tiers.rect[i].x <= tiers.rect[i].z) << "culled instance " << i;
    }
  }
}

TEST(ThreeViewBins, ASplatIsOnePixelOfTheMeanAlbedoAtItsCentre) {
  Scene scene = one_object_scene({0, 0, 0}, {0, 0, -1}, 64, 48, 40);
  scene.camera.far_plane = 1e4f;
  scene.effects.shading = Shading::none;
  scene.objects[0].instances = {glm::translate(glm::mat4(1), glm::vec3(3, 2, -600))};
  scene.lod.splat_below = 2;
  ComputeThreeView renderer(context(), scene, pack_assets({torus()}));
  const Framebuffer fb = renderer.render(0);
  expect_finite(fb);
  // The mean of the covered texels' front and back albedo over the three views.
  glm::dvec4 sum(0);
  double n = 0;
  for (const ImpostorView& view : torus().views)
    for (std::size_t t = 0; t < view.texels(); ++t)
      if (view.covered(t)) sum += glm::dvec4(view.front.albedo[t]) + glm::dvec4(view.back.albedo[t]), n += 2;
  const glm::dvec4 mean = sum / n;
  const double focal = 48 / (2 * std::tan(glm::radians(40.0) / 2));
  const glm::dvec3 center =
      glm::dvec3(3, 2, -600) + (glm::dvec3(torus().box.min) + glm::dvec3(torus().box.max)) / 2.0;
  const int px = int(std::floor(32 + center.x / -center.z * focal)),
            py = int(std::floor(24 - center.y / -center.z * focal));
  int covered = 0;
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x) {
      const std::size_t i = std::size_t(y) * fb.width + x;
      if (fb.instance_id[i] < 0) continue;
      ++covered;
      EXPECT_EQ(x, px);
      EXPECT_EQ(y, py);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(fb.color[i][k], mean[k], 1e-4) << k;
      EXPECT_NEAR(fb.depth[i], -center.z, 1.0);
    }
  EXPECT_EQ(covered, 1);
}

// The torus's assets with a billboard tier, its atlas baked about the torus's own axis.
TraceAssets torus_with_billboard() {
  TraceAssets assets = pack_assets({torus()});
  const Mesh mesh = procedural_mesh("torus");
  const Bounds box = bounds_of(mesh);
  const glm::vec3 axis(0.5f * (box.min.x + box.max.x), 0, 0.5f * (box.min.z + box.max.z));
  Mesh centred = mesh;
  for (glm::vec3& p : centred.positions) p -= axis;
  add_billboard(assets, 0, bake_billboard_atlas({centred}, LevelOfDetail{}.atlas, 0, "torus"), axis);
  return assets;
}

TEST(ThreeViewBins, ABillboardStandsWhereTheImpostorIsFromEveryDirection) {
  for (const glm::vec3 eye : {glm::vec3(0, 1, 9), glm::vec3(7, 4, -5), glm::vec3(-8, -2, 1)}) {
    Scene scene = one_object_scene(eye, {0, 0, 0}, 96, 96, 30);
    const Framebuffer traced = ComputeThreeView(context(), scene, torus_with_billboard()).render(0);
    scene.lod.billboard_below = 1e5f;
    ComputeThreeView renderer(context(), scene, torus_with_billboard());
    const Framebuffer billboard = renderer.render(0);
    expect_finite(billboard);
    EXPECT_TRUE(contains(renderer.summary().front(), "1 billboard")) << renderer.summary().front();
    const FrameComparison c = compare_frames(billboard, traced);
    // A flat picture of the object from the nearest of 16 x 8 directions: its silhouette is
    // the object's up to the atlas's resolution and the turn to the nearest view (up to 11
    // degrees of elevation here: from (7, 4, -5) the eye is 9 degrees below its stack's centre).
    EXPECT_GT(c.iou, 0.75) << "from " << eye.x << "," << eye.y << "," << eye.z;
    EXPECT_LT(c.depth_rmse, 1.5) << "the quad stands through the object's axis";
    EXPECT_GT(c.color_psnr, 15.0);
  }
}

// Which instance the billboard tier shows at each pixel, by a CPU ray cast in double of
// every instance's atlas cell: the cell facing the eye picked from the geometry, its quad
// from the slice's angle and the stack's heights, the texel under the ray's crossing.
std::vector<std::int32_t> billboard_reference(const Scene& scene, const TraceAssets& assets) {
  const TraceBillboard& b = assets.billboards.at(0);
  const glm::dvec3 eye(scene.camera.position), axis(b.axis[0], b.axis[1], b.axis[2]);
  const int width = scene.camera.width, height = scene.camera.height, row = b.slices * b.cell;
  std::vector<std::int32_t> ids(std::size_t(width) * height, -1);
  std::vector<double> nearest(ids.size(), INFINITY);
  const std::vector<glm::mat4>& instances = scene.objects[0].instances;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const glm::dmat4 m(instances[i]);
    const glm::dvec3 to_eye =
        glm::dvec3(glm::inverse(m) * glm::dvec4(eye, 1)) - axis - glm::dvec3(0, b.center_y, 0);
    const double turns = std::atan2(to_eye.x, to_eye.z) / (2 * M_PI);
    const int slice = ((int(std::floor(turns * b.slices + 0.5)) % b.slices) + b.slices) % b.slices;
    const double elevation = std::atan2(to_eye.y, std::hypot(to_eye.x, to_eye.z));
    const int stack =
        std::clamp(int(std::floor((elevation - b.elevation_min) / b.elevation_step)), 0, b.stacks - 1);
    const double a = 2 * M_PI * slice / b.slices;
    const glm::dvec3 r(std::cos(a), 0, -std::sin(a));
    const double bottom = b.stack_v[2 * stack], top = b.stack_v[2 * stack + 1];
    const glm::dvec3 corner(m * glm::dvec4(axis - double(b.half_width) * r + glm::dvec3(0, bottom, 0), 1));
    const glm::dvec3 u(m * glm::dvec4(2.0 * b.half_width * r, 0)), v(m * glm::dvec4(0, top - bottom, 0, 0));
    const glm::dvec3 n = glm::cross(u, v);
    const double uu = glm::dot(u, u), uv = glm::dot(u, v), vv = glm::dot(v, v), det = uu * vv - uv * uv;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const OracleRay ray = pixel_ray(scene, x, y, glm::dmat4(1));
        const double t = glm::dot(corner - ray.origin, n) / glm::dot(ray.dir, n);
        const std::size_t pixel = std::size_t(y) * width + x;
        if (!(t > scene.camera.near_plane && t < nearest[pixel])) continue;
        const glm::dvec3 p = ray.origin + t * ray.dir - corner;
        const double pu = glm::dot(p, (vv * u - uv * v) / det), pv = glm::dot(p, (uu * v - uv * u) / det);
        if (!(pu >= 0 && pu < 1 && pv >= 0 && pv < 1)) continue;
        const int tx = int(pu * b.cell), ty = int((1 - pv) * b.cell);
        const std::size_t texel =
            std::size_t(b.texel_offset + (stack * b.cell + ty) * row + slice * b.cell + tx);
        if (assets.billboard_texels.at(2 * texel).a < 0.5f) continue;
        nearest[pixel] = t;
        ids[pixel] = std::int32_t(i);
      }
  }
  return ids;
}

TEST(ThreeViewBins, BillboardsMatchACpuRayCastOfTheirAtlasCells) {
  // Upright tori turned about y and scaled, near and far, seen from above and from the side:
  // every pixel the device's billboards draw against the reference's, which knows nothing of
  // the opaque rectangles the bins cut the billboards to.
  Scene scene = one_object_scene({0, 2.5f, 14}, {0, 0, 0}, 128, 96, 50);
  scene.camera.far_plane = 200;
  scene.effects.outputs.instance_id = true;
  scene.lod.billboard_below = 1e5f;
  scene.objects[0].instances.clear();
  std::mt19937 random(11);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 60; ++i) {
    glm::mat4 m =
        glm::translate(glm::mat4(1), glm::vec3(10 * u(random), 1.5f * u(random), -30 + 40 * u(random)));
    m = glm::rotate(m, 3.1f * u(random), glm::vec3(0, 1, 0));
    scene.objects[0].instances.push_back(glm::scale(m, glm::vec3(0.8f + 0.5f * u(random))));
  }
  const TraceAssets assets = torus_with_billboard();
  ComputeThreeView renderer(context(), scene, assets);
  const Framebuffer fb = renderer.render(0);
  expect_finite(fb);
  EXPECT_TRUE(contains(renderer.summary().front(), "0 3-view, 56 billboard, 0 splat, 4 culled"))
      << renderer.summary().front();  // four lie off the screen
  const std::vector<std::int32_t> reference = billboard_reference(scene, assets);
  int covered = 0, mismatched = 0;
  for (std::size_t p = 0; p < reference.size(); ++p) {
    covered += reference[p] >= 0 || fb.instance_id[p] >= 0;
    mismatched += reference[p] != fb.instance_id[p];
  }
  EXPECT_GT(covered, 1000) << "the billboards should cover a good part of the frame";
  // Texel and quad edges the float kernel and the double reference may round differently
  // (none here on PoCL); cutting one opaque column off each cell's rectangle differs in 5.
  EXPECT_LE(mismatched, covered / 400) << mismatched << " of " << covered << " pixels";
}

TEST(ThreeViewBins, InstancesShareAPlacementPerLinearPartAndKeepTheirTransforms) {
  Scene scene = scattered_scene(30, 5);
  // Two objects: the second's instances differ only in where they stand.
  scene.objects.push_back(scene.objects[0]);
  scene.objects[1].instances.clear();
  const glm::mat4 turned = glm::rotate(glm::scale(glm::mat4(1), glm::vec3(2)), 0.7f, glm::vec3(0, 1, 0));
  for (int i = 0; i < 25; ++i)
    scene.objects[1].instances.push_back(glm::translate(glm::mat4(1), glm::vec3(i, 0, -i)) * turned);
  const SceneInstances packed = scene_instances(scene);
  ASSERT_EQ(packed.instances.size(), 55u);
  EXPECT_EQ(packed.placements.size(), 31u) << "30 turned apart, then one for the 25 that are not";
  EXPECT_EQ(sizeof(TraceInstance), 16u);
  std::size_t id = 0;
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    for (const glm::mat4& m : scene.objects[o].instances) {
      const TraceInstance& instance = packed.instances[id++];
      const TracePlacement& placement = packed.placements.at(std::size_t(instance.placement));
      EXPECT_EQ(placement.impostor, int(o));
      // Object-to-world and back, as the kernels apply them, against the scene's matrix.
      const glm::dvec3 p(0.3, -0.2, 0.5), world(glm::dmat4(m) * glm::dvec4(p, 1));
      glm::dvec3 moved(instance.position[0], instance.position[1], instance.position[2]), back(0);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) moved[r] += placement.to_world[3 * r + c] * p[c];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          back[r] += placement.to_object[3 * r + c] * (world[c] - instance.position[c]);
      EXPECT_LT(glm::length(moved - world), 1e-5 * (1 + glm::length(world))) << "instance " << id - 1;
      EXPECT_LT(glm::length(back - p), 1e-5) << "instance " << id - 1;
    }
}

TEST(ThreeViewBins, TiersByTheCrowdPapersWeightMatchACpuReference) {
  // The same row, its bounds LOD weights w = (far - z) / far of each centre's camera depth:
  // splats beyond w = 0.95 (z = 250), billboards from there to w = 0.99 (z = 50).
  Scene scene = one_object_scene({0, 0, 0}, {0, 0, -1}, 160, 90, 40);
  scene.camera.far_plane = 5000;
  scene.objects[0].instances.clear();
  for (int i = 0; i < 400; ++i)
    scene.objects[0].instances.push_back(glm::translate(glm::mat4(1), glm::vec3(0, 0, -3.5f - 1.0f * i)));
  scene.lod.metric = LodMetric::weight;
  scene.lod.splat_below = 0.95f;
  scene.lod.billboard_below = 0.99f;
  const Bounds& box = torus().box;
  ComputeThreeView renderer(context(), scene, torus_with_billboard());
  const ComputeThreeView::Tiers tiers = renderer.tiers();
  std::array<int, TRIVIEW_TIERS> count{};
  for (std::size_t i = 0; i < tiers.tier.size(); ++i) {
    const double z =
        -(to_world(scene, i) * glm::dvec4((glm::dvec3(box.min) + glm::dvec3(box.max)) / 2.0, 1)).z;
    const double w = (5000.0 - z) / 5000.0;
    const int expected = w < 0.95   ? TRIVIEW_TIER_SPLAT
                         : w < 0.99 ? TRIVIEW_TIER_BILLBOARD
                                    : TRIVIEW_TIER_THREEVIEW;
    if (std::abs(w - 0.95) > 1e-5 && std::abs(w - 0.99) > 1e-5) {
      EXPECT_EQ(int(tiers.tier[i]), expected) << "instance " << i << " at weight " << w;
    }
    ++count[tiers.tier[i]];
  }
  EXPECT_GT(count[TRIVIEW_TIER_SPLAT], 100);
  EXPECT_GT(count[TRIVIEW_TIER_BILLBOARD], 100);
  EXPECT_GT(count[TRIVIEW_TIER_THREEVIEW], 30);
}

TEST(ThreeViewBins, AnObjectWithoutAMeshHasNoBillboardTier) {
  const std::string dir = temp_dir("lod-no-mesh");
  ASSERT_EQ(run_triview("bake builtin:torus --res 24 -o " + dir + "/torus.exr").exit_code, 0);
  write_file(dir + "/scene.json",
             R"({"camera": {"position": [0, 2, 30], "target": [0, 0, 0], "width": 64, "height": 48},
    "lod": {"billboard_below": 1000},
    "objects": [{"name": "file_only", "impostor": "torus.exr"},
                {"name": "meshed", "mesh": "builtin:torus", "bake": {"res": 24}, "transform": {"translate": [3, 0, 0]}}]})");
  const Process p = run_triview("render " + dir + "/scene.json -o " + dir + "/out.png --stats",
                                "TRIVIEW_CACHE_DIR=" + dir + "/cache");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "1 3-view, 1 billboard")) << p.output;
  EXPECT_TRUE(contains(p.output, "'file_only' has no mesh, so no billboard tier")) << p.output;
  EXPECT_TRUE(contains(p.output, "splat below 0, billboard below 1000 px")) << "the effects table\n"
                                                                            << p.output;
}

TEST(ThreeViewBins, TheLodOutputSaysWhichTierDrewEachPixel) {
  // A row going away: 3-view near, billboards in the middle, splats far.
  Scene scene = one_object_scene({0, 2, 0}, {0, 0, -30}, 160, 90, 40);
  scene.camera.far_plane = 5000;
  scene.effects.outputs.lod = true;
  scene.objects[0].instances.clear();
  for (int i = 0; i < 300; ++i)
    scene.objects[0].instances.push_back(
        glm::translate(glm::mat4(1), glm::vec3(0.9f * (i % 9 - 4), 0, -4.0f - 1.5f * i)));
  scene.lod.splat_below = 2;
  scene.lod.billboard_below = 12;
  ComputeThreeView renderer(context(), scene, torus_with_billboard());
  const Framebuffer fb = renderer.render(0);
  expect_finite(fb);
  const ComputeThreeView::Tiers tiers = renderer.tiers();
  ASSERT_EQ(fb.lod.size(), fb.instance_id.size());
  std::array<int, TRIVIEW_TIERS> pixels{};
  for (std::size_t i = 0; i < fb.lod.size(); ++i) {
    const std::int32_t id = fb.instance_id[i];
    EXPECT_EQ(int(fb.lod[i]), id < 0 ? 0 : int(tiers.tier[std::size_t(id)])) << "pixel " << i;
    ++pixels[fb.lod[i]];
  }
  for (int tier : {TRIVIEW_TIER_SPLAT, TRIVIEW_TIER_BILLBOARD, TRIVIEW_TIER_THREEVIEW})
    EXPECT_GT(pixels[tier], 0) << "tier " << tier << " should draw some pixels";
}

TEST(ThreeViewBins, ACrowdsLodChannelTellsBillboardsFromGeometry) {
  const std::string dir = temp_dir("lod-crowd");
  write_file(dir + "/crowd.json",
             R"({"camera": {"position": [0, 3, 14], "target": [0, 0.8, 0], "width": 96, "height": 64},
    "effects": {"outputs": ["lod"]},
    "crowd": {"count": 400, "area": {"min": [-12, -30], "max": [12, 8]}, "seed": 3, "atlas": {"cell": 16, "frames": 2}}})");
  const Process p = run_triview("render " + dir + "/crowd.json -o " + dir + "/crowd.exr");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const Process info = run_command("oiiotool --info -v " + dir + "/crowd.exr");
  EXPECT_TRUE(contains(info.output, "lod")) << info.output;
  EXPECT_TRUE(contains(info.output, "instance_id")) << "lod brings the ids with it\n" << info.output;
  const Process stats =
      run_command("oiiotool " + dir + "/crowd.exr --ch lod --printstats 2>&1 | grep -i -E 'min|max'");
  EXPECT_TRUE(contains(stats.output, "4")) << "near characters are geometry (tier 4)\n" << stats.output;
}

TEST(ThreeViewBins, NoInstanceDrawsTheBackgroundAndOneDrawsItself) {
  Scene scene = one_object_scene({0, 1, 4}, {0, 0, 0}, 48, 40);
  scene.lod.splat_below = 1;
  scene.objects[0].instances.clear();
  ComputeThreeView none(context(), scene, pack_assets({torus()}));
  const Framebuffer empty = none.render(0);
  expect_finite(empty);
  EXPECT_TRUE(contains(none.summary().front(), "0 instances: 0 3-view")) << none.summary().front();
  EXPECT_TRUE(std::ranges::all_of(empty.instance_id, [](std::int32_t id) { return id < 0; }));
  EXPECT_TRUE(std::ranges::all_of(empty.color, [](const glm::vec4& c) { return c == glm::vec4(0); }));
  scene.objects[0].instances.push_back(glm::mat4(1));
  ComputeThreeView one(context(), scene, pack_assets({torus()}));
  const Framebuffer fb = one.render(0);
  expect_finite(fb);
  EXPECT_TRUE(contains(one.summary().front(), "1 instances: 1 3-view")) << one.summary().front();
  EXPECT_GT(std::ranges::count(fb.instance_id, 0), 200);
}

TEST(ThreeViewBins, ObjectsOfDifferentImpostorsAndResolutionsShareOneFrame) {
  // A torus at res 24 with a billboard tier and a sphere at res 40 without, instances of both
  // scattered among each other: each pixel of the frame is the nearer of the two objects'
  // frames rendered alone, the sphere's ids after the torus's.
  BakeParameters sphere_parameters;
  sphere_parameters.resolution = 40;
  const Impostor sphere = bake_impostor(context(), procedural_mesh("sphere"), sphere_parameters);
  Scene both = scattered_scene(40, 9);
  both.lod.splat_below = 6;
  both.lod.billboard_below = 14;
  both.objects.push_back(scattered_scene(30, 10).objects[0]);
  both.objects[1].name = "sphere";
  TraceAssets assets = pack_assets({torus(), sphere});
  {
    const TraceAssets with_billboard = torus_with_billboard();
    assets.billboards = with_billboard.billboards;
    assets.billboard_texels = with_billboard.billboard_texels;
    assets.billboard_cells = with_billboard.billboard_cells;
    assets.impostors[0].billboard = 0;
  }
  ComputeThreeView renderer(context(), both, assets);
  const Framebuffer fb = renderer.render(0);
  expect_finite(fb);
  std::array<int, TRIVIEW_TIERS> tiers{};
  for (std::uint8_t t : renderer.tiers().tier) ++tiers[t];
  for (int t : {TRIVIEW_TIER_SPLAT, TRIVIEW_TIER_BILLBOARD, TRIVIEW_TIER_THREEVIEW})
    EXPECT_GT(tiers[t], 3) << "tier " << t << " should draw a few instances";
  Scene torus_alone = both, sphere_alone = both;
  torus_alone.objects.pop_back();
  sphere_alone.objects.erase(sphere_alone.objects.begin());
  const Framebuffer a = ComputeThreeView(context(), torus_alone, torus_with_billboard()).render(0);
  const Framebuffer b = ComputeThreeView(context(), sphere_alone, pack_assets({sphere})).render(0);
  const std::int32_t sphere_ids = std::int32_t(both.objects[0].instances.size());
  int mismatched = 0, drawn = 0, spheres = 0;
  for (std::size_t p = 0; p < fb.color.size(); ++p) {
    const bool sphere_nearer = b.instance_id[p] >= 0 && (a.instance_id[p] < 0 || b.depth[p] < a.depth[p]);
    const std::int32_t expected = sphere_nearer ? b.instance_id[p] + sphere_ids : a.instance_id[p];
    const glm::vec4 colour = sphere_nearer ? b.color[p] : a.color[p];
    mismatched += fb.instance_id[p] != expected || glm::length(fb.color[p] - colour) > 1e-5f;
    drawn += expected >= 0;
    spheres += sphere_nearer;
  }
  EXPECT_GT(spheres, 100);
  EXPECT_GT(drawn - spheres, 100);
  // Only where the two lie at the same depth to the last bit may the order differ.
  EXPECT_LE(mismatched, drawn / 200) << mismatched << " of " << drawn;
}

TEST(ThreeViewBins, AMillionInstancesBinWithinBounds) {
  Scene scene = one_object_scene({0, 40, 260}, {0, 0, 0}, 128, 72, 50);
  scene.camera.far_plane = 2000;
  scene.objects[0].instances.clear();
  std::mt19937 random(3);
  std::uniform_real_distribution<float> u(-250, 250);
  for (int i = 0; i < (1 << 20); ++i)
    scene.objects[0].instances.push_back(glm::translate(glm::mat4(1), glm::vec3(u(random), 0, u(random))));
  scene.lod.splat_below = 1;
  ComputeThreeView renderer(context(), scene, pack_assets({torus()}));
  const Framebuffer fb = renderer.render(0);
  expect_finite(fb);
  const ComputeThreeView::Tiers tiers = renderer.tiers();
  std::array<std::size_t, TRIVIEW_TIERS> count{};
  for (std::uint8_t t : tiers.tier) ++count[t];
  EXPECT_EQ(count[0] + count[1] + count[2] + count[3], std::size_t(1) << 20);
  EXPECT_GT(count[TRIVIEW_TIER_SPLAT], 10000u);
  EXPECT_GT(count[TRIVIEW_TIER_THREEVIEW], 100u);
  std::size_t hit = 0;
  for (std::int32_t id : fb.instance_id) hit += id >= 0;
  EXPECT_GT(hit, fb.instance_id.size() / 10);
}

}  // namespace
}  // namespace triview::test
