// SPDX-License-Identifier: MIT
// The narrow interface through which the server answers SPARQL queries.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "query/results/writer.h"
#include "server/protocol.h"
#include "storage/quad_store.h"
#include "storage/term.h"

namespace rkg::query::eval {
class ServiceClient;  // query/eval/service.h
}

namespace rkg::server {

/// The shape of an answer, known once the query is parsed (it decides content negotiation).
enum class AnswerKind { Solutions, Boolean, Graph };

/// Receives the triples of a CONSTRUCT or DESCRIBE answer.
using TripleSink = std::function<void(const storage::TermView& s, const storage::TermView& p,
                                      const storage::TermView& o)>;

/// The query's limits.
struct QueryLimits {
  std::optional<std::chrono::steady_clock::time_point> deadline;
  std::uint64_t maxRows = 0;  ///< 0: no limit
  /// Turns true when the client has gone; the query should stop.
  const std::atomic<bool>* cancel = nullptr;
  /// How SERVICE reaches other endpoints (null: SERVICE fails).
  const query::eval::ServiceClient* services = nullptr;
};

/// A parsed query ready to run on a snapshot.
class PreparedQuery {
 public:
  virtual ~PreparedQuery() = default;
  virtual AnswerKind kind() const = 0;
  /// Streams the answer: Solutions/Boolean into `rows`, Graph into `triples`.
  virtual void run(const storage::Snapshot& snapshot, const QueryLimits& limits,
                   query::results::ResultsWriter* rows, const TripleSink* triples) = 0;
  /// The plan, for EXPLAIN.
  virtual std::string explain(const storage::Snapshot& snapshot) = 0;
};

/// Turns protocol query requests into prepared queries. prepare() throws query::ParseError
/// for bad queries (HTTP 400); run() throws query::DeadlineExceeded past the deadline.
class QueryService {
 public:
  virtual ~QueryService() = default;
  virtual std::unique_ptr<PreparedQuery> prepare(const QueryRequest& request) = 0;
  /// The same for a query whose answer kind is known from an earlier prepare() of the same
  /// text: a service may skip its parse (the engine parses again when the query runs).
  virtual std::unique_ptr<PreparedQuery> prepareKnown(const QueryRequest& request,
                                                      AnswerKind kind) {
    (void)kind;
    return prepare(request);
  }
};

/// The query service over query/engine.h (QueryEngine); queries deeper than `maxDepth`
/// (max-query-depth) fail with query::LimitExceeded.
std::unique_ptr<QueryService> makeEngineQueryService(unsigned maxDepth = 400);

}  // namespace rkg::server
