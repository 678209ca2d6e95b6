// SPDX-License-Identifier: MIT
// rkgd's /admin routes (POST /admin/backup, POST /admin/prune; token-protected like writes)
// and the periodic pruning of raw tick history by the configured retention policy.
#pragma once

#include <condition_variable>
#include <mutex>
#include <thread>

#include "server/config.h"
#include "server/endpoint.h"
#include "server/lifecycle.h"
#include "server/reply.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

namespace rkg::server {

class AdminRoutes {
 public:
  AdminRoutes(const ServerConfig& config, storage::QuadStore& store, storage::WriterQueue& writer,
              Endpoint& endpoint);
  /// Stops the pruning thread (waits for a prune under way to finish its step).
  ~AdminRoutes();
  AdminRoutes(const AdminRoutes&) = delete;
  AdminRoutes& operator=(const AdminRoutes&) = delete;

  /// POST /admin/backup[?name=FILE]: an online backup into backup-dir (FILE: a plain file
  /// name; default rkg-<UTC time>.db). 200 with {file, dataVersion, bytes, seconds}; 409 when
  /// FILE exists.
  Reply backup(const HttpRequest& request);
  /// POST /admin/prune[?dry-run=true][&retention=POLICY]: applies the retention policy (the
  /// configured one unless given) now; 200 with the PruneReport.
  Reply prune(const HttpRequest& request);
  /// Prunes by the configured policy every prune-interval-s (not when it is forever or 0).
  void startPeriodicPruning();

 private:
  PruneReport pruneNow(const RetentionPolicy& policy, bool dryRun);

  const ServerConfig& config_;
  storage::QuadStore& store_;
  storage::WriterQueue& writer_;
  Endpoint& endpoint_;
  std::mutex pruneMu_;  ///< one prune at a time
  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread pruner_;
};

}  // namespace rkg::server
