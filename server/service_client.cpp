// SPDX-License-Identifier: MIT
// SERVICE over HTTP.
#include "server/service_client.h"

#include <httplib.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>

#include "query/error.h"
#include "server/protocol.h"

namespace rkg::server {

HttpServiceClient::HttpServiceClient(std::vector<std::string> allow, std::size_t maxAnswerBytes)
    : allow_(std::move(allow)), maxAnswerBytes_(maxAnswerBytes) {}

void HttpServiceClient::check(const std::string& endpoint) const {
  for (const auto& prefix : allow_)
    if (endpoint.compare(0, prefix.size(), prefix) == 0) return;
  throw ProtocolError(403, "SERVICE <" + endpoint + ">: endpoint not allowed" +
                               (allow_.empty() ? " (SERVICE is off: rkgd --service-allow PREFIX)"
                                               : " (not under any --service-allow prefix)"));
}

void HttpServiceClient::call(const query::eval::ServiceCall& call,
                             query::eval::ServiceSink& sink) const {
  check(call.endpoint);
  const std::string& url = call.endpoint;
  const auto schemeEnd = url.find("://");
  const auto pathStart =
      schemeEnd == std::string::npos ? std::string::npos : url.find('/', schemeEnd + 3);
  const std::string origin = url.substr(0, pathStart);
  const std::string path = pathStart == std::string::npos ? "/" : url.substr(pathStart);
  httplib::Client client(origin);
  if (!client.is_valid())
    throw query::EvaluationError("SERVICE <" + url + ">: not an endpoint this server can call");
  using Clock = std::chrono::steady_clock;
  std::chrono::milliseconds timeout(60000);
  if (call.deadline) {
    auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(*call.deadline - Clock::now());
    if (left.count() <= 0) throw query::DeadlineExceeded();
    timeout = std::min(timeout, left);
  }
  client.set_connection_timeout(timeout);
  client.set_read_timeout(timeout);
  client.set_write_timeout(timeout);
  client.set_follow_location(false);
  httplib::Headers headers{{"Accept", "application/sparql-results+json"}};
  httplib::Params form{{"query", call.query}};
  ++requests_;
  std::string body;
  bool tooLarge = false;
  auto res = client.Post(path, headers, httplib::detail::params_to_query_str(form),
                         "application/x-www-form-urlencoded");
  if (!res) {
    if (call.deadline && Clock::now() >= *call.deadline) throw query::DeadlineExceeded();
    throw query::EvaluationError("SERVICE <" + url + ">: " + httplib::to_string(res.error()));
  }
  if (res->status < 200 || res->status >= 300)
    throw query::EvaluationError("SERVICE <" + url + ">: HTTP " + std::to_string(res->status) +
                                 ": " + res->body.substr(0, 200));
  if (res->body.size() > maxAnswerBytes_) tooLarge = true;
  if (tooLarge)
    throw query::LimitExceeded(
        "service-answer-bytes", maxAnswerBytes_,
        "SERVICE <" + url + ">: an answer of " + std::to_string(res->body.size()) + " bytes");
  readJsonResults(res->body, "svc" + std::to_string(++blankScope_) + "_", sink);
}

void readJsonResults(const std::string& body, const std::string& labelPrefix,
                     query::eval::ServiceSink& sink) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(body);
  } catch (const std::exception& e) {
    throw query::EvaluationError(std::string("SERVICE: the answer is no SPARQL JSON results: ") +
                                 e.what());
  }
  try {
    std::vector<std::string> vars;
    for (const auto& v : doc.at("head").value("vars", nlohmann::json::array()))
      vars.push_back(v.get<std::string>());
    sink.variables(vars);
    std::vector<std::optional<storage::Term>> row(vars.size());
    if (!doc.contains("results")) return;  // an ASK answer: no solutions
    for (const auto& b : doc.at("results").at("bindings")) {
      for (std::size_t i = 0; i < vars.size(); ++i) {
        row[i].reset();
        auto it = b.find(vars[i]);
        if (it == b.end()) continue;
        const std::string type = it->at("type").get<std::string>();
        const std::string value = it->at("value").get<std::string>();
        if (type == "uri") {
          row[i] = storage::Term::iri(value);
        } else if (type == "bnode") {
          row[i] = storage::Term::blank(labelPrefix + value);
        } else if (type == "literal" || type == "typed-literal") {
          if (auto lang = it->find("xml:lang"); lang != it->end())
            row[i] = storage::Term::langLiteral(value, lang->get<std::string>());
          else if (auto dt = it->find("datatype"); dt != it->end())
            row[i] = storage::Term::literal(value, dt->get<std::string>());
          else
            row[i] = storage::Term::literal(value);
        } else {
          throw query::EvaluationError("SERVICE: a binding of type '" + type + "'");
        }
      }
      sink.row(row);
    }
  } catch (const nlohmann::json::exception& e) {
    throw query::EvaluationError(std::string("SERVICE: unreadable SPARQL JSON results: ") +
                                 e.what());
  }
}

}  // namespace rkg::server
