#pragma once
// The memory one input may make the program take. Every count read from a file (vertices,
// texels, instances, bytes) is checked against the bytes present and against this budget
// before anything is allocated for it, so a hostile header is refused instead of committing
// gigabytes or ending in std::bad_alloc.
#include <cstdint>
#include <string>

namespace triview {

inline constexpr std::uint64_t kDefaultMemoryBudget = std::uint64_t(4) << 30;  // 4 GiB

// The budget in bytes: kDefaultMemoryBudget until set_memory_budget changes it.
std::uint64_t memory_budget();
void set_memory_budget(std::uint64_t bytes);

// `count` elements of `bytes_each` bytes, or InputError "<what>: N elements of B bytes (X MiB)
// exceed the memory budget of Y MiB" when they would not fit it (an overflowing product
// never fits). Returns count * bytes_each.
std::uint64_t check_budget(std::uint64_t count, std::uint64_t bytes_each, const std::string& what);

// a + b and a * b, or false when the result does not fit 64 bits.
inline bool add_fits(std::uint64_t a, std::uint64_t b, std::uint64_t& sum) {
  return !__builtin_add_overflow(a, b, &sum);
}
inline bool multiply_fits(std::uint64_t a, std::uint64_t b, std::uint64_t& product) {
  return !__builtin_mul_overflow(a, b, &product);
}

}  // namespace triview
