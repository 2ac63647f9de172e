#include "host/core/atomic_file.hpp"

#include <unistd.h>

#include <string>
#include <system_error>

#include "host/core/errors.hpp"

namespace triview {

AtomicOutput::AtomicOutput(std::filesystem::path target) : target_(std::move(target)) {
  const std::string name =
      "." + target_.stem().string() + ".tmp-" + std::to_string(::getpid()) + target_.extension().string();
  temp_ = target_.parent_path() / name;
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicOutput::commit() {
  std::error_code error;
  std::filesystem::rename(temp_, target_, error);
  if (error) throw RuntimeError(target_.string() + ": cannot write: " + error.message());
  committed_ = true;
}

}  // namespace triview
