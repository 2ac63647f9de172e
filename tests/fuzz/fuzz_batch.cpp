// The batch specs: --frames, --shard and the output pattern, split from one input at its
// first two newlines; a pattern that passes must give every frame of a span its own name.
#include <string>

#include "host/render/batch.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t a = text.find('\n'), b = a == std::string::npos ? a : text.find('\n', a + 1);
  const std::string frames = text.substr(0, a);
  const std::string shard =
      a == std::string::npos ? "" : text.substr(a + 1, b == std::string::npos ? b : b - a - 1);
  const std::string pattern = b == std::string::npos ? "" : text.substr(b + 1);
  triview::fuzz::refused_or_read([&] {
    const triview::FrameRange range = triview::parse_frame_range(frames);
    const triview::Shard part = shard.empty() ? triview::Shard{} : triview::parse_shard(shard);
    const triview::FrameSpan span = triview::shard_frames(range, part);
    if (span.begin < range.first || span.end > static_cast<long long>(range.last) + 1) __builtin_trap();
    triview::check_frame_pattern(pattern);
    if (span.size() >= 2 &&
        triview::frame_path(pattern, int(span.begin)) == triview::frame_path(pattern, int(span.begin + 1)))
      __builtin_trap();  // two frames, one name: one would be lost
  });
  return 0;
}
