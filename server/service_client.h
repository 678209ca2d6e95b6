// SPDX-License-Identifier: MIT
// The HTTP side of SPARQL SERVICE (issue 16): the query layer's ServiceClient over cpp-httplib,
// calling only endpoints under an allowed URL prefix (rkgd --service-allow).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "query/eval/service.h"

namespace rkg::server {

/// Sends a SERVICE's SELECT as an HTTP POST (form-encoded `query`, Accept: SPARQL JSON results)
/// and feeds the solutions back. An endpoint outside `allow` is refused with ProtocolError 403
/// before anything is sent (no request to an address a client chose: no SSRF); so is every
/// endpoint when `allow` is empty. Redirects are not followed. The query's deadline bounds the
/// connection and the answer (DeadlineExceeded); a non-2xx answer or unreadable results are an
/// EvaluationError naming the endpoint.
class HttpServiceClient final : public query::eval::ServiceClient {
 public:
  explicit HttpServiceClient(std::vector<std::string> allow,
                             std::size_t maxAnswerBytes = 256u << 20);
  void check(const std::string& endpoint) const override;
  void call(const query::eval::ServiceCall& call, query::eval::ServiceSink& sink) const override;
  /// Requests sent so far (tests, metrics).
  std::uint64_t requests() const { return requests_.load(); }

 private:
  std::vector<std::string> allow_;
  std::size_t maxAnswerBytes_;
  mutable std::atomic<std::uint64_t> requests_{0};
  mutable std::atomic<std::uint64_t> blankScope_{0};
};

/// Parses a SPARQL 1.1 JSON results document into `sink` (also `typed-literal`, as Virtuoso
/// writes). Blank-node labels get `labelPrefix` in front (so that they meet no local blank
/// node). Throws query::EvaluationError when it is not one.
void readJsonResults(const std::string& body, const std::string& labelPrefix,
                     query::eval::ServiceSink& sink);

}  // namespace rkg::server
