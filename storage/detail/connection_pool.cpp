// SPDX-License-Identifier: MIT
// The connection pool: read connections on demand up to a cap, the one writer under a lock.
#include "storage/detail/connection_pool.h"

#include <filesystem>

namespace rkg::storage::detail {

ConnectionPool::ConnectionPool(std::string path, StoreOptions options)
    : path_(std::move(path)), options_(options) {
  if (options_.hotCacheBytes > 0)
    hot_ = std::make_unique<HotCache>(options_.hotCacheBytes, options_.hotCacheMinDemand);
  if (!options_.readOnly) {
    writer_ = std::make_unique<Connection>(path_, options_, true);
    writer_->hotCache = hot_.get();  // told what each commit changed (never reads from it)
    if (options_.backgroundCheckpointBytes > 0) {
      Stmt size(writer_->db.get(), "PRAGMA page_size");
      const int pageSize = size.step() ? static_cast<int>(size.int64(0)) : 4096;
      checkpointer_ = std::make_unique<Checkpointer>(*this, options_, pageSize);
      checkpointer_->attach(writer_->db.get());
    }
  } else if (!std::filesystem::exists(path_)) {
    throw StorageError("cannot open " + path_ + " read-only: no such file");
  }
}

Connection* ConnectionPool::acquireReader() {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (!idle_.empty()) {
      Connection* c = idle_.back();
      idle_.pop_back();
      return c;
    }
    if (static_cast<int>(all_.size()) < options_.maxReaders) {
      all_.push_back(std::make_unique<Connection>(path_, options_, false));
      all_.back()->hotCache = hot_.get();
      return all_.back().get();
    }
    cv_.wait(lock);
  }
}

void ConnectionPool::releaseReader(Connection* c) {
  {
    std::lock_guard lock(mutex_);
    idle_.push_back(c);
  }
  cv_.notify_one();
}

Connection* ConnectionPool::acquireWriter() {
  if (!writer_) throw StorageError("the store is open read-only");
  std::unique_lock lock(mutex_);
  writerCv_.wait(lock, [&] { return !writerBusy_ && firstWaiters_ == 0; });
  writerBusy_ = true;
  return writer_.get();
}

void ConnectionPool::acquireWriterFirst() {
  std::unique_lock lock(mutex_);
  ++firstWaiters_;
  writerCv_.wait(lock, [&] { return !writerBusy_; });
  --firstWaiters_;
  writerBusy_ = true;
}

void ConnectionPool::releaseWriter() {
  {
    std::lock_guard lock(mutex_);
    writerBusy_ = false;
  }
  writerCv_.notify_all();
}

}  // namespace rkg::storage::detail
