// SPDX-License-Identifier: MIT
// Persistent low-priority threads that run queries, so a query costs no thread start; at most
// as many run at once as the pool has threads (the rest wait in order). Beside them, a bounded
// number of short queries may run on their callers' threads.
#pragma once

#include <pthread.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rkg::server::detail {

/// Runs tasks on threads that it starts on demand (up to `maxThreads`) and keeps idle for the
/// next task; tasks beyond wait in order. Each thread first runs `onStart` (rkgd puts it in
/// the query class there: server/thread_policy.h). A task must not throw.
class QueryPool {
 public:
  explicit QueryPool(int maxThreads, std::function<void()> onStart = {})
      : maxThreads_(maxThreads < 1 ? 1 : maxThreads), onStart_(std::move(onStart)) {}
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

  /// Runs `task` on the calling thread, at the caller's priority, unless `maxHere` tasks are
  /// running that way already (then false, and nothing run). For short tasks only: they pass
  /// the tasks waiting for a pool thread and take no pool slot.
  template <class Task>
  bool tryRunHere(int maxHere, Task&& task) {
    if (here_.fetch_add(1, std::memory_order_acquire) >= maxHere) {
      here_.fetch_sub(1, std::memory_order_release);
      return false;
    }
    struct Release {
      std::atomic<int>& here;
      ~Release() { here.fetch_sub(1, std::memory_order_release); }
    } release{here_};
    task();
    return true;
  }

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
    pthread_setname_np(pthread_self(), "rkg-query");
    if (onStart_) onStart_();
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
  const std::function<void()> onStart_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  int idle_ = 0;
  bool stop_ = false;
  std::atomic<int> here_{0};  ///< tasks running on callers' threads (tryRunHere)
};

}  // namespace rkg::server::detail
