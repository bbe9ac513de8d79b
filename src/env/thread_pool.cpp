#include "parkbench/env/thread_pool.hpp"

#include "parkbench/core/error.hpp"

namespace parkbench {

ThreadPool::ThreadPool(int num_threads) {
  if (num_threads < 1)
    throw Error(detail::field_message("ThreadPool", "num_threads", num_threads, "must be >= 1"));
  workers_.reserve(static_cast<std::size_t>(num_threads - 1));
  for (int i = 1; i < num_threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& worker : workers_) worker.join();
}

void ThreadPool::drain() {
  for (int i = next_.fetch_add(1, std::memory_order_relaxed); i < n_;
       i = next_.fetch_add(1, std::memory_order_relaxed)) {
    try {
      fn_(context_, i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void ThreadPool::run(int n, void (*fn)(void*, int), void* context) {
  if (n <= 0) return;
  fn_ = fn;
  context_ = context;
  n_ = n;
  next_.store(0, std::memory_order_relaxed);
  error_ = nullptr;
  if (workers_.empty() || n == 1) {
    drain();
  } else {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_workers_ = static_cast<int>(workers_.size());
      ++generation_;
    }
    start_cv_.notify_all();
    drain();
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [this] { return busy_workers_ == 0; });
  }
  if (error_) {
    std::exception_ptr error = error_;
    error_ = nullptr;
    std::rethrow_exception(error);
  }
}

void ThreadPool::worker_loop() {
  unsigned long long seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    drain();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_workers_ == 0) done_cv_.notify_one();
    }
  }
}

}  // namespace parkbench
