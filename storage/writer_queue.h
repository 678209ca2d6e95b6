// SPDX-License-Identifier: MIT
// The store's one writer: a thread that owns write transactions and group-commits queued
// writes (HTTP updates, Graph Store writes and the executor's tick events alike).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "storage/error.h"  // WriterStopped
#include "storage/quad_store.h"

namespace rkg::storage {

/// How one transaction went, for the callers' measurements.
struct CommitInfo {
  std::uint64_t number = 0;  ///< 1, 2, ...: the queue's commits in order (0: none)
  std::size_t writes = 0;    ///< writes that share the transaction
  /// Before opening the transaction, once it was open, once committed.
  std::chrono::steady_clock::time_point start, opened, committed;
  /// Thread CPU seconds of opening the transaction and of COMMIT (the WAL write).
  double cpuBegin = 0, cpuCommit = 0;
};

/// Every write to a store goes through one WriterQueue. Writes queued together share one
/// transaction and one commit (group commit), in the order they were queued; each write is
/// still all-or-nothing: when one throws, the batch is rolled back and the others are
/// replayed without it. So a write function must have no effect outside its transaction that
/// a replay would repeat harmfully.
class WriterQueue {
 public:
  /// A write: runs inside the batch's transaction and sees the effects of earlier writes.
  using Write = std::function<void(WriteTxn&)>;
  /// Told, on the committing thread, that a write is durable (null) or failed (its
  /// exception, or the commit's). Keep it short: the next batch waits for it.
  using Done = std::function<void(std::exception_ptr error, const CommitInfo& commit)>;

  struct Stats {
    std::uint64_t writes = 0;   ///< writes committed
    std::uint64_t failed = 0;   ///< writes that threw (and so had no effect)
    std::uint64_t commits = 0;  ///< transactions committed
    std::uint64_t replays = 0;  ///< batches replayed after a failing write
    std::uint64_t queued = 0;   ///< writes waiting now
  };

  struct Options {
    /// At most this many writes share a commit.
    int maxBatch = 64;
    /// Once a write arrives at an idle writer, wait this long for more before committing (0:
    /// commit at once). Every commit rewrites each B-tree page it touches whole into the log;
    /// ticks a millisecond apart that share a commit share those pages.
    std::chrono::microseconds gather{0};
    /// The log gate (0: off). Readers that never pause keep SQLite from ever starting the
    /// write-ahead log over, so it grows with every commit and every reader's page look-up
    /// gets slower. Once the log holds this many bytes, snapshots taken through read() wait
    /// until the ones before them end; a thread of the queue then copies the log back (the
    /// tail holding the writer role) so that the next commit starts it over.
    std::uint64_t logCapBytes = 0;
    /// The longest the gate stays closed waiting for earlier snapshots to end; then it opens
    /// again and tries anew after `retryAfter`.
    std::chrono::milliseconds maxPause{2000};
    std::chrono::milliseconds retryAfter{200};
    /// The writer thread's SCHED_FIFO priority (0: the normal class). In the normal class a
    /// woken writer may wait for a CPU that runs a query until the scheduler's next tick (4 ms
    /// at 250 Hz, seen on 2 cores with queries at SCHED_IDLE); a real-time one takes it at once.
    int realtimePriority = 0;
  };

  /// Sets `store` up for a queue with `queue`'s options: with the log gate on, the background
  /// checkpointer's own restarts are off (each try holds the writer up to 20 ms while queries
  /// run); the gate restarts the log instead.
  static void configureStore(const Options& queue, StoreOptions& store) {
    if (queue.logCapBytes > 0)
      store.checkpointRestartBytes = std::numeric_limits<std::uint64_t>::max();
  }

  /// How the log gate went (see Options::logCapBytes).
  struct GateStats {
    std::uint64_t closes = 0;       ///< times new snapshots were held back
    std::uint64_t restarts = 0;     ///< times the log was copied back whole (it restarts)
    std::uint64_t timeouts = 0;     ///< closes that gave up on a long snapshot
    double pausedSeconds = 0;       ///< wall time the gate was closed, summed
    double longestHoldSeconds = 0;  ///< the longest tail copy holding the writer role
    std::uint64_t longTails = 0;    ///< tries given up: the copies could not catch up
    /// Copies that failed (a StorageError: logged on stderr; the gate opens, a later close
    /// tries again on a new connection).
    std::uint64_t copyErrors = 0;
  };

  /// A snapshot taken through read(): a ReadTxn that the log gate waits for. Move-only.
  class Read {
   public:
    Read(Read&& o) noexcept : queue_(o.queue_), epoch_(o.epoch_), txn_(std::move(o.txn_)) {
      o.queue_ = nullptr;
    }
    Read& operator=(Read&&) = delete;
    ~Read();
    const ReadTxn& operator*() const { return *txn_; }
    const ReadTxn* operator->() const { return &*txn_; }

   private:
    friend class WriterQueue;
    Read(WriterQueue* q, std::uint64_t epoch, ReadTxn txn)
        : queue_(q), epoch_(epoch), txn_(std::move(txn)) {}
    WriterQueue* queue_;
    std::uint64_t epoch_;
    std::optional<ReadTxn> txn_;
  };

  /// Starts the writer thread. At most `maxBatch` writes share a commit.
  explicit WriterQueue(QuadStore& store, int maxBatch = 64);
  WriterQueue(QuadStore& store, Options options);
  /// Finishes every queued write, then stops (see stop()).
  ~WriterQueue();
  WriterQueue(const WriterQueue&) = delete;
  WriterQueue& operator=(const WriterQueue&) = delete;

  /// Queues a write. The future becomes ready once it is durable (committed) or failed; it
  /// then holds the write's exception, or a StorageError if the commit failed.
  std::future<void> submit(Write write);
  /// Queues a write without a future: `done` says how it went (after stop(): at once, with
  /// WriterStopped, on the calling thread).
  void post(Write write, Done done);
  /// Runs a write and waits until it is durable, rethrowing its exception. When the writer
  /// is idle the write runs (and commits) on the calling thread: a lone client pays no
  /// thread hand-off. Otherwise it queues and shares the next group commit. `done`, if set,
  /// is called as for post() before run() returns.
  void run(Write write, Done done = {});
  /// Refuses new writes (WriterStopped), commits what is queued and joins the thread.
  void stop();
  Stats stats() const;
  GateStats gateStats() const;
  QuadStore& store() const { return store_; }
  /// Whether the writer thread runs at Options::realtimePriority (false when that is 0 or the
  /// process may not: no CAP_SYS_NICE and RLIMIT_RTPRIO below it).
  bool realtime() const { return realtime_; }

  /// A read snapshot of the store that lets the log restart: it waits while the gate is
  /// closed (see Options::logCapBytes; at most about maxPause). Snapshots taken with
  /// QuadStore::read() directly are not waited for: a long one only delays a restart.
  Read read();

 private:
  struct Item {
    Write write;
    Done done;
    std::promise<void> promise;
    bool hasPromise = false;
  };
  void loop();
  void runBatch(std::deque<Item>& batch);
  /// After a batch on a caller's thread: lets the writer thread take what queued meanwhile.
  void finishBatch();
  /// Queues `item` (false after stop(): the item was not taken).
  bool enqueue(Item& item);
  /// After a commit: closes the gate when the log is past its cap (mu_ held).
  void checkLog();
  /// Opens the gate, adds the time it was closed, wakes the snapshots waiting and the writer;
  /// `retryLater`: no close before Options::retryAfter (mu_ held).
  void openGate(bool retryLater);
  /// True when the gate is closed and every counted snapshot has ended (mu_ held).
  bool restartDue() const { return closed_ && reads_ == 0 && oldReads_ == 0; }
  /// The copier thread: once the gate is closed and drained, copies the log back (most of it
  /// while commits go on, the tail holding the writer role), then opens the gate.
  void copyLoop();
  /// One checkpoint through the copier's connection; true when the whole log was copied.
  /// Reports the log pages copied back before and after it (they count from the restart).
  bool copyLog(bool holdWriter, int* backfilledBefore = nullptr, int* backfilledAfter = nullptr);
  void endRead(std::uint64_t epoch);

  QuadStore& store_;
  const Options options_;
  const int maxBatch_;
  mutable std::mutex mu_;
  std::condition_variable wake_;
  // The log gate (under mu_): closed_ holds new snapshots back; reads_ counts those open
  // that began in the current epoch, oldReads_ those from before the last timeout (a long
  // query: no close is tried again until they are gone).
  bool closed_ = false;
  int longTails_ = 0;  ///< consecutive tries whose copies could not catch up (copier thread)
  std::uint64_t reads_ = 0, oldReads_ = 0, epoch_ = 0;
  std::chrono::steady_clock::time_point closedAt_, nextClose_;
  std::condition_variable opened_, copyCv_;
  GateStats gate_;
  struct LogCopier;
  friend struct LogCopier;
  std::unique_ptr<LogCopier> copier_;  ///< the connection that copies the log back
  std::deque<Item> queue_;
  bool stopping_ = false;
  bool busy_ = false;  ///< a batch runs (on the writer thread or a caller of run())
  Stats stats_;
  bool realtime_ = false;
  std::thread thread_;
  std::thread copyThread_;  ///< with a log cap only
};

/// Process-wide, once at start-up: malloc keeps the memory it gets (no trimming, no mmap per
/// large block, 64 MiB of head room per heap growth). Each growth, shrink or large block is
/// an mprotect/mmap/munmap that takes the process's address-space lock for writing; with
/// query threads at SCHED_IDLE holding or queueing on that lock, the writer's own heap growth
/// waited up to 63 ms for it. Memory freed by a large query stays with the process.
void keepHeapMemory();

/// Puts `thread` in the real-time FIFO class at `priority` (1-99), or back in the normal class
/// (0). False, with nothing changed, when the process may not.
bool setRealtimePriority(std::thread::native_handle_type thread, int priority);

}  // namespace rkg::storage
