#include "host/render/batch.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <regex>
#include <system_error>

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
  if (!std::regex_search(pattern, m, conversion())) check_frame_pattern(pattern);
  // printf's %d and %0Nd: the digits (a '-' first), padded to the width with zeros after the
  // sign, or with spaces before it when there is no 0 flag.
  const std::string flags = m[1].str();
  const bool zeros = !flags.empty() && flags[0] == '0';
  const std::size_t width = flags.empty() ? 0 : std::size_t(std::stoi(zeros ? flags.substr(1) : flags));
  const long long value = frame;
  const std::string digits = std::to_string(value < 0 ? -value : value);
  const std::size_t length = digits.size() + (value < 0 ? 1 : 0);
  const std::string pad = length < width ? std::string(width - length, zeros ? '0' : ' ') : "";
  const std::string sign = value < 0 ? "-" : "";
  const std::string number = zeros ? sign + pad + digits : pad + sign + digits;
  return std::filesystem::path(m.prefix().str() + number + m.suffix().str());
}

FrameSpan shard_frames(FrameRange range, Shard shard) {
  const long long length = static_cast<long long>(range.last) - range.first + 1;
  return FrameSpan{range.first + length * shard.index / shard.count,
                   range.first + length * (shard.index + 1) / shard.count};
}

int remove_frame_leftovers(const std::string& pattern, FrameSpan span) {
  std::smatch m;
  if (!std::regex_search(pattern, m, conversion()) || span.size() <= 0) return 0;
  const std::filesystem::path probe = frame_path(pattern, int(span.begin));
  // Only a number in the file name is matched (a number in a directory name is left to the
  // user): the directory is the same for every frame.
  const std::filesystem::path dir = probe.parent_path();
  if (frame_path(pattern, int(span.end - 1)).parent_path() != dir) return 0;
  std::error_code error;
  std::filesystem::directory_iterator entries(dir.empty() ? std::filesystem::path(".") : dir, error);
  if (error) return 0;
  static const std::regex temporary(R"(\.(.*)\.tmp-[0-9]+(\.[^.]*)?)");
  int removed = 0;
  for (const std::filesystem::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    std::smatch t;
    if (!std::regex_match(name, t, temporary)) continue;
    // The frame whose name this temporary stands for: its stem and extension back together,
    // then the number read out of the pattern's place and checked by formatting it again.
    const std::string target = t[1].str() + t[2].str();
    const std::string prefix = std::filesystem::path(m.prefix().str()).filename().string();
    const std::string suffix = m.suffix().str();
    if (target.size() <= prefix.size() + suffix.size() || target.compare(0, prefix.size(), prefix) != 0 ||
        target.compare(target.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    std::string number = target.substr(prefix.size(), target.size() - prefix.size() - suffix.size());
    const std::size_t first = number.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    const std::string digits = number.substr(first);
    if (digits.size() > 10 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long long frame = std::stoll(digits);
    if (frame < span.begin || frame >= span.end) continue;
    if (frame_path(pattern, int(frame)).filename().string() != target) continue;
    if (std::filesystem::remove(entry.path(), error)) ++removed;
  }
  return removed;
}

BatchReport run_batch(const BatchOptions& options, const std::function<Framebuffer(int)>& render) {
  check_frame_pattern(options.pattern);
  const FrameSpan frames = shard_frames(options.range, options.shard);
  BatchReport report;
  report.leftovers_removed = remove_frame_leftovers(options.pattern, frames);
  SignalGuard guard;
  const auto start = std::chrono::steady_clock::now();
  auto show = [&](long long done) {
    if (!options.progress) return;
    constexpr int width = 30;
    const double fraction = frames.size() <= 0 ? 1.0 : double(done) / double(frames.size());
    const int filled = int(fraction * width);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r[%s%s] %lld/%lld frames, %.1f s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, frames.size(), seconds);
    std::fflush(stderr);
  };
  for (long long k = 0; k < frames.size(); ++k) {
    const int frame = int(frames.begin + k);
    show(k);
    if (g_signal) break;
    const std::filesystem::path path = frame_path(options.pattern, frame);
    if (!options.overwrite && std::filesystem::exists(path)) {
      ++report.skipped;
      continue;
    }
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    const Framebuffer image = render(frame);
    if (g_signal) break;  // the frame in hand is dropped: nothing was written under its name
    write_framebuffer(path, image);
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
