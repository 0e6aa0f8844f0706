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
// 512: a thread's start and join cost 25-30 us here, 512 items of the step-2 loops (the
// lightest that use the default) take 150 us or more. Against 2048 (which left MH_01's 3 630
// intervals on one thread), over the 26 shared cases (tools/any_rig/cases.py: EuRoC ground truth,
// VIO and keyframes, TUM-VI, the phones, the simulations) the total wall time was 0.94x with no
// case slower beyond run-to-run noise (+-3 %), MH_01 0.915x; 256 gained nothing more.
inline int useful_threads(int requested, size_t n, size_t min_per_thread = 512) {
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
