// Deterministic data parallelism for independent work items: [0, n) is cut into `threads`
// contiguous chunks, each chunk c runs fn(c, begin, end) once, and the first exception thrown by
// any chunk is rethrown after all have run. Results written per item or per chunk and merged in
// chunk order are identical for any thread count. Every chunk logs at the caller's level
// (log::carry).
//
// The chunks run on the calling thread and on the workers of the thread's WorkerPool (a run
// installs one, pipeline/run_job.cpp), or, without a pool, on threads started for the call. With
// a pool, the caller and each worker that wakes take the next chunk nobody has taken, until none
// is left: a chunk never waits for a worker that is busy elsewhere (the length check's chunks
// and the finalise stage's share one worker), and a chunk that itself runs parallel_chunks
// cannot deadlock the pool.
#pragma once
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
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

// Threads that live as long as the pool and run the tasks posted to them, in order. A run
// owns one (no process-wide pool: batch jobs each have their own); WorkerPool::Use makes it the
// pool of the calling thread, and carry() hands it on to the threads that thread starts.
class WorkerPool {
 public:
  explicit WorkerPool(int workers);
  ~WorkerPool();  // runs the tasks still queued, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int workers() const { return static_cast<int>(threads_.size()); }
  void post(std::function<void()> task);

  // The pool of the calling thread (null: none installed).
  static WorkerPool* current();
  // `pool` (may be null) is the calling thread's for the scope's life; the previous one after.
  class Use {
   public:
    explicit Use(WorkerPool* pool);
    ~Use();
    Use(const Use&) = delete;
    Use& operator=(const Use&) = delete;

   private:
    WorkerPool* saved_;
  };

 private:
  void work();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

// fn wrapped to run with the calling thread's log level and worker pool on whichever thread
// calls it (what std::async tasks and started threads of a run use).
template <typename Fn>
auto carry(Fn fn) {
  return log::carry([pool = WorkerPool::current(), fn = std::move(fn)](auto&&... args) mutable -> decltype(auto) {
    const WorkerPool::Use use(pool);
    return fn(std::forward<decltype(args)>(args)...);
  });
}

namespace detail {
// Runs run(0) .. run(count - 1), each once, on the caller and up to count - 1 of the pool's
// workers (each takes the next chunk left); returns when all have run. run must not throw.
void run_chunks(WorkerPool& pool, size_t count, const std::function<void(size_t)>& run);
}  // namespace detail

template <typename Fn>
void parallel_chunks(size_t n, int threads, const Fn& fn) {
  const size_t t = static_cast<size_t>(std::max(1, threads));
  std::vector<std::exception_ptr> errors(t);
  auto run = carry([&](size_t c) {
    try {
      fn(c, n * c / t, n * (c + 1) / t);
    } catch (...) {
      errors[c] = std::current_exception();
    }
  });
  if (WorkerPool* pool = WorkerPool::current(); t > 1 && pool && pool->workers() > 0) {
    detail::run_chunks(*pool, t, std::function<void(size_t)>(run));
  } else {
    std::vector<std::thread> started;
    for (size_t c = 1; c < t; ++c) started.emplace_back(run, c);
    run(0);
    for (std::thread& th : started) th.join();
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace camimu
