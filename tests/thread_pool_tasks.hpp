#pragma once
// A task system on std::thread for the tests (issue 17, item 4): what a host with its own job system would hand
// the library. Workers and the calling thread claim one block at a time under a mutex, so the blocks of a run()
// land on the threads in an order that differs from run to run, and ThreadSanitizer sees every hand-over (the
// tests under TSan use it in place of oneTBB, whose uninstrumented synchronisation TSan cannot see).

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

#include "paintsph/core/task_system.hpp"

namespace test_support {

class thread_pool_tasks final : public paintsph::task_system {
 public:
  /// Starts `workers` threads beside the caller.
  explicit thread_pool_tasks(std::size_t workers) {
    threads_.reserve(workers);
    for (std::size_t w = 0; w < workers; ++w) threads_.emplace_back([this] { work_until_stopped(); });
  }
  ~thread_pool_tasks() override {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    work_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  thread_pool_tasks(const thread_pool_tasks&) = delete;
  thread_pool_tasks& operator=(const thread_pool_tasks&) = delete;

  [[nodiscard]] std::size_t worker_count() const noexcept override { return threads_.size() + 1; }

  void run(std::size_t count, paintsph::task_body body, void* context) override {
    const std::lock_guard one_run(run_mutex_);  // one run() at a time
    {
      const std::lock_guard lock(mutex_);
      body_ = body;
      context_ = context;
      count_ = count;
      next_ = 0;
      finished_ = 0;
    }
    work_.notify_all();
    while (claim_and_run()) {
    }
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return finished_ == count_; });
    count_ = 0;
  }

 private:
  // Runs one unclaimed block of the current run(); false when none is left.
  bool claim_and_run() {
    paintsph::task_body body = nullptr;
    void* context = nullptr;
    std::size_t block = 0;
    {
      const std::lock_guard lock(mutex_);
      if (next_ >= count_) return false;
      body = body_;
      context = context_;
      block = next_++;
    }
    body(context, block, block + 1);
    const std::lock_guard lock(mutex_);
    if (++finished_ == count_) done_.notify_all();
    return true;
  }

  void work_until_stopped() {
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        work_.wait(lock, [&] { return stop_ || next_ < count_; });
        if (stop_) return;
      }
      while (claim_and_run()) {
      }
    }
  }

  std::mutex run_mutex_, mutex_;
  std::condition_variable work_, done_;
  std::vector<std::thread> threads_;
  paintsph::task_body body_ = nullptr;
  void* context_ = nullptr;
  std::size_t count_ = 0, next_ = 0, finished_ = 0;
  bool stop_ = false;
};

}  // namespace test_support
