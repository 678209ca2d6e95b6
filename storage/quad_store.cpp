// SPDX-License-Identifier: MIT
// QuadStore: the facade over the connection pool (detail/connection_pool.h) that hands out
// transactions (transaction.cpp).
#include "storage/quad_store.h"

#include "storage/detail/connection.h"
#include "storage/detail/connection_pool.h"
#include "storage/detail/scan.h"

namespace rkg::storage {

IndexOrder chooseIndex(const QuadPattern& pattern) {
  return detail::indexFor(detail::maskOf(pattern));
}

QuadStore::QuadStore(const std::string& path, StoreOptions options)
    : pool_(std::make_shared<detail::ConnectionPool>(path, options)) {}

QuadStore::~QuadStore() = default;

ReadTxn QuadStore::read() const { return ReadTxn(pool_, pool_->acquireReader()); }

WriteTxn QuadStore::write() { return WriteTxn(pool_); }

const std::string& QuadStore::path() const { return pool_->path_; }

CheckpointStats QuadStore::checkpointStats() const { return pool_->checkpointStats(); }

HotCacheStats QuadStore::hotCacheStats() const { return pool_->hotCacheStats(); }

void QuadStore::makeDurable() {
  detail::Connection* c = pool_->acquireWriter();
  struct Release {
    detail::ConnectionPool* p;
    ~Release() { p->releaseWriter(); }
  } release{pool_.get()};
  // FULL for the switch itself, so the file is on disk before anyone renames it into place.
  c->db.exec("PRAGMA synchronous=FULL");
  c->db.exec("PRAGMA journal_mode=WAL");
  c->db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  c->db.exec(pool_->options_.synchronousFull ? "PRAGMA synchronous=FULL"
                                             : "PRAGMA synchronous=NORMAL");
}

}  // namespace rkg::storage
