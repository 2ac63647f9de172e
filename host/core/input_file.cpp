#include "host/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "host/core/errors.hpp"

namespace triview {
namespace {

// Opens without blocking (a FIFO would wait for a writer) and checks what was opened, not
// what the name pointed to a moment before.
class InputFd {
 public:
  InputFd(const std::filesystem::path& path, std::uint64_t max_bytes) : file_(path.string()) {
    fd_ = ::open(file_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
      const int error = errno;
      throw InputError(file_ + ": cannot read (" +
                       (error == ENOENT ? std::string("missing") : std::string(std::strerror(error))) + ")");
    }
    struct stat info {};
    if (::fstat(fd_, &info) != 0) fail(std::string("cannot read (") + std::strerror(errno) + ")");
    if (S_ISDIR(info.st_mode)) fail("is a directory, not a file");
    if (!S_ISREG(info.st_mode)) fail("is not a regular file (a device, FIFO or socket is never read)");
    size_ = std::uint64_t(info.st_size);
    limit_ = max_bytes ? max_bytes : memory_budget();
    if (size_ > limit_)
      fail("is " + std::to_string(size_) + " bytes, more than the " + std::to_string(limit_) +
           " an input may have (the memory budget)");
  }
  ~InputFd() { ::close(fd_); }
  InputFd(const InputFd&) = delete;
  InputFd& operator=(const InputFd&) = delete;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }
  std::uint64_t size() const { return size_; }

  std::string read_all() const {
    std::string bytes(size_, '\0');
    std::size_t done = 0;
    for (;;) {
      if (done == bytes.size()) {
        // A file that grows while read: take more, up to the limit.
        if (bytes.size() >= limit_) {
          char probe;
          if (::read(fd_, &probe, 1) > 0)
            fail("grew past the " + std::to_string(limit_) + " bytes an input may have");
          break;
        }
        bytes.resize(std::min<std::uint64_t>(limit_, std::max<std::uint64_t>(4096, 2 * bytes.size())));
      }
      const ssize_t n = ::read(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(std::string("cannot read (") + std::strerror(errno) + ")");
      if (n == 0) break;
      done += std::size_t(n);
    }
    bytes.resize(done);
    return bytes;
  }

 private:
  std::string file_;
  int fd_ = -1;
  std::uint64_t size_ = 0, limit_ = 0;
};

}  // namespace

std::uint64_t check_input_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  return InputFd(path, max_bytes).size();
}

std::string read_input_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  return InputFd(path, max_bytes).read_all();
}

std::optional<std::uint64_t> parse_count(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::uint64_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    if (!multiply_fits(value, 10, value) || !add_fits(value, std::uint64_t(c - '0'), value))
      return std::nullopt;
  }
  return value;
}

std::size_t json_nesting_depth(std::string_view text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

void check_json_nesting(std::string_view text, const std::string& file) {
  if (json_nesting_depth(text) > kMaxJsonNesting)
    throw InputError(file + ": JSON nested deeper than " + std::to_string(kMaxJsonNesting) + " levels");
}

}  // namespace triview
