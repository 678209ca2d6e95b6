// SPDX-License-Identifier: MIT
// The shipper (issue 16): a thread that sends the outbox to the upstream SPARQL 1.1 Update
// endpoint in commit order and removes each batch from the outbox after a 2xx answer.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "server/upstream/update_text.h"
#include "storage/outbox.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

namespace rkg::server {
class Metrics;
}

namespace rkg::server::upstream {

/// An upstream's answer to one update request.
struct PostResult {
  int status = 0;       ///< HTTP status; 0: no answer (connection refused, timeout)
  std::string message;  ///< the error (a body excerpt or the transport's reason)
};

/// Sends one SPARQL update; the shipper's only contact with the network (tests pass a fake).
using Post = std::function<PostResult(const std::string& update)>;

/// An HTTP POST of `application/sparql-update` to `url` (http://host[:port]/path), with a
/// bearer token if not empty and `timeout` for connecting and for the answer.
Post httpPost(const std::string& url, const std::string& token, std::chrono::milliseconds timeout);

struct ShipperOptions {
  TermMapping map;
  /// A request holds at most this many quads and about this many bytes of update text (the
  /// upstream's limits). A 413 (or a 400) halves the quads for the rest of the run. Virtuoso
  /// 7.2 refuses INSERT DATA of more than ~1,500 quads and is fastest at a few hundred.
  std::size_t maxRequestQuads = 500;
  std::size_t maxRequestBytes = std::size_t{4} << 20;
  /// How often an idle shipper looks for new rows.
  std::chrono::milliseconds poll{20};
  /// The wait after a failure doubles from min to max.
  std::chrono::milliseconds backoffMin{100}, backoffMax{5000};
  /// A request that failed this often in a row makes /health warn.
  int failingAfter = 3;
  /// The outbox at this share of its cap makes /health and /metrics warn.
  double nearCap = 0.8;
};

/// What the shipper did since start-up, and where it is.
struct ShipperStats {
  std::uint64_t sentRequests = 0, sentQuads = 0, failedRequests = 0, resyncs = 0;
  std::uint64_t consecutiveFailures = 0;
  std::int64_t oldestPendingMicros = 0;  ///< commit time of the first row not yet sent (0: none)
  std::int64_t lastSuccessMicros = 0;
  std::int64_t position = 0;  ///< the last sequence number acknowledged by the upstream
  std::string lastError;
};

class Shipper {
 public:
  Shipper(storage::QuadStore& store, storage::WriterQueue& writer,
          std::shared_ptr<storage::Outbox> outbox, Post post, ShipperOptions options);
  ~Shipper();
  Shipper(const Shipper&) = delete;
  Shipper& operator=(const Shipper&) = delete;

  void start();
  /// Stops after the request in flight (rows not acknowledged stay in the outbox).
  void stop();
  ShipperStats stats() const;
  /// Seconds since the oldest change not yet in the upstream was committed (0: none).
  double lagSeconds() const;
  /// The outbox's pending Insert/Delete rows (kept in memory, recounted now and then).
  std::uint64_t pendingQuads() const { return outbox_->approx().quads; }
  /// "ok", or why not: "outbox near its cap", "outbox full: graphs resynced", "upstream failing".
  std::string alarm() const;
  /// rkg_upstream_* and rkg_outbox_* on /metrics.
  void addMetrics(Metrics& metrics);
  /// The /health "upstream" member as JSON text.
  std::string healthJson() const;
  /// Runs until the outbox is empty or `timeout` passes (tests and benchmarks): true if empty.
  bool drain(std::chrono::milliseconds timeout);

 private:
  void loop();
  /// Sends `text` until a 2xx (false: stopping, or a 413 for more than one quad).
  bool send(const std::string& text, std::size_t quads, bool* tooLarge);
  bool acknowledge(std::int64_t seq, std::uint64_t rows, std::uint64_t quads);
  /// Ships a Resync row: the graph's upstream copy replaced by a snapshot of it.
  bool resync(const storage::OutboxRow& row);
  /// Waits `d` or until stop(); false when stopping.
  bool sleep(std::chrono::milliseconds d);

  storage::QuadStore& store_;
  storage::WriterQueue& writer_;
  std::shared_ptr<storage::Outbox> outbox_;
  Post post_;
  ShipperOptions options_;
  std::size_t maxQuads_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  ShipperStats stats_;
  std::thread thread_;
};

}  // namespace rkg::server::upstream
