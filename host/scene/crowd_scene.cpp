#include "host/scene/crowd_scene.hpp"

#include "bake/mesh/procedural.hpp"
#include "host/core/strprintf.hpp"
#include "host/scene/scene_field.hpp"

namespace triview {
namespace {

glm::vec2 read_point(const Field& f) { return f.vec<2>(); }

CrowdAtlasSettings read_atlas(const Field& f, const std::filesystem::path& base) {
  f.expect_object({"file", "slices", "stacks", "frames", "cell", "hemisphere"});
  CrowdAtlasSettings a;
  if (f.has("file")) {
    a.file = base / f["file"].string();
    for (const char* baked : {"slices", "stacks", "frames", "cell", "hemisphere"})
      if (f.has(baked)) f[baked].fail("comes from the atlas file; give file or bake settings, not both");
  }
  if (f.has("slices")) a.slices = f["slices"].integer_in(1, 256);
  if (f.has("stacks")) a.stacks = f["stacks"].integer_in(1, 256);
  if (f.has("frames")) a.frames = f["frames"].integer_in(1, 1024);
  if (f.has("cell")) a.cell = f["cell"].integer_in(4, 1024);
  if (f.has("hemisphere")) a.hemisphere = f["hemisphere"].boolean();
  return a;
}

}  // namespace

CrowdSpec read_crowd(const Field& f, const std::filesystem::path& base) {
  f.expect_object({"count", "area", "seed", "color", "behavior", "model", "animate", "animation", "height",
                   "scale", "speed", "fps", "lod", "ground", "atlas"});
  CrowdSpec c;
  if (f.has("count")) c.count = f["count"].integer_in(0, 0x7fffffff);
  if (f.has("area")) {
    const Field area = f["area"];
    area.expect_object({"min", "max"});
    if (area.has("min")) c.area_min = read_point(area["min"]);
    if (area.has("max")) c.area_max = read_point(area["max"]);
    if (!(c.area_min.x < c.area_max.x && c.area_min.y < c.area_max.y))
      area.fail("min must be less than max in x and in z");
    // Walkers and the grid of characters work with the area's width and depth as floats.
    if (!std::isfinite(c.area_max.x - c.area_min.x) || !std::isfinite(c.area_max.y - c.area_min.y))
      area.fail("max - min must be within float range (below 3.4e38)");
  }
  if (f.has("seed")) c.seed = unsigned(f["seed"].integer_in(0, 0x7fffffff));
  if (f.has("color")) c.color = f["color"].boolean();
  if (f.has("behavior")) c.behavior = CrowdBehavior(f["behavior"].choice({"stand", "spin", "walk"}));
  if (f.has("model")) {
    c.model = f["model"].string();
    if (!is_builtin(c.model)) c.model = (base / c.model).string();
  }
  if (f.has("animate")) c.animate = f["animate"].boolean();
  if (f.has("animation")) {
    const Field a = f["animation"];
    if (!a.json().is_number_integer() && !a.json().is_string())
      a.fail("must be an animation's name or index");
    c.animation = a.json().is_number_integer() ? std::to_string(a.integer_in(0, 1 << 20)) : a.string();
    if (c.animation.empty()) a.fail("must name an animation (or give its index)");
  }
  if (f.has("height")) c.height = float(f["height"].number_in(0, 1e6, true));
  if (f.has("scale")) {
    const Field s = f["scale"];
    c.scale = s.vec<2>();
    if (!(c.scale[0] >= 0.01f && c.scale[0] <= c.scale[1] && c.scale[1] <= 100))
      s.fail(strprintf("must be [min, max] with 0.01 <= min <= max <= 100, got [%g, %g]", c.scale[0],
                       c.scale[1]));
  }
  if (f.has("speed")) c.speed = float(f["speed"].number_in(0, 1e6));
  if (f.has("fps")) c.fps = float(f["fps"].number_in(0, 1e4, true));
  if (f.has("lod")) {
    const Field lod = f["lod"];
    lod.expect_object({"tiers", "threshold", "visibility", "magnification", "map_size"});
    if (lod.has("tiers")) c.tiers = lod["tiers"].integer_in(1, 2);
    if (lod.has("threshold")) c.threshold = float(lod["threshold"].number_in(0, 1));
    if (lod.has("visibility")) c.visibility = float(lod["visibility"].number_in(0, 1));
    if (lod.has("magnification")) c.magnification = float(lod["magnification"].number_in(0, 1e6));
    if (lod.has("map_size")) c.lod_size = lod["map_size"].integer_in(1, 8192);
    if (c.visibility > c.threshold) lod.fail("visibility must not exceed threshold");
  }
  if (f.has("ground")) {
    const Field g = f["ground"];
    if (g.json().is_boolean())
      c.ground = g.boolean();
    else
      c.ground_color = g.vec<3>();
  }
  if (f.has("atlas")) c.atlas = read_atlas(f["atlas"], base);
  return c;
}

}  // namespace triview
