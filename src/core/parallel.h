// A minimal static-schedule parallel loop (std::thread), for independent work items.
#pragma once
#include <cstddef>
#include <thread>
#include <vector>

namespace mhx {

/// \brief Calls fn(worker, i) for every i in [0, n), item i on worker i % workers. Runs inline
/// when there is one worker or fewer than `min_items` items. fn must not throw.
template <class Fn>
void parallel_for(std::size_t n, std::size_t workers, Fn fn, std::size_t min_items = 64) {
  if (workers <= 1 || n < min_items) {
    for (std::size_t i = 0; i < n; ++i) fn(std::size_t{0}, i);
    return;
  }
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < n; i += workers) fn(w, i);
    });
  for (auto& t : pool) t.join();
}

}  // namespace mhx
