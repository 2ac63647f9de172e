#include "host/cli/crowd_render_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "host/core/errors.hpp"
#include "host/core/median.hpp"
#include "host/render/crowd_renderer.hpp"

namespace triview {

std::optional<BatchOptions> batch_options(const RenderCommand& command) {
  if (command.frames.empty()) {
    if (!command.shard.empty()) throw InputError("--shard: needs --frames");
    return std::nullopt;
  }
  BatchOptions batch;
  batch.range = parse_frame_range(command.frames);
  if (!command.shard.empty()) batch.shard = parse_shard(command.shard);
  batch.pattern = command.output.string();
  check_frame_pattern(batch.pattern);
  batch.overwrite = command.overwrite;
  batch.progress = ::isatty(STDERR_FILENO);
  return batch;
}

int finish_batch(const BatchReport& report) {
  std::printf("%d frames rendered, %d already there%s\n", report.rendered, report.skipped,
              report.interrupted ? ", stopped by a signal" : "");
  return report.interrupted ? 128 + report.signal : kExitOk;
}

int run_crowd_render(ClContext& cl, const Scene& scene, const RenderCommand& command,
                     const std::optional<BatchOptions>& batch) {
  CrowdRenderer renderer(cl, scene, load_crowd_assets(*scene.crowd, scene.file.string()));
  if (batch) return finish_batch(run_batch(*batch, [&](int frame) { return renderer.render(frame); }));

  std::vector<CrowdPassTimes> times;
  Framebuffer frame = renderer.render(command.frame);
  if (command.stats)
    for (int f = 1; f <= command.repeat; ++f) {
      // The warm-up was the requested frame; the timed ones are the frames after it, each one
      // update pass on, then the requested frame is rendered again for the picture.
      CrowdPassTimes t;
      renderer.render_into(command.frame + f, frame, &t);
      times.push_back(t);
    }
  if (command.stats) renderer.render_into(command.frame, frame);
  write_framebuffer(command.output, frame);
  std::printf("wrote %s (%dx%d)\n", command.output.c_str(), frame.width, frame.height);
  if (!command.stats) return kExitOk;

  auto pick = [&](double CrowdPassTimes::*field) {
    std::vector<double> v;
    for (const CrowdPassTimes& t : times) v.push_back(t.*field);
    return median(v);
  };
  const CrowdSpec& crowd = renderer.crowd();
  const CrowdCounts counts = renderer.select();
  std::printf("variant     %s\n", renderer.variant().c_str());
  std::printf("crowd       %lld characters, %u impostors, %u geometry (%d triangles each), %lld culled\n",
              crowd.count, counts.impostors, counts.geometry,
              int(renderer.assets().poses.front().triangle_count()),
              crowd.count - counts.impostors - counts.geometry);
  std::printf(
      "memory      %.2f B per character over all per-character buffers (target 32); this frame's tile "
      "bins: %u entries of %u billboards, %.2f B per character\n",
      renderer.bytes_per_character(), renderer.bin_entries(), renderer.binned_billboards(),
      renderer.bin_bytes_per_character());
  std::printf("passes      median of %d frames after a warm-up, ms:\n", command.repeat);
  const bool two_tiers = crowd.tiers == 2;
  std::printf("  1 update      %8.3f%s\n", pick(&CrowdPassTimes::update_ms),
              crowd.updates() ? "" : "  (skipped)");
  std::printf("  2 LOD map     %8.3f%s\n", pick(&CrowdPassTimes::lod_ms), two_tiers ? "" : "  (skipped)");
  std::printf("  3 detail      %8.3f\n", pick(&CrowdPassTimes::detail_ms));
  std::printf("  4 expansion   %8.3f\n", pick(&CrowdPassTimes::expand_ms));
  std::printf("  5 billboards  %8.3f\n", pick(&CrowdPassTimes::billboards_ms));
  std::string geometry_note = two_tiers ? "" : "  (skipped)";
  if (renderer.geometry_batches() > 1)
    geometry_note = "  (" + std::to_string(renderer.geometry_batches()) +
                    " batches: the near vertices exceed the screen buffer)";
  std::printf("  6 geometry    %8.3f%s\n", pick(&CrowdPassTimes::geometry_ms), geometry_note.c_str());
  std::printf("    tiles       %8.3f\n", pick(&CrowdPassTimes::tiles_ms));
  std::printf("    read        %8.3f\n", pick(&CrowdPassTimes::read_ms));
  std::printf("    frame       %8.3f  (%.1f fps)\n", pick(&CrowdPassTimes::total_ms),
              1000 / pick(&CrowdPassTimes::total_ms));
  for (const std::string& s : renderer.skipped()) std::printf("skipped     %s\n", s.c_str());
  return kExitOk;
}

}  // namespace triview
