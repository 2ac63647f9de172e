#include "host/scene_assets.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "bake/bake.hpp"
#include "bake/impostor_file.hpp"
#include "bake/procedural.hpp"
#include "host/errors.hpp"
#include "host/program_cache.hpp"

namespace triview {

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

  const bool builtin = is_builtin(object.mesh);
  std::string key_text = builtin ? object.mesh : std::string();
  if (!builtin) {
    std::ifstream in(object.mesh, std::ios::binary);
    if (!in) throw InputError(object.mesh + ": cannot read (missing or not readable), for " + object.name);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    key_text = bytes.str();
  }
  const BakeParameters& p = object.bake;
  key_text += "|res " + std::to_string(p.resolution) + " radius " + std::to_string(p.radius) + " epsilon " +
              std::to_string(p.epsilon) + " cube " + std::to_string(p.cube) + " format " +
              std::to_string(kImpostorFormatVersion);
  char key[32];
  std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(fnv1a64(key_text)));
  const std::filesystem::path dir = bake_cache_dir();
  const std::filesystem::path cached = dir.empty() ? dir : dir / (std::string(key) + ".exr");
  if (!cached.empty() && std::filesystem::exists(cached)) {
    try {
      return read_impostor(cached);
    } catch (const InputError&) {
      // A damaged cache entry is rebuilt below.
    }
  }
  const Mesh mesh = load_mesh_or_builtin(object.mesh);
  Impostor impostor = bake_impostor(cl, mesh, object.bake);
  if (!cached.empty()) {
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    try {
      if (!error) write_impostor(cached, impostor);
    } catch (const RuntimeError&) {
      // An unwritable cache only costs the next run a bake.
    }
  }
  return impostor;
}

}  // namespace triview
