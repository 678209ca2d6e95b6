// SPDX-License-Identifier: MIT
// rkgd's routes as functions from request values to reply values (no sockets involved).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "server/config.h"
#include "server/metrics.h"
#include "server/protocol.h"
#include "server/query_service.h"
#include "server/reply.h"
#include "server/service_client.h"
#include "server/thread_policy.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

namespace rkg::query::update {
class PatternEvaluator;
}

namespace rkg::server {

namespace detail {
class QueryScheduler;
}  // namespace detail

/// The routes of rkgd over one store. Thread-safe: the HTTP threads call it concurrently.
class Endpoint {
 public:
  using Clock = std::chrono::steady_clock;

  /// `tokens` empty: writes need no token. `evaluator` may be null (no WHERE updates).
  Endpoint(const ServerConfig& config, storage::QuadStore& store, storage::WriterQueue& writer,
           QueryService& queries, query::update::PatternEvaluator* evaluator,
           std::vector<std::string> tokens, Metrics& metrics);
  /// Waits for queries still running (their replies' streams may be gone already).
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  /// /sparql: SPARQL 1.1 Protocol (query, update, service description). `received` is when
  /// the request arrived: a query's deadline counts from then.
  Reply sparql(const HttpRequest& request, Clock::time_point received = Clock::now());
  /// /data: SPARQL 1.1 Graph Store HTTP Protocol.
  Reply graphStore(const HttpRequest& request);
  /// GET /health: 200 when the store answers a read, with each added part as a member.
  Reply health();
  /// Adds `name: part()` (a JSON value's text) to /health (at start-up, before serving).
  void addHealthPart(std::string name, std::function<std::string()> part) {
    healthParts_.emplace_back(std::move(name), std::move(part));
  }
  /// GET /metrics: Prometheus text.
  Reply metrics();
  /// GET /stats: store counts as JSON.
  Reply stats();

  /// Throws ProtocolError 401/403 unless a write is allowed for `request`. The token is
  /// compared in constant time (SHA-256 digests of both sides, so not even its length leaks).
  void authorizeWrite(const HttpRequest& request) const;

  /// The store, for routes that read it without the query engine (the console's statuses).
  const storage::QuadStore& store() const { return store_; }

 private:
  Reply query(const QueryRequest& request, Clock::time_point received);
  Reply update(const HttpRequest& http, const UpdateRequest& request);
  Reply serviceDescription(const HttpRequest& http, const ServiceDescriptionRequest& request);
  Reply graphRead(const GraphStoreRequest& request);
  Reply graphWrite(const GraphStoreRequest& request);
  /// Throws ProtocolError 503 (Retry-After) when max-concurrent-queries are running.
  void admitQuery();
  std::string freshBlankPrefix();

  const ServerConfig& config_;
  storage::QuadStore& store_;
  storage::WriterQueue& writer_;
  QueryService& queries_;
  query::update::PatternEvaluator* evaluator_;
  std::vector<std::string> tokenDigests_;  ///< SHA-256 of each accepted token
  Metrics& metrics_;
  std::unique_ptr<detail::QueryScheduler> scheduler_;
  std::vector<std::pair<std::string, std::function<std::string()>>> healthParts_;
  HttpServiceClient services_{config_.serviceAllow};  ///< SERVICE, within --service-allow
};

}  // namespace rkg::server
