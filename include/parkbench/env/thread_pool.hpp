#pragma once
// A small fork-join thread pool for stepping environments in parallel (VectorEnv).
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace parkbench {

//! Runs `body(i)` for i in [0, n) on `num_threads` threads (the calling thread is one of them)
//! and returns when all are done. Workers sleep on a condition variable between jobs, so the
//! per-job cost is one wake-up, not a thread start; a job allocates nothing. With
//! num_threads = 1 every job runs inline on the caller, with no synchronisation at all.
//!
//! Indices are handed out dynamically (an atomic counter), so which thread runs which index
//! varies from run to run: bodies must only touch state owned by their index.
class ThreadPool {
public:
  //! `num_threads` >= 1 is the total, caller included; throws parkbench::Error otherwise.
  explicit ThreadPool(int num_threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  //! Calls body(i) for every i in [0, n); `body` must outlive the call (it is not copied). If
  //! bodies throw, the first exception is rethrown here after all indices have finished.
  template <class Body>
  void parallel_for(int n, Body& body) {
    run(
        n, [](void* context, int i) { (*static_cast<Body*>(context))(i); }, &body);
  }

  //! Type-erased form of parallel_for: fn(context, i).
  void run(int n, void (*fn)(void*, int), void* context);

private:
  void worker_loop();
  void drain();  // runs indices of the current job until none is left

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  bool stop_{false};
  unsigned long long generation_{0};  // incremented once per job; workers wait for a change
  int busy_workers_{0};               // workers still inside the current job
  // The current job (written under mutex_ before generation_ changes).
  void (*fn_)(void*, int){nullptr};
  void* context_{nullptr};
  int n_{0};
  std::atomic<int> next_{0};
  std::exception_ptr error_;
  std::mutex error_mutex_;
};

}  // namespace parkbench
