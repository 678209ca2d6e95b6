// SPDX-License-Identifier: MIT
// Persistent low-priority threads that run queries, so a query costs no thread start; at most
// as many run at once as the pool has threads (the rest wait in order). A caller may run a
// query on its own thread instead when a slot is free and nobody waits.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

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

  /// Runs `task` on the calling thread, at the caller's priority, when fewer than maxThreads
  /// tasks run (here and on the pool), fewer than `maxHere` run on callers' threads and no
  /// task waits; false (and nothing run) otherwise. The run holds a pool slot, so a queued
  /// task starts only once it has ended.
  template <class Task>
  bool tryRunHere(int maxHere, Task&& task) {
    {
      std::lock_guard lock(mu_);
      if (!tasks_.empty() || busy_ >= maxThreads_ || here_ >= maxHere) return false;
      ++busy_;
      ++here_;
    }
    struct Release {
      QueryPool& pool;
      ~Release() {
        std::lock_guard lock(pool.mu_);
        --pool.busy_;
        --pool.here_;
        if (!pool.tasks_.empty()) pool.cv_.notify_one();
      }
    } release{*this};
    task();
    return true;
  }

  /// Queues `task`; an idle thread takes it once a slot is free, or a new thread while fewer
  /// than maxThreads exist (beyond, the task waits: callers bound concurrency themselves).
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
      cv_.wait(lock, [&] { return stop_ || (!tasks_.empty() && busy_ < maxThreads_); });
      --idle_;
      if (tasks_.empty()) return;  // stopping
      auto task = std::move(tasks_.front());
      tasks_.pop_front();
      ++busy_;
      lock.unlock();
      task();
      lock.lock();
      --busy_;
      // A task that waited for this slot while callers' runs held the others.
      if (!tasks_.empty()) cv_.notify_one();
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
  int busy_ = 0;  ///< tasks running, on pool threads and on callers' (tryRunHere)
  int here_ = 0;  ///< of those, on callers' threads
  bool stop_ = false;
};

}  // namespace rkg::server::detail
