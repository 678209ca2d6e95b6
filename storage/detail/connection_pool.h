// SPDX-License-Identifier: MIT
// The pool of read connections and the one writer connection, handed out under a lock.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "storage/detail/checkpointer.h"
#include "storage/detail/connection.h"
#include "storage/detail/hot_cache.h"
#include "storage/quad_store.h"

namespace rkg::storage::detail {

/// Read connections are pooled; the one writer connection is handed out under a lock.
class ConnectionPool {
 public:
  ConnectionPool(std::string path, StoreOptions options);
  Connection* acquireReader();
  void releaseReader(Connection* c);
  Connection* acquireWriter();
  /// acquireWriter() ahead of every caller of acquireWriter() that has not got it yet (the
  /// checkpointer's short turn must not starve behind a writer that commits back to back).
  void acquireWriterFirst();
  void releaseWriter();
  CheckpointStats checkpointStats() const {
    return checkpointer_ ? checkpointer_->stats() : CheckpointStats{};
  }
  HotCacheStats hotCacheStats() const { return hot_ ? hot_->stats() : HotCacheStats{}; }

  const std::string path_;
  const StoreOptions options_;
  /// Commit observers (QuadStore::addCommitObserver); read and changed under the writer lock.
  std::vector<std::shared_ptr<CommitObserver>> observers;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<Connection>> all_;
  std::vector<Connection*> idle_;
  std::unique_ptr<Connection> writer_;
  bool writerBusy_ = false;
  int firstWaiters_ = 0;
  std::condition_variable writerCv_;
  std::unique_ptr<Checkpointer> checkpointer_;
  std::unique_ptr<HotCache> hot_;
};

}  // namespace rkg::storage::detail
