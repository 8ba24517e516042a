// A minimal static-schedule parallel loop (std::thread), for independent work items.
#pragma once
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace mhx {

/// \brief Calls fn(worker, i) for every i in [0, n), item i on worker i % workers. Runs inline
/// when there is one worker or fewer than `min_items` items. When fn throws, the worker stops
/// and, once every worker is done, the exception of the lowest item that threw is rethrown to
/// the caller (the same one whatever the scheduling, since items are dealt out statically).
template <class Fn>
void parallel_for(std::size_t n, std::size_t workers, Fn fn, std::size_t min_items = 64) {
  if (workers <= 1 || n < min_items) {
    for (std::size_t i = 0; i < n; ++i) fn(std::size_t{0}, i);
    return;
  }
  std::vector<std::exception_ptr> failure(workers);
  std::vector<std::size_t> failed_item(workers, n);
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < n; i += workers) try {
          fn(w, i);
        } catch (...) {
          failure[w] = std::current_exception();
          failed_item[w] = i;
          return;
        }
    });
  for (auto& t : pool) t.join();
  std::size_t first = workers;
  for (std::size_t w = 0; w < workers; ++w)
    if (failure[w] && (first == workers || failed_item[w] < failed_item[first])) first = w;
  if (first < workers) std::rethrow_exception(failure[first]);
}

}  // namespace mhx
