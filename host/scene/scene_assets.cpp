#include "host/scene/scene_assets.hpp"

#include <cstdio>
#include <cstdlib>

#include "bake/bake.hpp"
#include "bake/impostor_file.hpp"
#include "bake/mesh/procedural.hpp"
#include "bake/true_impostor_file.hpp"
#include "host/cl/program_cache.hpp"
#include "host/core/errors.hpp"
#include "host/core/input_file.hpp"
#include "host/scene/scene_reference.hpp"

namespace triview {
namespace {

// What identifies the mesh: its name when built in, else its bytes.
std::string mesh_key(const SceneObject& object) {
  if (is_builtin(object.mesh)) return object.mesh;
  return read_input_file(object.mesh);
}

// The cached result of bake() under key_text, or a fresh one, cached for next time. A damaged
// entry is rebuilt; an unwritable cache only costs the next run a bake.
template <class Asset, class Read, class Bake, class Write>
Asset cached(const std::string& key_text, Read read, Bake bake, Write write) {
  char key[32];
  std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(fnv1a64(key_text)));
  const std::filesystem::path dir = bake_cache_dir();
  const std::filesystem::path file = dir.empty() ? dir : dir / (std::string(key) + ".exr");
  if (!file.empty() && std::filesystem::exists(file)) {
    try {
      return read(file);
    } catch (const InputError&) {
    }
  }
  Asset asset = bake();
  if (!file.empty()) {
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    try {
      if (!error) write(file, asset);
    } catch (const RuntimeError&) {
    }
  }
  return asset;
}

// The field an object's impostor comes from: its file, else the mesh it is baked from.
std::string object_field(const Scene& scene, std::size_t o) {
  return "objects[" + std::to_string(o) + (scene.objects[o].impostor.empty() ? "].mesh" : "].impostor");
}

}  // namespace

std::filesystem::path bake_cache_dir() {
  if (const char* dir = std::getenv("TRIVIEW_CACHE_DIR"); dir && *dir)
    return std::string(dir) == "off" ? std::filesystem::path() : std::filesystem::path(dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "triview";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache/triview";
  return {};
}

Impostor object_impostor(ClContext& cl, const SceneObject& object) {
  if (!object.impostor.empty()) return read_impostor(object.impostor);
  const BakeParameters& p = object.bake;
  const std::string key = mesh_key(object) + "|res " + std::to_string(p.resolution) + " radius " +
                          std::to_string(p.radius) + " epsilon " + std::to_string(p.epsilon) + " cube " +
                          std::to_string(p.cube) + (p.occlusion ? " occlusion" : "") + " format " +
                          std::to_string(kImpostorFormatVersion);
  return cached<Impostor>(
      key, read_impostor, [&] { return bake_impostor(cl, load_mesh_or_builtin(object.mesh), p); },
      write_impostor);
}

TrueImpostor object_true_impostor(ClContext& cl, const SceneObject& object) {
  if (!object.impostor.empty()) {
    if (!is_true_impostor_file(object.impostor))
      throw InputError(object.impostor.string() +
                       ": render.technique is true_impostor but this is not a True Impostors file "
                       "(triview bake --true-impostor)");
    return read_true_impostor(object.impostor);
  }
  TrueImpostorParameters p;
  p.resolution = object.bake.resolution;
  p.cube = object.bake.cube;
  p.layers = object.layers;
  const std::string key = mesh_key(object) + "|true_impostor res " + std::to_string(p.resolution) + " cube " +
                          std::to_string(p.cube) + " layers " + std::to_string(p.layers) + " format " +
                          std::to_string(kTrueImpostorFormatVersion);
  return cached<TrueImpostor>(
      key, read_true_impostor,
      [&] { return bake_true_impostor(load_mesh_or_builtin(object.mesh), p, cl.info()); },
      write_true_impostor);
}

TraceAssets load_scene_assets(ClContext& cl, const Scene& scene) {
  if (scene.render.technique == Technique::true_impostor) {
    std::vector<TrueImpostor> impostors;
    for (std::size_t o = 0; o < scene.objects.size(); ++o)
      impostors.push_back(read_for_field(scene.file.string(), object_field(scene, o),
                                         [&] { return object_true_impostor(cl, scene.objects[o]); }));
    return pack_assets(impostors);
  }
  std::vector<Impostor> impostors;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    impostors.push_back(read_for_field(scene.file.string(), object_field(scene, o),
                                       [&] { return object_impostor(cl, scene.objects[o]); }));
    if (scene.effects.occlusion && !impostors.back().has_occlusion())
      throw InputError(scene.file.string() + ": effects.occlusion: " + scene.objects[o].impostor.string() +
                       " has no occlusion baked (triview bake --occlusion)");
  }
  TraceAssets assets = pack_assets(impostors);
  if (scene.lod.billboard_below > 0)
    for (std::size_t o = 0; o < scene.objects.size(); ++o)
      if (!scene.objects[o].mesh.empty()) {
        // Baked about the vertical line through the box's centre, as a billboard turns.
        Mesh mesh = read_for_field(scene.file.string(), "objects[" + std::to_string(o) + "].mesh",
                                   [&] { return load_mesh_or_builtin(scene.objects[o].mesh); });
        const Bounds box = bounds_of(mesh);
        const glm::vec3 axis(0.5f * (box.min.x + box.max.x), 0.0f, 0.5f * (box.min.z + box.max.z));
        for (glm::vec3& p : mesh.positions) p -= axis;
        add_billboard(assets, o, bake_billboard_atlas({mesh}, scene.lod.atlas, 0.0f, mesh.source), axis);
      }
  return assets;
}

}  // namespace triview
