#pragma once
// Shared by the fuzz targets: the input as a file (the readers take paths, and the libraries
// behind them open files themselves), and the one outcome every reader may have besides
// success, an InputError. Anything else (a crash, a sanitizer report, another exception, a
// hang) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "host/core/errors.hpp"
#include "host/core/memory_budget.hpp"

namespace triview::fuzz {

// A file of this process's own, under the system's temporary directory, with `extension`
// (readers choose the format by it). Rewritten for every input.
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size,
                                        const std::string& extension) {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("triview-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / ("input" + extension);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

// A budget that keeps a fuzzing process within libFuzzer's memory limit: what the budget is
// for, and the first thing a hostile header meets.
inline void fuzz_budget() { set_memory_budget(std::uint64_t(256) << 20); }

// Runs `read`; an InputError is the expected refusal, everything else propagates.
template <class Read>
void refused_or_read(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

}  // namespace triview::fuzz
