// SPDX-License-Identifier: MIT
// Group commit: the writer thread drains the queue in batches, one transaction per batch.
#include "storage/writer_queue.h"

#include <malloc.h>
#include <pthread.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "storage/clock.h"
#include "storage/detail/background_error.h"
#include "storage/detail/sqlite.h"

namespace rkg::storage {
void keepHeapMemory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest; fixing it also stops the adapting
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
}

bool setRealtimePriority(std::thread::native_handle_type thread, int priority) {
  sched_param param{};
  param.sched_priority = priority;
  return pthread_setschedparam(thread, priority > 0 ? SCHED_FIFO : SCHED_OTHER, &param) == 0;
}

/// A connection of its own for copying the log back (any connection may checkpoint).
struct WriterQueue::LogCopier {
  explicit LogCopier(const std::string& path) : db(path, false) {
    db.exec("PRAGMA synchronous=NORMAL");  // the log is synced before, the file after copying
  }
  detail::Db db;
  int backfilled = 0;  ///< log pages copied back as of the last checkpoint
};

/// Passes copying less than this leave a tail short enough to copy holding the writer.
constexpr std::uint64_t kShortTailBytes = std::uint64_t{2} << 20;
/// Tries whose copies could not catch up with the commits before one holds the writer anyway.
constexpr int kLongTailsBeforeHolding = 4;

WriterQueue::WriterQueue(QuadStore& store, int maxBatch)
    : WriterQueue(store, Options{.maxBatch = maxBatch}) {}

WriterQueue::WriterQueue(QuadStore& store, Options options)
    : store_(store),
      options_(options),
      maxBatch_(options.maxBatch < 1 ? 1 : options.maxBatch),
      thread_([this] { loop(); }) {
  if (options_.realtimePriority > 0)
    realtime_ = setRealtimePriority(thread_.native_handle(), options_.realtimePriority);
  if (options_.logCapBytes > 0) copyThread_ = std::thread([this] { copyLoop(); });
}

WriterQueue::~WriterQueue() { stop(); }

WriterQueue::Read::~Read() {
  txn_.reset();  // the snapshot ends before the gate hears of it
  if (queue_ != nullptr) queue_->endRead(epoch_);
}

WriterQueue::Read WriterQueue::read() {
  std::uint64_t epoch;
  {
    std::unique_lock lock(mu_);
    // Bounded: the writer thread opens the gate after at most maxPause.
    opened_.wait(lock, [&] { return !closed_; });
    ++reads_;
    epoch = epoch_;
  }
  try {
    return Read(this, epoch, store_.read());
  } catch (...) {
    endRead(epoch);
    throw;
  }
}

void WriterQueue::endRead(std::uint64_t epoch) {
  bool due;
  {
    std::lock_guard lock(mu_);
    --(epoch == epoch_ ? reads_ : oldReads_);
    due = restartDue();
  }
  if (due) copyCv_.notify_all();
}

void WriterQueue::checkLog() {
  if (options_.logCapBytes == 0 || closed_ || oldReads_ > 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (now < nextClose_ || store_.checkpointStats().lastLogBytes() < options_.logCapBytes) return;
  closed_ = true;
  closedAt_ = now;
  ++gate_.closes;
  if (restartDue()) copyCv_.notify_all();
}

bool WriterQueue::copyLog(bool holdWriter, int* backfilledBefore, int* backfilledAfter) {
  try {
    if (!copier_) copier_ = std::make_unique<LogCopier>(store_.path());
    if (backfilledBefore != nullptr) *backfilledBefore = copier_->backfilled;
    // Holding the writer role nothing commits while the tail is copied, so the log can be
    // copied to its end and the next write transaction starts it over.
    std::optional<WriteTxn> hold;
    if (holdWriter) hold.emplace(store_.write());
    bool copied = false;
    for (int attempt = 0; attempt < 200; ++attempt) {
      int logPages = 0, copiedPages = 0;
      const int rc = sqlite3_wal_checkpoint_v2(copier_->db.get(), nullptr,
                                               SQLITE_CHECKPOINT_PASSIVE, &logPages, &copiedPages);
      if (rc == SQLITE_OK) {
        // Short: a snapshot not taken through read() still pins the log; try later.
        copied = copiedPages == logPages;
        if (backfilledAfter != nullptr) *backfilledAfter = copiedPages;
        break;
      }
      if ((rc & 0xff) != SQLITE_BUSY) detail::check(copier_->db.get(), rc, "log copy");
      // The store's background checkpointer is copying: it ends soon.
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (hold) hold->rollback();
    if (backfilledAfter != nullptr) copier_->backfilled = *backfilledAfter;
    return copied;
  } catch (const StorageError& e) {
    copier_.reset();  // a new connection at the next try
    std::uint64_t count;
    {
      std::lock_guard lock(mu_);
      count = ++gate_.copyErrors;
    }
    detail::logBackgroundError("rkg-logcopy", "log copy failed", e, count);
    return false;
  }
}

WriterQueue::GateStats WriterQueue::gateStats() const {
  std::lock_guard lock(mu_);
  return gate_;
}

bool WriterQueue::enqueue(Item& item) {
  {
    std::lock_guard lock(mu_);
    if (stopping_) return false;
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
  return true;
}

std::future<void> WriterQueue::submit(Write write) {
  Item item{std::move(write), {}, {}, true};
  std::future<void> f = item.promise.get_future();
  if (!enqueue(item)) item.promise.set_exception(std::make_exception_ptr(WriterStopped()));
  return f;
}

void WriterQueue::post(Write write, Done done) {
  Item item{std::move(write), std::move(done), {}, false};
  if (!enqueue(item) && item.done) item.done(std::make_exception_ptr(WriterStopped()), {});
}

void WriterQueue::run(Write write, Done done) {
  Item item{std::move(write), std::move(done), {}, true};
  std::future<void> f = item.promise.get_future();
  {
    std::unique_lock lock(mu_);
    if (stopping_) throw WriterStopped();
    if (busy_ || !queue_.empty()) {
      queue_.push_back(std::move(item));
      lock.unlock();
      wake_.notify_one();
      f.get();
      return;
    }
    busy_ = true;
  }
  std::deque<Item> batch;
  batch.push_back(std::move(item));
  try {
    runBatch(batch);
  } catch (...) {
    finishBatch();
    throw;
  }
  finishBatch();
  f.get();
}

void WriterQueue::finishBatch() {
  bool more;
  {
    std::lock_guard lock(mu_);
    busy_ = false;
    more = !queue_.empty() || stopping_;
    if (closed_) copyCv_.notify_all();
  }
  if (more) wake_.notify_all();
}

void WriterQueue::stop() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  copyCv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (copyThread_.joinable()) copyThread_.join();
  std::lock_guard lock(mu_);
  closed_ = false;  // no restart will come: nobody may wait for one
  opened_.notify_all();
}

WriterQueue::Stats WriterQueue::stats() const {
  std::lock_guard lock(mu_);
  Stats s = stats_;
  s.queued = queue_.size();
  return s;
}

void WriterQueue::loop() {
  pthread_setname_np(pthread_self(), "rkg-writer");
  for (;;) {
    std::deque<Item> batch;
    {
      std::unique_lock lock(mu_);
      for (;;) {
        if (closed_ && !restartDue() &&
            std::chrono::steady_clock::now() >= closedAt_ + options_.maxPause) {
          // A long snapshot: open again, let the log grow meanwhile, and try again once the
          // snapshots open now have ended.
          ++gate_.timeouts;
          oldReads_ += reads_;
          reads_ = 0;
          ++epoch_;
          openGate(true);
          continue;
        }
        if (!busy_ && (stopping_ || !queue_.empty())) break;
        if (closed_ && !restartDue())
          wake_.wait_until(lock, closedAt_ + options_.maxPause);
        else
          wake_.wait(lock);
      }
      if (queue_.empty()) return;  // stopping and drained
      if (options_.gather.count() > 0 && !stopping_ &&
          static_cast<int>(queue_.size()) < maxBatch_) {
        wake_.wait_for(lock, options_.gather,
                       [&] { return stopping_ || static_cast<int>(queue_.size()) >= maxBatch_; });
      }
      busy_ = true;
      while (!queue_.empty() && static_cast<int>(batch.size()) < maxBatch_) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    runBatch(batch);
    std::lock_guard lock(mu_);
    busy_ = false;
    if (closed_) copyCv_.notify_all();
  }
}

void WriterQueue::copyLoop() {
  pthread_setname_np(pthread_self(), "rkg-logcopy");
  std::unique_lock lock(mu_);
  for (;;) {
    copyCv_.wait(lock, [&] { return stopping_ || restartDue(); });
    if (stopping_) return;
    lock.unlock();
    // Most of the log, while commits go on: no snapshot pins it now (new ones wait). Each pass
    // copies what was committed during the one before; stop once that is little, so that
    // the tail copied holding the writer role (and the ticks waiting behind it) is short.
    bool shortTail = false;
    const std::uint64_t pageSize = store_.checkpointStats().pageSize;
    for (int pass = 0; pass < 8; ++pass) {
      int before = 0, after = 0;
      if (!copyLog(false, &before, &after)) break;
      // (The count starts from zero again after a restart.)
      const auto pages = static_cast<std::uint64_t>(after >= before ? after - before : after);
      if (pages * pageSize < kShortTailBytes) {
        shortTail = true;
        break;
      }
    }
    lock.lock();
    if (!shortTail && ++longTails_ < kLongTailsBeforeHolding) {
      // Commits outpace the copies (a busy disk): holding the writer for what is left would
      // stall every write for that long (372 ms seen). Open the gate, try again later; after
      // a few such tries hold anyway, so that the log stays bounded.
      ++gate_.longTails;
      openGate(true);
      continue;
    }
    longTails_ = 0;
    copyCv_.wait(lock, [&] { return stopping_ || !busy_; });
    if (stopping_) return;
    busy_ = true;  // the writer role: no batch runs, run() callers queue
    lock.unlock();
    // Holding the writer role this thread is the writer: in its class, or a busy CPU makes a
    // real-time writer wait for a normal-class copier.
    if (realtime_) setRealtimePriority(pthread_self(), options_.realtimePriority);
    const auto held = std::chrono::steady_clock::now();
    const bool copied = copyLog(true);
    const double heldSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - held).count();
    if (realtime_) setRealtimePriority(pthread_self(), 0);
    lock.lock();
    gate_.longestHoldSeconds = std::max(gate_.longestHoldSeconds, heldSeconds);
    busy_ = false;
    if (copied) ++gate_.restarts;
    openGate(!copied);
  }
}

void WriterQueue::openGate(bool retryLater) {
  closed_ = false;
  const auto now = std::chrono::steady_clock::now();
  gate_.pausedSeconds += std::chrono::duration<double>(now - closedAt_).count();
  if (retryLater) nextClose_ = now + options_.retryAfter;
  opened_.notify_all();
  wake_.notify_all();
}

void WriterQueue::runBatch(std::deque<Item>& batch) {
  // failed[i] holds the exception of write i; a failure rolls the batch back and replays the
  // writes that have not failed, until a pass runs clean.
  std::vector<std::exception_ptr> failed(batch.size());
  std::uint64_t replays = 0;
  CommitInfo info;
  bool committed = false;
  try {
    for (;;) {
      info.start = std::chrono::steady_clock::now();
      const double cpu0 = threadCpuSeconds();
      WriteTxn txn = store_.write();
      info.opened = std::chrono::steady_clock::now();
      info.cpuBegin = threadCpuSeconds() - cpu0;
      bool clean = true;
      for (std::size_t i = 0; i < batch.size() && clean; ++i) {
        if (failed[i]) continue;
        try {
          batch[i].write(txn);
        } catch (...) {
          failed[i] = std::current_exception();
          clean = false;
        }
      }
      if (!clean) {
        txn.rollback();
        ++replays;
        continue;
      }
      if (std::all_of(failed.begin(), failed.end(), [](const auto& f) { return bool(f); })) {
        txn.rollback();  // nothing left to commit
        break;
      }
      const double cpu1 = threadCpuSeconds();
      txn.commit();
      info.cpuCommit = threadCpuSeconds() - cpu1;
      info.committed = std::chrono::steady_clock::now();
      committed = true;
      break;
    }
  } catch (...) {  // opening or committing the transaction failed: every write failed
    auto ep = std::current_exception();
    for (auto& f : failed)
      if (!f) f = ep;
  }
  std::uint64_t ok = 0, bad = 0;
  for (const auto& f : failed) (f ? bad : ok) += 1;
  info.writes = static_cast<std::size_t>(ok);
  {
    std::lock_guard lock(mu_);
    stats_.writes += ok;
    stats_.failed += bad;
    stats_.replays += replays;
    if (committed) info.number = ++stats_.commits;
    if (committed) checkLog();
  }
  for (std::size_t i = 0; i < batch.size(); ++i) {
    Item& item = batch[i];
    if (item.done) {
      try {
        item.done(failed[i], info);
      } catch (...) {  // a callback's failure is its own; the write's outcome stands
      }
    }
    if (item.hasPromise) {
      if (failed[i])
        item.promise.set_exception(failed[i]);
      else
        item.promise.set_value();
    }
  }
}

}  // namespace rkg::storage
