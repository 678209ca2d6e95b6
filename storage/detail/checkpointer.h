// SPDX-License-Identifier: MIT
// The background WAL checkpointer: copies the log back on its own thread and connection.
#pragma once

#include <sqlite3.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "storage/quad_store.h"

namespace rkg::storage::detail {

class ConnectionPool;

/// Runs WAL checkpoints on its own thread and connection when the writer's commit hook asks
/// for one, so that commits only append to the log. A pass copies the log without blocking
/// anyone, then holds the writer role just long enough to copy what was committed meanwhile:
/// a log copied to its end restarts from its beginning at the next commit instead of growing.
class Checkpointer {
 public:
  /// `pageSize`: the file's, which turns the options' byte thresholds into log pages.
  Checkpointer(ConnectionPool& pool, const StoreOptions& options, int pageSize);
  ~Checkpointer();
  Checkpointer(const Checkpointer&) = delete;
  Checkpointer& operator=(const Checkpointer&) = delete;
  /// Installs the commit hook on the writer's connection (replaces SQLite's autocheckpoint).
  void attach(sqlite3* writer);
  CheckpointStats stats() const;

 private:
  static int onCommit(void* self, sqlite3* db, const char* schema, int logPages);
  void loop();

  ConnectionPool& pool_;
  const int pageSize_, threshold_, restartPages_, hardLimit_;
  const bool synchronousFull_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool requested_ = false;
  bool stop_ = false;
  std::atomic<bool> pending_{false};
  std::atomic<std::uint64_t> runs_{0}, restarts_{0}, inlineRuns_{0}, pagesCopied_{0},
      lastLogPages_{0}, commits_{0}, errors_{0};
  std::atomic<std::int64_t> lastRunEndMs_{0};  ///< steady clock, ms: the last run's end
  std::thread thread_;
};

}  // namespace rkg::storage::detail
