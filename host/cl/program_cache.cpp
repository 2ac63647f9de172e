#include "host/cl/program_cache.hpp"

#include <algorithm>

#include "host/cl/cl_error.hpp"
#include "host/cl/kernel_source.hpp"

namespace triview {

BuildOptions& BuildOptions::define(const std::string& name, long long value) {
  defines_[name] = "=" + std::to_string(value);
  return *this;
}

BuildOptions& BuildOptions::define(const std::string& name) {
  defines_[name] = "";
  return *this;
}

BuildOptions& BuildOptions::flag(const std::string& flag) {
  if (std::ranges::find(flags_, flag) == flags_.end()) {
    flags_.push_back(flag);
    std::ranges::sort(flags_);
  }
  return *this;
}

std::string BuildOptions::str() const {
  std::string out = "-cl-std=CL1.2";
  for (const auto& [name, value] : defines_) out += " -D" + name + value;
  for (const std::string& flag : flags_) out += " " + flag;
  return out;
}

std::uint64_t fnv1a64(const std::string& text, std::uint64_t seed) {
  std::uint64_t hash = seed;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

cl::Program ProgramCache::get(const cl::Context& context, const cl::Device& device,
                              const std::string& source_name, const BuildOptions& options) {
  const std::string source = kernel_source(source_name);
  const cl::Platform platform(device.getInfo<CL_DEVICE_PLATFORM>());
  Key key{fnv1a64(source), options.str(),
          platform.getInfo<CL_PLATFORM_NAME>() + "|" + platform.getInfo<CL_PLATFORM_VERSION>() + "|" +
              device.getInfo<CL_DEVICE_NAME>() + "|" + device.getInfo<CL_DRIVER_VERSION>()};
  {
    std::lock_guard lock(mutex_);
    if (auto found = programs_.find(key); found != programs_.end()) {
      ++counters_.hits;
      return found->second;
    }
  }
  cl::Program program(context, source);
  try {
    program.build(std::vector<cl::Device>{device}, key.options.c_str());
  } catch (const cl::Error& error) {
    std::string log;
    try {
      log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device);
    } catch (const cl::Error&) {
      log = "(the driver gave no build log)";
    }
    throw KernelBuildError(
        "building kernels/" + source_name + " with '" + key.options + "': " + describe(error) + "\n" + log,
        log);
  }
  std::lock_guard lock(mutex_);
  ++counters_.builds;
  return programs_.emplace(std::move(key), program).first->second;
}

ProgramCache::Counters ProgramCache::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace triview
