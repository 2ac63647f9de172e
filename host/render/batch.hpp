#pragma once
// Batch rendering: `--frames A-B -o out/frame_%04d.png [--shard i/n]`. Frames are written
// atomically (a temporary name, then rename); frames already on disk are skipped, so a run
// that was stopped resumes; a shard takes one contiguous part of the range, so the union of
// the shards is exactly one run's files. SIGINT and SIGTERM finish or drop the frame in
// hand (never a partial file) and stop.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "host/core/framebuffer.hpp"

namespace triview {

struct FrameRange {
  int first = 0, last = 0;  // inclusive
};
struct Shard {
  int index = 0, count = 1;
};

// "A-B" or "A" with 0 <= A <= B; "i/n" with 0 <= i < n. InputError naming the flag otherwise.
FrameRange parse_frame_range(const std::string& spec);
Shard parse_shard(const std::string& spec);
// The pattern must hold exactly one printf integer conversion (%d or %0Nd).
void check_frame_pattern(const std::string& pattern);
std::filesystem::path frame_path(const std::string& pattern, int frame);
// Shard i of n gets frames [first + len i / n, first + len (i + 1) / n).
std::vector<int> shard_frames(FrameRange range, Shard shard);

struct BatchOptions {
  FrameRange range;
  Shard shard;
  std::string pattern;
  bool overwrite = false;  // render frames that already exist
  bool progress = false;   // a progress bar on stderr
};
struct BatchReport {
  int rendered = 0, skipped = 0;
  bool interrupted = false;
  int signal = 0;
};

// Renders each frame of the shard not yet on disk through `render`.
BatchReport run_batch(const BatchOptions& options, const std::function<Framebuffer(int)>& render);

}  // namespace triview
