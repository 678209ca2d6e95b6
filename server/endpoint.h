// SPDX-License-Identifier: MIT
// rkgd's routes as functions from request values to reply values (no sockets involved).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/config.h"
#include "server/metrics.h"
#include "server/protocol.h"
#include "server/query_service.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

namespace rkg::query::update {
class PatternEvaluator;
}

namespace rkg::server {

/// An HTTP answer. With `stream` set, the body is produced by it in chunks after the headers
/// are sent: it calls `write` per chunk, which returns false when the client went away.
struct Reply {
  using Write = std::function<bool(std::string_view)>;
  int status = 200;
  std::string contentType;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::function<void(const Write& write)> stream;
};

/// The reply for the exception in flight (call inside a catch block): ProtocolError with its
/// status, parse and syntax errors 400, update errors 400/403/501, timeouts 504, shutdown 503,
/// anything else 500. The body is JSON: {"error": message, "status": code}.
Reply errorReply(std::exception_ptr error);
/// A JSON error reply.
Reply errorReply(int status, const std::string& message);

namespace detail {
class QueryPool;
class CheapQueries;
}  // namespace detail

/// The routes of rkgd over one store. Thread-safe: the HTTP threads call it concurrently.
class Endpoint {
 public:
  /// `tokens` empty: writes need no token. `evaluator` may be null (no WHERE updates).
  Endpoint(const ServerConfig& config, storage::QuadStore& store, storage::WriterQueue& writer,
           QueryService& queries, query::update::PatternEvaluator* evaluator,
           std::vector<std::string> tokens, Metrics& metrics);
  /// Waits for queries still running (their replies' streams may be gone already).
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  /// /sparql: SPARQL 1.1 Protocol (query, update, service description).
  Reply sparql(const HttpRequest& request);
  /// /data: SPARQL 1.1 Graph Store HTTP Protocol.
  Reply graphStore(const HttpRequest& request);
  /// GET /health: 200 when the store answers a read.
  Reply health();
  /// GET /metrics: Prometheus text.
  Reply metrics();
  /// GET /stats: store counts as JSON.
  Reply stats();

  /// Throws ProtocolError 401/403 unless a write is allowed for `request`.
  void authorizeWrite(const HttpRequest& request) const;

 private:
  Reply query(const QueryRequest& request);
  Reply update(const HttpRequest& http, const UpdateRequest& request);
  Reply serviceDescription(const HttpRequest& http, const ServiceDescriptionRequest& request);
  Reply graphRead(const GraphStoreRequest& request);
  Reply graphWrite(const GraphStoreRequest& request);
  std::string freshBlankPrefix();

  const ServerConfig& config_;
  storage::QuadStore& store_;
  storage::WriterQueue& writer_;
  QueryService& queries_;
  query::update::PatternEvaluator* evaluator_;
  std::vector<std::string> tokens_;
  Metrics& metrics_;
  /// Query threads, kept between queries (starting a thread per query cost more than a
  /// small query itself).
  std::unique_ptr<detail::QueryPool> pool_;
  /// The queries whose last run was cheap: they run on the HTTP thread, at most
  /// `inlineSlots_` at once (cores - 1).
  std::unique_ptr<detail::CheapQueries> cheap_;
  int inlineSlots_ = 1;
};

}  // namespace rkg::server
