#include "host/cli/effects_table.hpp"

#include <algorithm>
#include <ostream>

#include "host/core/strprintf.hpp"

namespace triview {
namespace {

std::string define(const char* name, bool on) { return std::string(name) + (on ? "=1" : "=0"); }

// The time of the passes named `pass`, alone or as a layer's ("crowd/lod output"); negative
// when the frame has none of that name.
double own_pass_ms(const PassTimes& medians, const std::string& pass) {
  double ms = 0;
  bool found = false;
  for (const PassTime& p : medians) {
    const bool layered = p.name.size() > pass.size() && p.name.ends_with(pass) &&
                         p.name[p.name.size() - pass.size() - 1] == '/';
    if (p.name == pass || layered) ms += p.ms, found = true;
  }
  return found ? ms : -1;
}

}  // namespace

std::vector<EffectRow> scene_effects(const Scene& scene, const Outputs& outputs) {
  const Effects& e = scene.effects;
  static const char* const kShading[] = {"none", "lambert", "phong"};
  std::vector<EffectRow> rows;
  rows.push_back({"shading", e.shading != Shading::none,
                  "SHADING=" + std::to_string(int(e.shading)) + " (" + kShading[int(e.shading)] + ")", ""});
  if (!scene.objects.empty()) {
    rows.push_back({"texture", e.texture, define("TEXTURE", e.texture) + " (objects' albedo maps)", ""});
    rows.push_back(
        {"occlusion", e.occlusion,
         define("OCCLUSION", e.occlusion) + (e.occlusion ? " (ambient light x baked occlusion)" : ""), ""});
    // The objects' tiers below the 3-view: picked by the selection pass every path runs.
    const LevelOfDetail& lod = scene.lod;
    const bool tiers = lod.splat_below > 0 || lod.billboard_below > 0;
    rows.push_back(
        {"object tiers", tiers,
         tiers ? strprintf("splat below %g, billboard below %g %s", lod.splat_below, lod.billboard_below,
                           lod.metric == LodMetric::weight ? "(LOD weight)" : "px")
               : "every instance 3-view",
         ""});
    const float band = objects_fade_band(scene);
    rows.push_back(
        {"crossfade", band > 0,
         define("CROSSFADE", band > 0) + (band > 0 ? strprintf(" (3-view to billboard over %g to %g)",
                                                               lod.billboard_below * (1 - 0.5 * band),
                                                               lod.billboard_below * (1 + 0.5 * band))
                                                   : ""),
         ""});
  }
  if (scene.crowd) {
    const CrowdSpec& c = *scene.crowd;
    rows.push_back({"tint", c.color, define("TINT", c.color) + " (crowd.color)", ""});
    rows.push_back({"scale", c.scaled(),
                    define("CROWD_SCALE", c.scaled()) +
                        (c.scaled() ? strprintf(" (crowd.scale [%g, %g])", c.scale[0], c.scale[1]) : ""),
                    ""});
    const float band = crowd_fade_band(scene);
    rows.push_back(
        {"crowd crossfade", band > 0,
         define("CROSSFADE", band > 0) +
             (band > 0 ? strprintf(" (geometry to billboard over %g to %g times the geometry bound)",
                                   1 - 0.5 * band, 1 + 0.5 * band)
                       : ""),
         ""});
  }
  const Outputs& o = outputs;
  rows.push_back({"output depth", o.depth, define("OUT_DEPTH", o.depth), ""});
  rows.push_back({"output normal", o.normal, define("OUT_NORMAL", o.normal), ""});
  rows.push_back({"output instance_id", o.instance_id, define("OUT_INSTANCE", o.instance_id), ""});
  if (!scene.objects.empty())
    rows.push_back({"output iterations", o.iterations, define("OUT_ITERATIONS", o.iterations), ""});
  rows.push_back({"output lod", o.lod, o.lod ? "each pixel's tier, from its id" : "no pass", "lod output"});
  return rows;
}

void print_effects(std::ostream& out, const std::vector<EffectRow>& rows, const PassTimes& medians) {
  out << "effects     on or off, the variant or pass each selects, its own pass's median ms:\n";
  int name_width = 0, select_width = 0;
  for (const EffectRow& row : rows)
    name_width = std::max(name_width, int(row.name.size())),
    select_width = std::max(select_width, int(row.selects.size()));
  for (const EffectRow& row : rows) {
    const double ms = row.on && !row.pass.empty() ? own_pass_ms(medians, row.pass) : -1;
    const std::string time = ms >= 0 ? strprintf("%s %9.3f", row.pass.c_str(), ms) : "-";
    out << strprintf("  %-*s %-3s  %-*s  %s\n", name_width, row.name.c_str(), row.on ? "on" : "off",
                     select_width, row.selects.c_str(), time.c_str());
  }
}

}  // namespace triview
