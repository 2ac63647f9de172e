#include "host/scene/scene.hpp"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "bake/bake.hpp"
#include "bake/mesh/procedural.hpp"
#include "host/core/errors.hpp"
#include "host/core/input_file.hpp"
#include "host/scene/scene_field.hpp"
#include "threeview/trace_shared.h"

namespace triview {
namespace {

Camera read_camera(const Field& f) {
  f.expect_object({"position", "target", "up", "fov_y", "width", "height", "near", "far"});
  Camera c;
  if (f.has("position")) c.position = f["position"].vec<3>();
  if (f.has("target")) c.target = f["target"].vec<3>();
  if (f.has("up")) c.up = f["up"].vec<3>();
  if (f.has("fov_y")) c.fov_y_deg = float(f["fov_y"].number_in(0, 180, true));
  if (f.has("width")) c.width = f["width"].integer_in(1, 16384);
  if (f.has("height")) c.height = f["height"].integer_in(1, 16384);
  if (f.has("near")) c.near_plane = float(f["near"].number_in(0, 1e30, true));
  if (f.has("far")) c.far_plane = float(f["far"].number_in(0, 1e30, true));
  if (!(c.far_plane > c.near_plane)) f.fail("far must be greater than near");
  const glm::vec3 forward = c.target - c.position;
  if (glm::length(forward) == 0) f.fail("position and target must differ");
  if (glm::length(c.up) == 0 ||
      glm::length(glm::cross(forward, c.up)) <= 1e-6f * glm::length(forward) * glm::length(c.up))
    f.fail("up must not be zero or parallel to the view direction");
  return c;
}

std::vector<DirectionalLight> read_lights(const Field& f) {
  std::vector<DirectionalLight> lights;
  if (f.size() > TRIVIEW_MAX_LIGHTS) f.fail("at most " + std::to_string(TRIVIEW_MAX_LIGHTS) + " lights");
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Field light = f[i];
    light.expect_object({"type", "direction", "color"});
    if (light.has("type")) light["type"].choice({"directional"});
    DirectionalLight l;
    if (light.has("direction")) l.direction = light["direction"].vec<3>();
    if (glm::length(l.direction) == 0) light.fail("direction must not be zero");
    l.direction = glm::normalize(l.direction);
    if (light.has("color")) l.color = light["color"].vec<3>();
    lights.push_back(l);
  }
  return lights;
}

Effects read_effects(const Field& f) {
  f.expect_object({"shading", "texture", "outputs", "ambient", "crossfade", "occlusion"});
  Effects e;
  if (f.has("occlusion")) e.occlusion = f["occlusion"].boolean();
  if (f.has("crossfade")) e.crossfade = float(f["crossfade"].number_in(0, 1));
  if (f.has("shading")) e.shading = Shading(f["shading"].choice({"none", "lambert", "phong"}));
  if (f.has("texture")) e.texture = f["texture"].boolean();
  if (f.has("ambient")) e.ambient = f["ambient"].vec<3>();
  if (f.has("outputs")) {
    const Field outputs = f["outputs"];
    e.outputs = Outputs{false, false, false, false, false, false};
    // In the order of the names below.
    bool Outputs::*const fields[] = {&Outputs::color,      &Outputs::depth,       &Outputs::normal,
                                     &Outputs::iterations, &Outputs::instance_id, &Outputs::lod};
    for (std::size_t i = 0; i < outputs.size(); ++i)
      e.outputs.*fields[outputs[i].choice({"color", "depth", "normal", "iterations", "instance_id", "lod"})] =
          true;
    e.outputs.color = true;                           // the picture itself is always made
    if (e.outputs.lod) e.outputs.instance_id = true;  // the tiers are the instances' tiers
  }
  return e;
}

Transform read_transform(const Field& f) {
  f.expect_object({"translate", "rotate_deg", "scale"});
  Transform t;
  if (f.has("translate")) t.translate = f["translate"].vec<3>();
  if (f.has("rotate_deg")) t.rotate_deg = f["rotate_deg"].vec<3>();
  if (f.has("scale")) {
    const Field s = f["scale"];
    t.scale = s.json().is_number() ? glm::vec3(s.number_float()) : s.vec<3>();
    if (t.scale.x == 0 || t.scale.y == 0 || t.scale.z == 0) s.fail("no component may be zero");
  }
  return t;
}

// The instances of all the scene's objects together: each is a matrix on the host and a
// record on the device, so the whole scene has one budget, checked before any is made.
constexpr long long kMaxSceneInstances = 1 << 20;

// Where each instance goes, relative to the object's transform; `total` counts the scene's
// instances so far and must stay within kMaxSceneInstances.
std::vector<glm::vec3> read_instances(const Field& f, long long& total) {
  auto count_against_budget = [&](const Field& at, long long count) {
    total += count;
    if (total > kMaxSceneInstances)
      at.fail("the scene's objects would have " + std::to_string(total) + " instances in all; at most " +
              std::to_string(kMaxSceneInstances));
  };
  f.expect_object({"grid", "random"});
  if (f.has("grid") == f.has("random")) f.fail("give exactly one of grid or random");
  std::vector<glm::vec3> offsets;
  if (f.has("grid")) {
    const Field g = f["grid"];
    g.expect_object({"count", "spacing"});
    const Field count = g["count"];
    if (count.size() != 3) count.fail("must be an array of 3 counts");
    const glm::ivec3 n(count[std::size_t(0)].integer_in(1, 1 << 20),
                       count[std::size_t(1)].integer_in(1, 1 << 20),
                       count[std::size_t(2)].integer_in(1, 1 << 20));
    if (std::int64_t(n.x) * n.y * n.z > (1 << 20)) count.fail("at most 1048576 instances");
    count_against_budget(count, std::int64_t(n.x) * n.y * n.z);
    const glm::vec3 spacing = g.has("spacing") ? g["spacing"].vec<3>() : glm::vec3(2.5f);
    const glm::vec3 centre = 0.5f * glm::vec3(n - 1) * spacing;
    for (int z = 0; z < n.z; ++z)
      for (int y = 0; y < n.y; ++y)
        for (int x = 0; x < n.x; ++x) offsets.push_back(glm::vec3(x, y, z) * spacing - centre);
  } else {
    const Field r = f["random"];
    r.expect_object({"count", "seed", "min", "max"});
    const int count = r["count"].integer_in(1, 1 << 20);
    count_against_budget(r["count"], count);
    const unsigned seed = r.has("seed") ? unsigned(r["seed"].integer_in(0, 0xffffffffll)) : 1u;
    const glm::vec3 lo = r.has("min") ? r["min"].vec<3>() : glm::vec3(-10, 0, -10);
    const glm::vec3 hi = r.has("max") ? r["max"].vec<3>() : glm::vec3(10, 0, 10);
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) r.fail("min must not exceed max");
    // Positions are drawn as min + (max - min) u in floats.
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(hi[a] - lo[a])) r.fail("max - min must be within float range (below 3.4e38)");
    // A fixed generator and a fixed draw order: the same seed places the same crowd everywhere.
    std::mt19937 random(seed);
    auto uniform = [&random](float a, float b) {
      return a + (b - a) * float(random() >> 8) / float(1 << 24);
    };
    for (int i = 0; i < count; ++i) {
      const float x = uniform(lo.x, hi.x), y = uniform(lo.y, hi.y), z = uniform(lo.z, hi.z);
      offsets.emplace_back(x, y, z);
    }
  }
  return offsets;
}

SceneObject read_object(const Field& f, std::size_t index, const std::filesystem::path& base,
                        long long& instances) {
  f.expect_object({"name", "impostor", "mesh", "bake", "transform", "instances"});
  SceneObject object;
  object.name = f.has("name") ? f["name"].string() : "objects[" + std::to_string(index) + "]";
  // Names appear in messages and statistics, one line each.
  for (const char c : object.name)
    if ((unsigned char)(c) < 0x20 || c == 0x7f)
      f["name"].fail("must not hold control characters (a newline, a tab)");
  if (!f.has("impostor") && !f.has("mesh")) f.fail("needs an impostor file, a mesh, or both");
  if (f.has("impostor")) object.impostor = base / f["impostor"].string();
  if (f.has("mesh")) {
    object.mesh = f["mesh"].string();
    if (!is_builtin(object.mesh)) object.mesh = (base / object.mesh).string();
  }
  if (f.has("bake")) {
    const Field b = f["bake"];
    b.expect_object({"res", "radius", "epsilon", "cube", "layers"});
    if (b.has("res")) object.bake.resolution = b["res"].integer_in(1, 16384);
    if (b.has("radius")) object.bake.radius = float(b["radius"].number_in(0, 1024));
    if (b.has("epsilon")) object.bake.epsilon = float(b["epsilon"].number_in(0, 16));
    if (b.has("cube")) object.bake.cube = b["cube"].boolean();
    if (b.has("layers")) {
      object.layers = b["layers"].integer_in(4, 64);
      if (object.layers % 4 != 0)
        b["layers"].fail("must be a multiple of 4 (layers are packed four to a texel)");
    }
  }
  const glm::mat4 model = f.has("transform") ? read_transform(f["transform"]).matrix() : glm::mat4(1.0f);
  if (f.has("instances")) {
    for (const glm::vec3& offset : read_instances(f["instances"], instances))
      object.instances.push_back(glm::translate(glm::mat4(1.0f), offset) * model);
  } else {
    if (++instances > kMaxSceneInstances)
      f.fail("the scene's objects would have more than " + std::to_string(kMaxSceneInstances) + " instances");
    object.instances.push_back(model);
  }
  return object;
}

RenderSettings read_render(const Field& f, const std::filesystem::path& base) {
  f.expect_object({"technique", "mode", "max_iterations", "min_step", "linear_steps", "binary_steps",
                   "background", "error_budget", "study"});
  RenderSettings r;
  if (f.has("technique")) r.technique = Technique(f["technique"].choice({"threeview", "true_impostor"}));
  if (f.has("linear_steps")) r.linear_steps = f["linear_steps"].integer_in(1, 1 << 16);
  if (f.has("binary_steps")) r.binary_steps = f["binary_steps"].integer_in(0, 64);
  if (f.has("mode")) r.mode = TraceMode(f["mode"].choice({"df", "cdf", "cylinder"}));
  if (f.has("max_iterations")) r.max_iterations = f["max_iterations"].integer_in(1, 1 << 20);
  if (f.has("min_step")) r.min_step = float(f["min_step"].number_in(0, 1024));
  if (f.has("background")) r.background = f["background"].vec<4>();
  if (f.has("error_budget")) r.error_budget = f["error_budget"].number_in(0, 1, true);
  if (f.has("study")) {
    if (!f.has("error_budget")) f["study"].fail("only with error_budget (the study it picks a setting from)");
    r.study = base / f["study"].string();
  }
  return r;
}

LevelOfDetail read_lod(const Field& f) {
  f.expect_object({"metric", "splat_below", "splat", "billboard_below", "atlas"});
  LevelOfDetail lod;
  if (f.has("metric"))
    lod.metric = f["metric"].choice({"pixels", "weight"}) == 1 ? LodMetric::weight : LodMetric::pixels;
  const double most = lod.metric == LodMetric::weight ? 1 : 1e6;  // a weight is at most 1
  if (f.has("splat_below")) lod.splat_below = float(f["splat_below"].number_in(0, most));
  if (f.has("splat")) lod.splats = f["splat"].choice({"none", "average"}) == 1;
  if (f.has("billboard_below")) lod.billboard_below = float(f["billboard_below"].number_in(0, most));
  if (f.has("atlas")) {
    const Field a = f["atlas"];
    a.expect_object({"slices", "stacks", "cell", "hemisphere"});
    if (a.has("slices")) lod.atlas.slices = a["slices"].integer_in(1, 256);
    if (a.has("stacks")) lod.atlas.stacks = a["stacks"].integer_in(1, TRIVIEW_MAX_STACKS);
    if (a.has("cell")) lod.atlas.cell = a["cell"].integer_in(4, 256);
    if (a.has("hemisphere")) lod.atlas.hemisphere = a["hemisphere"].boolean();
  }
  return lod;
}

}  // namespace

glm::mat4 Transform::matrix() const {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), translate);
  m = glm::rotate(m, glm::radians(rotate_deg.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotate_deg.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotate_deg.x), glm::vec3(1, 0, 0));
  return glm::scale(m, scale);
}

Scene parse_scene(const std::string& text, const std::filesystem::path& path) {
  const std::string file = path.string();
  const Json json = parse_scene_json(text, file);
  const Field root(json, "", file);
  root.expect_object({"camera", "lights", "effects", "objects", "crowd", "render", "lod"});
  Scene scene;
  scene.file = path;
  if (root.has("camera")) scene.camera = read_camera(root["camera"]);
  if (root.has("lights"))
    scene.lights = read_lights(root["lights"]);
  else
    scene.lights.push_back(DirectionalLight{glm::normalize(glm::vec3(-0.4f, -1.0f, -0.6f)), glm::vec3(1)});
  if (root.has("effects")) scene.effects = read_effects(root["effects"]);
  const std::filesystem::path base = path.parent_path();
  // Objects, a crowd, or both in one frame (drawn with one depth test).
  if (root.has("crowd")) scene.crowd = read_crowd(root["crowd"], base);
  if (root.has("objects")) {
    const Field objects = root["objects"];
    if (objects.size() == 0 && !scene.crowd) objects.fail("needs at least one object");
    long long instances = 0;
    for (std::size_t i = 0; i < objects.size(); ++i)
      scene.objects.push_back(read_object(objects[i], i, base, instances));
  } else if (!scene.crowd) {
    root.fail("objects: missing (a scene needs at least one object, or a crowd)");
  }
  if (root.has("render")) scene.render = read_render(root["render"], base);
  if (root.has("lod")) scene.lod = read_lod(root["lod"]);
  if (scene.effects.occlusion) {
    if (scene.objects.empty())
      root["effects"]["occlusion"].fail(
          "darkens the ambient light of objects' 3-view impostors; this scene has none");
    if (scene.render.technique == Technique::true_impostor)
      root["effects"]["occlusion"].fail(
          "is baked with 3-view impostors; render.technique true_impostor has none");
    for (SceneObject& object : scene.objects) object.bake.occlusion = true;  // for bakes on the fly
  }
  if (scene.effects.crossfade > 0 && objects_fade_band(scene) == 0 && crowd_fade_band(scene) == 0)
    root["effects"]["crossfade"].fail(
        "fades an object between its 3-view and its billboard about lod.billboard_below, or a "
        "character between its geometry and its billboard (crowd.lod.tiers 2); this scene has neither");
  return scene;
}

Scene read_scene(const std::filesystem::path& path) { return parse_scene(read_input_file(path), path); }

}  // namespace triview
