// SPDX-License-Identifier: MIT
// The one writer: a thread that owns write transactions and group-commits queued writes.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "storage/quad_store.h"

namespace rkg::server {

/// Thrown into the futures of writes submitted after stop().
class WriterStopped : public std::runtime_error {
 public:
  WriterStopped() : std::runtime_error("the store is shutting down") {}
};

/// Every write to the store goes through one WriterQueue (HTTP updates, Graph Store writes,
/// executor tick events). Writes that are queued together share one transaction and one
/// commit (group commit); each write is still all-or-nothing: when one throws, the batch is
/// rolled back and the others are replayed without it. So a write function must have no
/// effect outside its transaction that a replay would repeat harmfully.
class WriterQueue {
 public:
  /// A write: runs inside the batch's transaction and sees the effects of earlier writes.
  using Write = std::function<void(storage::WriteTxn&)>;

  struct Stats {
    std::uint64_t writes = 0;   ///< writes committed
    std::uint64_t failed = 0;   ///< writes that threw (and so had no effect)
    std::uint64_t commits = 0;  ///< transactions committed
    std::uint64_t replays = 0;  ///< batches replayed after a failing write
    std::uint64_t queued = 0;   ///< writes waiting now
  };

  /// Starts the writer thread. At most `maxBatch` writes share a commit.
  explicit WriterQueue(storage::QuadStore& store, int maxBatch = 64);
  /// Finishes every queued write, then stops (see stop()).
  ~WriterQueue();
  WriterQueue(const WriterQueue&) = delete;
  WriterQueue& operator=(const WriterQueue&) = delete;

  /// Queues a write. The future becomes ready once it is durable (committed) or failed; it
  /// then holds the write's exception, or a StorageError if the commit failed.
  std::future<void> submit(Write write);
  /// Runs a write and waits until it is durable, rethrowing its exception. When the writer
  /// is idle the write runs (and commits) on the calling thread: a lone client pays no
  /// thread hand-off. Otherwise it queues and shares the next group commit.
  void run(Write write);
  /// Refuses new writes (WriterStopped), commits what is queued and joins the thread.
  void stop();
  Stats stats() const;

 private:
  struct Item {
    Write write;
    std::promise<void> done;
  };
  void loop();
  void runBatch(std::deque<Item>& batch);
  /// After a batch: lets the writer thread take what queued meanwhile.
  void finishBatch();

  storage::QuadStore& store_;
  const int maxBatch_;
  mutable std::mutex mu_;
  std::condition_variable wake_;
  std::deque<Item> queue_;
  bool stopping_ = false;
  bool busy_ = false;  ///< a batch runs (on the writer thread or a caller of run())
  Stats stats_;
  std::thread thread_;
};

}  // namespace rkg::server
