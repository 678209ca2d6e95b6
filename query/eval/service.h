// SPDX-License-Identifier: MIT
// SPARQL 1.1 Federated Query (SERVICE) in the evaluator. The query layer knows no HTTP: it hands
// a SELECT text to a ServiceClient (rkgd's is server/service_client.h) and joins the solutions
// it gets back. Outer rows go to the endpoint as one VALUES block per kServiceBatchRows of them.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "query/eval/operator.h"
#include "storage/term.h"

namespace rkg::query::eval {

/// One remote request of a SERVICE pattern.
struct ServiceCall {
  std::string endpoint;  ///< the endpoint IRI
  std::string query;     ///< a complete SPARQL SELECT query
  /// The query's deadline: the remote call must end by then (DeadlineExceeded).
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// Receives one remote answer: the variables once, then each solution with a value (or
/// nullopt: unbound) per variable in that order.
class ServiceSink {
 public:
  virtual ~ServiceSink() = default;
  virtual void variables(const std::vector<std::string>& names) = 0;
  virtual void row(std::span<const std::optional<storage::Term>> values) = 0;
};

/// How SERVICE reaches other endpoints.
class ServiceClient {
 public:
  virtual ~ServiceClient() = default;
  /// Throws (any exception, e.g. a refusal the server maps to 403) when `endpoint` may not be
  /// called. Called when the query is planned, before any answer is sent.
  virtual void check(const std::string& endpoint) const = 0;
  /// Runs `call`, feeding `sink`; throws on failure (SERVICE SILENT turns a failure into one
  /// empty solution, except DeadlineExceeded and QueryCancelled).
  virtual void call(const ServiceCall& call, ServiceSink& sink) const = 0;
};

/// Outer rows sent in one request's VALUES block (1,000 outer bindings: 10 requests).
inline constexpr std::size_t kServiceBatchRows = 100;

/// What the planner knows of one SERVICE pattern.
struct ServiceSpec {
  std::string endpoint;
  std::string text;  ///< "PROLOGUE SELECT * WHERE { ... }\n" (ast::ServiceElement::text)
  bool silent = false;
  /// The pattern's variables and their slots in the plan's rows.
  std::vector<std::pair<std::string, int>> vars;
};

/// SERVICE on its own: one request, its solutions as rows.
OperatorPtr makeServiceOp(ServiceSpec spec);
/// Join(left, SERVICE): left rows in batches, each batch's bindings of the pattern's variables
/// sent as VALUES, the solutions joined with the batch's rows as they come back.
OperatorPtr makeServiceJoinOp(OperatorPtr left, ServiceSpec spec);

}  // namespace rkg::query::eval
