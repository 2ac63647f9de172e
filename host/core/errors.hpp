#pragma once
// The two kinds of failure the CLI distinguishes; each maps to one exit code (see main.cpp).
#include <stdexcept>
#include <string>

namespace triview {

// The user gave something we cannot accept: a bad file, field, size or flag. Exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The machine could not do what was asked: OpenCL, GL, device or I/O failures. Exit code 1.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitInput = 2;

}  // namespace triview
