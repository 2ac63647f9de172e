#pragma once
// `--stats`' effects table: each effect a scene can call for, whether this scene does, what
// it compiles (the kernel or shader define it selects) and, for an effect with a pass of its
// own, that pass's time; an effect compiled into shared passes costs what those passes gain,
// which two renders that differ in it show side by side.
#include <iosfwd>
#include <string>
#include <vector>

#include "host/render/renderer.hpp"
#include "host/scene/scene.hpp"

namespace triview {

struct EffectRow {
  std::string name;     // "shading", "tint", "output depth"
  bool on = false;      // whether the scene calls for it
  std::string selects;  // the variant it compiles ("SHADING=2 (phong)"), or what it does
  std::string pass;     // its own pass's name in the frame's pass times; empty: none
};

// The effects `scene` can call for, in the order --stats prints them: those of objects only
// with objects, those of a crowd only with a crowd. The output rows follow `outputs`, those
// the frame was drawn with (--stats compiles the iteration count in whatever the scene says).
std::vector<EffectRow> scene_effects(const Scene& scene, const Outputs& outputs);

// The table: one row an effect, its own pass's median time from `medians` (a layered frame's
// passes count too, "crowd/lod output").
void print_effects(std::ostream& out, const std::vector<EffectRow>& rows, const PassTimes& medians);

}  // namespace triview
