#include "camimu/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <memory>
#include <system_error>

namespace camimu {

namespace {
thread_local WorkerPool* t_pool = nullptr;
}  // namespace

WorkerPool::WorkerPool(int workers) {
  // Fewer workers when the system refuses a thread: the callers then run the chunks left. (The
  // reserve first: no allocation can throw once a thread runs.)
  threads_.reserve(static_cast<size_t>(std::max(0, workers)));
  for (int w = 0; w < workers; ++w) {
    try {
      threads_.emplace_back([this] { work(); });
    } catch (const std::system_error&) {
      break;
    }
  }
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::post(std::function<void()> task) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    tasks_.push_back(std::move(task));
  }
  wake_.notify_one();
}

void WorkerPool::work() {
  const Use use(this);  // a task's own parallel_chunks use this pool too
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping, and nothing left
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();
  }
}

WorkerPool* WorkerPool::current() { return t_pool; }

WorkerPool::Use::Use(WorkerPool* pool) : saved_(t_pool) { t_pool = pool; }
WorkerPool::Use::~Use() { t_pool = saved_; }

namespace detail {

namespace {
// The chunks of one call. A worker may wake after the call has returned (every chunk taken by
// others): it finds none left and touches only this state, which its task keeps alive. `run`,
// on the caller's stack, is called only for a chunk taken before the last one finished, while
// the caller still waits.
struct Chunks {
  std::atomic<size_t> next{0};
  size_t count = 0;
  const std::function<void(size_t)>* run = nullptr;
  std::mutex mutex;
  std::condition_variable finished;
  size_t done = 0;

  void take_and_run() {
    for (size_t c; (c = next.fetch_add(1)) < count;) {
      (*run)(c);
      const std::lock_guard<std::mutex> lock(mutex);
      if (++done == count) finished.notify_all();
    }
  }
};
}  // namespace

void run_chunks(WorkerPool& pool, size_t count, const std::function<void(size_t)>& run) {
  auto chunks = std::make_shared<Chunks>();
  chunks->count = count;
  chunks->run = &run;
  const size_t helpers = std::min(count - 1, static_cast<size_t>(pool.workers()));
  for (size_t h = 0; h < helpers; ++h) pool.post([chunks] { chunks->take_and_run(); });
  chunks->take_and_run();
  std::unique_lock<std::mutex> lock(chunks->mutex);
  chunks->finished.wait(lock, [&] { return chunks->done == chunks->count; });
}

}  // namespace detail

}  // namespace camimu
