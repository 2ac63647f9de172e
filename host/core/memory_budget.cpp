#include "host/core/memory_budget.hpp"

#include <atomic>

#include "host/core/errors.hpp"

namespace triview {
namespace {

std::atomic<std::uint64_t> g_budget{kDefaultMemoryBudget};

std::string mebibytes(std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; }

}  // namespace

std::uint64_t memory_budget() { return g_budget.load(std::memory_order_relaxed); }
void set_memory_budget(std::uint64_t bytes) { g_budget.store(bytes, std::memory_order_relaxed); }

std::uint64_t check_budget(std::uint64_t count, std::uint64_t bytes_each, const std::string& what) {
  std::uint64_t bytes = 0;
  const std::uint64_t budget = memory_budget();
  if (!multiply_fits(count, bytes_each, bytes) || bytes > budget)
    throw InputError(what + ": " + std::to_string(count) + " elements of " + std::to_string(bytes_each) +
                     " bytes exceed the memory budget of " + mebibytes(budget));
  return bytes;
}

}  // namespace triview
