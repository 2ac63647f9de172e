#pragma once
// Built OpenCL programs, keyed by what determines the binary: the fully expanded source, the
// build options and the device. Build options are how a scene gets a kernel compiled with only
// the effects it asks for, so one process may hold many variants of one file side by side.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "host/cl/cl.hpp"
#include "host/core/errors.hpp"

namespace triview {

// A canonical set of `-D` definitions and flags: the same set gives the same string (and so
// the same cache entry) whatever order it was written in.
class BuildOptions {
 public:
  BuildOptions& define(const std::string& name, long long value);
  BuildOptions& define(const std::string& name);  // -DNAME
  BuildOptions& flag(const std::string& flag);    // e.g. -cl-fast-relaxed-math
  std::string str() const;                        // always starts with -cl-std=CL1.2

 private:
  std::map<std::string, std::string> defines_;
  std::vector<std::string> flags_;
};

// A kernel that failed to compile; what() holds the file, the options and the build log.
class KernelBuildError : public RuntimeError {
 public:
  KernelBuildError(const std::string& what, std::string log) : RuntimeError(what), log_(std::move(log)) {}
  const std::string& log() const { return log_; }

 private:
  std::string log_;
};

class ProgramCache {
 public:
  struct Key {
    std::uint64_t source_hash;
    std::string options;
    std::string device;  // platform, device and driver identity
    auto operator<=>(const Key&) const = default;
  };
  struct Counters {
    int hits = 0;
    int builds = 0;
  };

  // The program for `source_name` (a file in kernels/) built for `device` with `options`.
  cl::Program get(const cl::Context& context, const cl::Device& device, const std::string& source_name,
                  const BuildOptions& options);
  Counters counters() const;

 private:
  mutable std::mutex mutex_;
  std::map<Key, cl::Program> programs_;
  Counters counters_;
};

// 64-bit FNV-1a: stable across runs and machines, which std::hash is not.
std::uint64_t fnv1a64(const std::string& text, std::uint64_t seed = 14695981039346656037ull);

}  // namespace triview
