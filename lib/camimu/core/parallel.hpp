// Deterministic data parallelism for independent work items: [0, n) is cut into `threads`
// contiguous chunks, chunk c runs fn(c, begin, end) on its own thread (chunk 0 on the caller's),
// and the first exception thrown by any chunk is rethrown after all have joined. Results written
// per item or per chunk and merged in chunk order are identical for any thread count. Every
// chunk logs at the caller's level (log::carry).
#pragma once
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

#include "camimu/core/log.hpp"

namespace camimu {

// Threads worth using for `n` items with at least `min_per_thread` each (1 when not worth it).
inline int useful_threads(int requested, size_t n, size_t min_per_thread = 2048) {
  const size_t by_size = std::max<size_t>(1, n / std::max<size_t>(1, min_per_thread));
  return static_cast<int>(std::max<size_t>(1, std::min<size_t>(static_cast<size_t>(std::max(1, requested)), by_size)));
}

template <typename Fn>
void parallel_chunks(size_t n, int threads, const Fn& fn) {
  const size_t t = static_cast<size_t>(std::max(1, threads));
  std::vector<std::exception_ptr> errors(t);
  auto run = log::carry([&](size_t c) {
    try {
      fn(c, n * c / t, n * (c + 1) / t);
    } catch (...) {
      errors[c] = std::current_exception();
    }
  });
  std::vector<std::thread> pool;
  for (size_t c = 1; c < t; ++c) pool.emplace_back(run, c);
  run(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace camimu
