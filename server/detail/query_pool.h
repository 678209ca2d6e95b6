// SPDX-License-Identifier: MIT
// Persistent low-priority threads that run queries, so a query costs no thread start.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rkg::server::detail {

/// Runs tasks on threads that it starts on demand (up to `maxThreads`) and keeps idle for the
/// next task. Each thread sets its niceness to `nice` once. A task must not throw.
class QueryPool {
 public:
  QueryPool(int maxThreads, int nice) : maxThreads_(maxThreads < 1 ? 1 : maxThreads), nice_(nice) {}
  ~QueryPool() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  QueryPool(const QueryPool&) = delete;
  QueryPool& operator=(const QueryPool&) = delete;

  /// Queues `task`; an idle thread takes it, or a new one while fewer than maxThreads exist
  /// (beyond, the task waits for a thread: callers bound concurrency themselves).
  void post(std::function<void()> task) {
    std::unique_lock lock(mu_);
    tasks_.push_back(std::move(task));
    if (idle_ < static_cast<int>(tasks_.size()) && static_cast<int>(threads_.size()) < maxThreads_)
      threads_.emplace_back([this] { loop(); });
    lock.unlock();
    cv_.notify_one();
  }

 private:
  void loop() {
    setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), nice_);
    std::unique_lock lock(mu_);
    for (;;) {
      ++idle_;
      cv_.wait(lock, [&] { return stop_ || !tasks_.empty(); });
      --idle_;
      if (tasks_.empty()) return;  // stopping
      auto task = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      task();
      lock.lock();
    }
  }

  const int maxThreads_;
  const int nice_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  int idle_ = 0;
  bool stop_ = false;
};

}  // namespace rkg::server::detail
