#pragma once
// The scenes `triview demo` renders, built in so that the main job runs with no files at all.
#include "host/scene/scene.hpp"

namespace triview {

// The interlocked tori (figure 8a), the tree (8c) and the aircraft (6), side by side, lit, as
// 3-view impostors baked from the project's own meshes; size x size pixels.
Scene demo_scene(int size);

// 16,384 built-in walkers crossing between two regions, seen from behind one of them; the
// same scene as scenes/crowd.json. `width` 0 keeps its 1280x720, else the height follows 16:9.
Scene crowd_demo_scene(int width);

}  // namespace triview
