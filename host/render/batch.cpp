#include "host/render/batch.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <regex>

#include "host/core/errors.hpp"

namespace triview {
namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void note_signal(int signal) { g_signal = signal; }

// Handlers that only note the signal, for the guard's lifetime.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction action {};
    action.sa_handler = note_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

int parse_int(const std::string& text, const std::string& flag, const std::string& spec) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(flag + ": '" + spec + "' is not a valid spec (" +
                     (flag == "--frames" ? "A-B or A, whole numbers from 0" : "i/n with 0 <= i < n") + ")");
  return std::stoi(text);
}

const std::regex& conversion() {
  static const std::regex r("%(0?[1-9][0-9]?)?d");
  return r;
}

}  // namespace

FrameRange parse_frame_range(const std::string& spec) {
  const std::size_t dash = spec.find('-');
  FrameRange r;
  r.first = parse_int(spec.substr(0, dash), "--frames", spec);
  r.last = dash == std::string::npos ? r.first : parse_int(spec.substr(dash + 1), "--frames", spec);
  if (r.last < r.first) throw InputError("--frames: '" + spec + "': the last frame comes before the first");
  return r;
}

Shard parse_shard(const std::string& spec) {
  const std::size_t slash = spec.find('/');
  if (slash == std::string::npos) parse_int("", "--shard", spec);
  Shard s;
  s.index = parse_int(spec.substr(0, slash), "--shard", spec);
  s.count = parse_int(spec.substr(slash + 1), "--shard", spec);
  if (s.count < 1 || s.index >= s.count) throw InputError("--shard: '" + spec + "': needs 0 <= i < n");
  return s;
}

void check_frame_pattern(const std::string& pattern) {
  std::string rest = pattern;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i)
    if (pattern[i] == '%') {
      std::smatch m;
      const std::string tail = pattern.substr(i);
      if (!std::regex_search(tail, m, conversion(), std::regex_constants::match_continuous))
        throw InputError("-o: '" + pattern +
                         "': with --frames the name needs one %d or %04d-style number and no "
                         "other % (found '" +
                         tail.substr(0, 2) + "')");
      ++conversions;
      i += m.length() - 1;
    }
  if (conversions != 1)
    throw InputError("-o: '" + pattern +
                     "': with --frames the name needs exactly one %d or %04d-style number, got " +
                     std::to_string(conversions));
}

std::filesystem::path frame_path(const std::string& pattern, int frame) {
  std::smatch m;
  std::regex_search(pattern, m, conversion());
  char number[32];
  std::snprintf(number, sizeof number, ("%" + m[1].str() + "d").c_str(), frame);
  return std::filesystem::path(m.prefix().str() + number + m.suffix().str());
}

std::vector<int> shard_frames(FrameRange range, Shard shard) {
  const long long length = static_cast<long long>(range.last) - range.first + 1;
  const long long begin = range.first + length * shard.index / shard.count;
  const long long end = range.first + length * (shard.index + 1) / shard.count;
  std::vector<int> frames;
  for (long long f = begin; f < end; ++f) frames.push_back(int(f));
  return frames;
}

BatchReport run_batch(const BatchOptions& options, const std::function<Framebuffer(int)>& render) {
  check_frame_pattern(options.pattern);
  const std::vector<int> frames = shard_frames(options.range, options.shard);
  BatchReport report;
  SignalGuard guard;
  const auto start = std::chrono::steady_clock::now();
  auto show = [&](std::size_t done) {
    if (!options.progress) return;
    constexpr int width = 30;
    const double fraction = frames.empty() ? 1.0 : double(done) / double(frames.size());
    const int filled = int(fraction * width);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r[%s%s] %zu/%zu frames, %.1f s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, frames.size(), seconds);
    std::fflush(stderr);
  };
  for (std::size_t k = 0; k < frames.size(); ++k) {
    show(k);
    if (g_signal) break;
    const std::filesystem::path path = frame_path(options.pattern, frames[k]);
    if (!options.overwrite && std::filesystem::exists(path)) {
      ++report.skipped;
      continue;
    }
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    const Framebuffer frame = render(frames[k]);
    if (g_signal) break;  // the frame in hand is dropped: nothing was written under its name
    write_framebuffer(path, frame);
    ++report.rendered;
  }
  if (g_signal) {
    report.interrupted = true;
    report.signal = g_signal;
  } else {
    show(frames.size());
  }
  if (options.progress) std::fprintf(stderr, "\n");
  return report;
}

}  // namespace triview
