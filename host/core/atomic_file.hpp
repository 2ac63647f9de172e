#pragma once
// Writing a file so that a reader never sees half of it: write under a temporary name in the
// same directory, then rename over the real name.
#include <filesystem>

namespace triview {

class AtomicOutput {
 public:
  // The temporary keeps the target's extension, so format-by-extension writers still work.
  explicit AtomicOutput(std::filesystem::path target);
  ~AtomicOutput();  // removes the temporary unless committed
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  void commit();  // throws RuntimeError if the rename fails

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace triview
