// SPDX-License-Identifier: MIT
// rkgd's replication (issue 16) as one object: the outbox observer on the store and the
// shipper thread, built from the --upstream flags.
#pragma once

#include <memory>
#include <string>

#include "server/config.h"
#include "server/upstream/shipper.h"
#include "storage/outbox.h"

namespace rkg::server::upstream {

class Replication {
 public:
  /// Registers the outbox on `store` (before any write that must reach the upstream) and starts
  /// the shipper. Throws ConfigError for an unusable URL or token file.
  Replication(const ServerConfig& config, storage::QuadStore& store, storage::WriterQueue& writer,
              Metrics& metrics);
  /// Stops the shipper; the outbox observer stays until the store closes.
  ~Replication();
  void stop();
  Shipper& shipper() { return *shipper_; }

 private:
  storage::QuadStore& store_;
  std::shared_ptr<storage::Outbox> outbox_;
  std::unique_ptr<Shipper> shipper_;
};

/// Replication if config.upstream is set, else null (and a warning when the store holds rows
/// of an earlier run's outbox: they wait for the next run with --upstream).
std::unique_ptr<Replication> startReplication(const ServerConfig& config, storage::QuadStore& store,
                                              storage::WriterQueue& writer, Metrics& metrics);

}  // namespace rkg::server::upstream
