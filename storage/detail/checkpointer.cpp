// SPDX-License-Identifier: MIT
// The background WAL checkpointer: passive copies beside commits, a short hold of the writer
// role for the tail so that the log can restart.
#include "storage/detail/checkpointer.h"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "storage/detail/background_error.h"
#include "storage/detail/connection_pool.h"
#include "storage/detail/sqlite.h"

namespace rkg::storage::detail {

namespace {
/// How long a restarting checkpoint waits for readers inside the old log (the writer waits
/// meanwhile).
constexpr int kRestartWaitMs = 20;

/// A byte threshold in pages of the file (at least one; "none" stays out of reach).
int pagesOf(std::uint64_t bytes, int pageSize) {
  const std::uint64_t pages = bytes / static_cast<std::uint64_t>(pageSize);
  return static_cast<int>(std::clamp<std::uint64_t>(pages, 1, INT32_MAX));
}

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

Checkpointer::Checkpointer(ConnectionPool& pool, const StoreOptions& options, int pageSize)
    : pool_(pool),
      pageSize_(pageSize),
      threshold_(pagesOf(options.backgroundCheckpointBytes, pageSize)),
      restartPages_(std::max(pagesOf(options.checkpointRestartBytes, pageSize), threshold_)),
      hardLimit_(std::max(pagesOf(options.checkpointHardLimitBytes, pageSize), threshold_)),
      synchronousFull_(options.synchronousFull),
      thread_([this] { loop(); }) {}

Checkpointer::~Checkpointer() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Checkpointer::attach(sqlite3* writer) {
  sqlite3_wal_hook(writer, &Checkpointer::onCommit, this);
}

int Checkpointer::onCommit(void* arg, sqlite3* db, const char* schema, int logPages) {
  auto* self = static_cast<Checkpointer*>(arg);
  self->lastLogPages_.store(static_cast<std::uint64_t>(logPages), std::memory_order_relaxed);
  self->commits_.fetch_add(1, std::memory_order_relaxed);
  if (logPages >= self->hardLimit_ && nowMs() - self->lastRunEndMs_.load() > 1000) {
    // The background thread is stuck: copy what we can here. (A log that only readers keep
    // from restarting is the background's to retry; copying here would not help.)
    sqlite3_wal_checkpoint_v2(db, schema, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    self->inlineRuns_.fetch_add(1, std::memory_order_relaxed);
    self->lastRunEndMs_.store(nowMs());
    return SQLITE_OK;
  }
  // One wake-up per request: commits between the request and the run cost an atomic load.
  if (logPages >= self->threshold_ && !self->pending_.exchange(true)) {
    {
      std::lock_guard lock(self->mu_);
      self->requested_ = true;
    }
    self->cv_.notify_one();
  }
  return SQLITE_OK;
}

void Checkpointer::loop() {
  pthread_setname_np(pthread_self(), "rkg-checkpoint");
  std::unique_ptr<Db> db;
  std::int64_t backoffMs = 0, nextRestartMs = 0;
  for (;;) {
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return stop_ || requested_; });
      if (stop_) return;
      requested_ = false;
    }
    std::uint64_t commitsBefore = commits_.load();
    try {
      if (!db) {
        db = std::make_unique<Db>(pool_.path_, false);
        db->exec(synchronousFull_ ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
        sqlite3_busy_timeout(db->get(), kRestartWaitMs);
      }
      int logPages = 0, copied = 0;
      // The bulk of the copy, concurrent with commits and readers.
      // SQLITE_BUSY: another connection is checkpointing (WriterQueue's log copier).
      int rc = sqlite3_wal_checkpoint_v2(db->get(), nullptr, SQLITE_CHECKPOINT_PASSIVE, &logPages,
                                         &copied);
      if (rc != SQLITE_OK && (rc & 0xff) != SQLITE_BUSY) check(db->get(), rc, "checkpoint");
      if (logPages >= restartPages_ && nowMs() >= nextRestartMs) {
        // The tail: with the writer role held no commit lands meanwhile, so the log can be
        // copied to its end; RESTART then waits (briefly) for readers still inside the old
        // log, so that the next commit starts it over instead of growing it. Long queries
        // make it fail: back off, so that the writer pauses at most ~2% of the time.
        pool_.acquireWriterFirst();
        struct Release {
          ConnectionPool& p;
          ~Release() { p.releaseWriter(); }
        } release{pool_};
        int copiedAll = 0;
        rc = sqlite3_wal_checkpoint_v2(db->get(), nullptr, SQLITE_CHECKPOINT_RESTART, &logPages,
                                       &copiedAll);
        if (copiedAll > copied) copied = copiedAll;
        if (rc != SQLITE_OK && (rc & 0xff) != SQLITE_BUSY) check(db->get(), rc, "restart");
        if (rc == SQLITE_OK) {
          restarts_.fetch_add(1, std::memory_order_relaxed);
          backoffMs = 0;
        } else {
          backoffMs = std::min<std::int64_t>(std::max<std::int64_t>(2 * backoffMs, 50), 2000);
          nextRestartMs = nowMs() + backoffMs;
        }
      }
      runs_.fetch_add(1, std::memory_order_relaxed);
      lastRunEndMs_.store(nowMs());
      if (copied > 0) pagesCopied_.fetch_add(static_cast<std::uint64_t>(copied));
    } catch (const StorageError& e) {
      db.reset();  // retried on the next request; the hard limit still bounds the log
      logBackgroundError("rkg-checkpoint", "checkpoint failed", e,
                         errors_.fetch_add(1, std::memory_order_relaxed) + 1);
    }
    // Readers may pin the log so that a run copies little: do not spin on every commit.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pending_.store(false);
    // Commits that came during the run or the pause asked for nothing: look at them now, or a
    // burst that ended meanwhile would leave its tail in the log until the next commit.
    if (commits_.load() != commitsBefore &&
        lastLogPages_.load() >= static_cast<std::uint64_t>(threshold_) &&
        !pending_.exchange(true)) {
      std::lock_guard lock(mu_);
      requested_ = true;
    }
  }
}

CheckpointStats Checkpointer::stats() const {
  CheckpointStats s;
  s.runs = runs_.load();
  s.restarts = restarts_.load();
  s.inlineRuns = inlineRuns_.load();
  s.pagesCopied = pagesCopied_.load();
  s.lastLogPages = lastLogPages_.load();
  s.pageSize = static_cast<std::uint64_t>(pageSize_);
  s.errors = errors_.load();
  return s;
}

}  // namespace rkg::storage::detail
