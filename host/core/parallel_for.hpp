#pragma once
// Host loops whose iterations are independent, spread over the cores: iteration i runs
// body(i) exactly once, each on one thread, so what the body writes per i does not depend on
// the number of threads.
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace triview {

template <typename Body>
void parallel_for(std::size_t count, Body&& body, unsigned max_workers = 8) {
  const unsigned workers = std::max(1u, std::min(max_workers, std::thread::hardware_concurrency()));
  if (workers == 1 || count < 2) {
    for (std::size_t i = 0; i < count; ++i) body(i);
    return;
  }
  std::vector<std::thread> threads;
  for (unsigned w = 0; w < workers; ++w)
    threads.emplace_back([&, w] {
      for (std::size_t i = w; i < count; i += workers) body(i);
    });
  for (std::thread& t : threads) t.join();
}

}  // namespace triview
