#pragma once
// The impostor each scene object draws, of the scene's technique: read from its file, or
// baked from its mesh and kept in a cache keyed by the mesh's bytes and the bake parameters.
#include <filesystem>

#include "bake/impostor.hpp"
#include "bake/true_impostor.hpp"
#include "host/cl/cl_context.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview {

// $TRIVIEW_CACHE_DIR, else $XDG_CACHE_HOME/triview, else ~/.cache/triview; "off" disables.
std::filesystem::path bake_cache_dir();

Impostor object_impostor(ClContext& cl, const SceneObject& object);
TrueImpostor object_true_impostor(ClContext& cl, const SceneObject& object);

// Every object's impostor for scene.render.technique, packed for the tracer.
TraceAssets load_scene_assets(ClContext& cl, const Scene& scene);

}  // namespace triview
