#pragma once
#include <cstdint>
#include <string>

namespace triview {

// "208 MiB": byte counts in messages, rounded up so a limit is never understated.
inline std::string mebibytes(std::uint64_t bytes) {
  return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB";
}

}  // namespace triview
