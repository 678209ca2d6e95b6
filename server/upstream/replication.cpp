// SPDX-License-Identifier: MIT
// rkgd's replication: the outbox observer and the shipper, from the --upstream flags.
#include "server/upstream/replication.h"

#include "server/log.h"
#include "server/metrics.h"

namespace rkg::server::upstream {

Replication::Replication(const ServerConfig& config, storage::QuadStore& store,
                         storage::WriterQueue& writer, Metrics& metrics)
    : store_(store) {
  std::string token;
  if (!config.upstreamTokenFile.empty()) token = readTokenFile(config.upstreamTokenFile).front();
  Post post;
  try {
    post = httpPost(config.upstream, token, std::chrono::seconds(30));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("upstream: ") + e.what());
  }
  outbox_ = std::make_shared<storage::Outbox>(
      storage::Outbox::Options{.maxBytes = config.upstreamOutboxMaxBytes});
  store.addCommitObserver(outbox_);
  ShipperOptions so;
  so.map.graphPrefix = config.upstreamGraphPrefix;
  so.maxRequestQuads = config.upstreamBatchQuads;
  shipper_ = std::make_unique<Shipper>(store, writer, outbox_, std::move(post), so);
  shipper_->addMetrics(metrics);
  const storage::OutboxCounts c = outbox_->approx();
  log(LogLevel::Info, "upstream " + config.upstream + ": outbox holds " + std::to_string(c.rows) +
                          " rows (" + std::to_string(c.quads) + " quads)" +
                          (config.upstreamGraphPrefix.empty()
                               ? std::string()
                               : ", graphs prefixed with " + config.upstreamGraphPrefix));
  shipper_->start();
}

Replication::~Replication() { stop(); }

void Replication::stop() {
  if (shipper_) shipper_->stop();
}

std::unique_ptr<Replication> startReplication(const ServerConfig& config, storage::QuadStore& store,
                                              storage::WriterQueue& writer, Metrics& metrics) {
  if (config.upstream.empty()) {
    try {
      auto txn = store.read();
      const storage::OutboxCounts c = storage::Outbox::count(txn);
      if (c.rows > 0)
        log(LogLevel::Warn, "the store's outbox holds " + std::to_string(c.rows) +
                                " rows for an upstream, but --upstream is not set: changes "
                                "from now on are not recorded for it");
    } catch (const std::exception&) {
    }
    return nullptr;
  }
  return std::make_unique<Replication>(config, store, writer, metrics);
}

}  // namespace rkg::server::upstream
