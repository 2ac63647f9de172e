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

// "A-B" or "A" with 0 <= A <= B; "i/n" with 0 <= i < n. InputError naming the flag otherwise;
// an empty spec is an error too (a `--frames ""` given is not a `--frames` left out).
FrameRange parse_frame_range(const std::string& spec);
Shard parse_shard(const std::string& spec);
// The pattern must hold exactly one printf integer conversion (%d or %0Nd, N up to 99).
void check_frame_pattern(const std::string& pattern);
// The pattern with its conversion replaced by the frame number, padded as printf would: built
// as a string of whatever length, so no width truncates it and every frame has its own name.
std::filesystem::path frame_path(const std::string& pattern, int frame);

// Frames [begin, end): iterated, never listed, so a range of a billion frames costs nothing.
struct FrameSpan {
  long long begin = 0, end = 0;
  long long size() const { return end - begin; }
};
// Shard i of n gets frames [first + len i / n, first + len (i + 1) / n).
FrameSpan shard_frames(FrameRange range, Shard shard);

// The temporaries a run killed outright (SIGKILL, a lost node) left for frames of `span`:
// AtomicOutput's hidden ".NAME.tmp-PID.EXT" beside each frame's NAME.EXT. Removed when the
// batch starts, so a resumed run leaves none behind; returns how many. Only names that a frame
// of `span` would have are touched, so other shards' files and the user's are left alone.
int remove_frame_leftovers(const std::string& pattern, FrameSpan span);

struct BatchOptions {
  FrameRange range;
  Shard shard;
  std::string pattern;
  bool overwrite = false;  // render frames that already exist
  bool progress = false;   // a progress bar on stderr
};
struct BatchReport {
  int rendered = 0, skipped = 0, leftovers_removed = 0;
  bool interrupted = false;
  int signal = 0;
};

// Renders each frame of the shard not yet on disk through `render`.
BatchReport run_batch(const BatchOptions& options, const std::function<Framebuffer(int)>& render);

}  // namespace triview
