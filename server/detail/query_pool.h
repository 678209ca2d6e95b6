// SPDX-License-Identifier: MIT
// Persistent low-priority threads that run queries, so a query costs no thread start; at most
// as many run at once as the pool has threads (the rest wait in order). Beside them, a bounded
// number of short queries may run on their callers' threads.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rkg::server::detail {

/// Runs tasks on threads that it starts on demand (up to `maxThreads`) and keeps idle for the
/// next task; tasks beyond wait in order. Each thread lowers its priority once: SCHED_IDLE
/// (it runs only when no normal thread wants the CPU, and a waking writer or HTTP thread
/// preempts it at once, where a nice 19 thread keeps the CPU for the rest of its slice), and
/// the idle I/O class; `nice` as well, and alone where SCHED_IDLE is refused. A task must not
/// throw.
class QueryPool {
 public:
  QueryPool(int maxThreads, int nice, bool idlePolicy = true)
      : maxThreads_(maxThreads < 1 ? 1 : maxThreads), nice_(nice), idlePolicy_(idlePolicy) {}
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
    setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), nice_);
    if (idlePolicy_) {
      sched_param none{};
      pthread_setschedparam(pthread_self(), SCHED_IDLE, &none);
      // ioprio_set(IOPRIO_WHO_PROCESS, this thread, IOPRIO_CLASS_IDLE): no glibc wrapper.
      constexpr int kWhoProcess = 1, kClassIdle = 3, kClassShift = 13;
      syscall(SYS_ioprio_set, kWhoProcess, 0, kClassIdle << kClassShift);
    }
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
  const bool idlePolicy_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  int idle_ = 0;
  bool stop_ = false;
  std::atomic<int> here_{0};  ///< tasks running on callers' threads (tryRunHere)
};

}  // namespace rkg::server::detail
