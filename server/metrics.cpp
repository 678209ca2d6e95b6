// SPDX-License-Identifier: MIT
// Prometheus rendering of rkgd's counters.
#include "server/metrics.h"

#include <cstdio>

namespace rkg::server {
namespace {
const char* const kKindNames[] = {"query", "update", "graph_read", "graph_write", "other"};

/// `%g` keeps bucket bounds short; gauges get 15 digits so that counts stay exact.
std::string number(double v, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
}  // namespace

void Histogram::observe(double seconds) {
  std::size_t i = 0;
  while (i < kBounds.size() && seconds > kBounds[i]) ++i;
  buckets_[i].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  micros_.fetch_add(static_cast<std::uint64_t>(seconds * 1e6), std::memory_order_relaxed);
}

void Histogram::render(std::string& out, const std::string& name, const std::string& labels) const {
  std::string sep = labels.empty() ? "" : ",";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i <= kBounds.size(); ++i) {
    cumulative += buckets_[i].load(std::memory_order_relaxed);
    std::string le = i < kBounds.size() ? number(kBounds[i]) : "+Inf";
    out += name + "_bucket{" + labels + sep + "le=\"" + le + "\"} " + std::to_string(cumulative) +
           "\n";
  }
  std::string braces = labels.empty() ? "" : "{" + labels + "}";
  out += name + "_sum" + braces + " " + number(micros_.load() / 1e6) + "\n";
  out += name + "_count" + braces + " " + std::to_string(count_.load()) + "\n";
}

void Metrics::record(Kind kind, int status, double seconds) {
  requests[kind].fetch_add(1, std::memory_order_relaxed);
  if (status >= 400) errors[kind].fetch_add(1, std::memory_order_relaxed);
  latency[kind].observe(seconds);
}

std::string Metrics::render() const {
  std::string out;
  out +=
      "# HELP rkg_requests_total HTTP requests answered, by kind.\n# TYPE rkg_requests_total "
      "counter\n";
  for (int k = 0; k < kKinds; ++k)
    out += std::string("rkg_requests_total{kind=\"") + kKindNames[k] + "\"} " +
           std::to_string(requests[k].load()) + "\n";
  out +=
      "# HELP rkg_request_errors_total Requests answered with 4xx or 5xx, by kind.\n# TYPE "
      "rkg_request_errors_total counter\n";
  for (int k = 0; k < kKinds; ++k)
    out += std::string("rkg_request_errors_total{kind=\"") + kKindNames[k] + "\"} " +
           std::to_string(errors[k].load()) + "\n";
  out +=
      "# HELP rkg_request_duration_seconds Request latency, by kind.\n# TYPE "
      "rkg_request_duration_seconds histogram\n";
  for (int k = 0; k < kKinds; ++k)
    latency[k].render(out, "rkg_request_duration_seconds",
                      std::string("kind=\"") + kKindNames[k] + "\"");
  out +=
      "# HELP rkg_queries_running Queries being answered now.\n# TYPE rkg_queries_running gauge\n";
  out += "rkg_queries_running " + std::to_string(queriesRunning.load()) + "\n";
  out +=
      "# HELP rkg_queries_rejected_total Queries refused with 503 (too many at once).\n# TYPE "
      "rkg_queries_rejected_total counter\n";
  out += "rkg_queries_rejected_total " + std::to_string(rejectedBusy.load()) + "\n";
  out +=
      "# HELP rkg_queries_on_http_thread_total Queries known to be cheap, answered on the HTTP "
      "thread without a query thread.\n# TYPE rkg_queries_on_http_thread_total counter\n";
  out += "rkg_queries_on_http_thread_total " + std::to_string(queriesHere.load()) + "\n";
  std::lock_guard lock(callbacksMu_);
  std::vector<bool> done(callbacks_.size(), false);
  for (std::size_t i = 0; i < callbacks_.size(); ++i) {
    if (done[i]) continue;
    const Callback& head = callbacks_[i];
    out += "# HELP " + head.family + " " + head.help + "\n# TYPE " + head.family + " " +
           (head.counter ? "counter" : "gauge") + "\n";
    for (std::size_t j = i; j < callbacks_.size(); ++j) {
      const Callback& c = callbacks_[j];
      if (done[j] || c.family != head.family) continue;
      done[j] = true;
      double v = 0;
      try {
        v = c.read();
      } catch (...) {  // a failing probe must not take /metrics down
        continue;
      }
      out += c.family + (c.labels.empty() ? "" : "{" + c.labels + "}") + " " + number(v, 15) + "\n";
    }
  }
  return out;
}

void Metrics::add(Callback c) {
  std::lock_guard lock(callbacksMu_);
  callbacks_.push_back(std::move(c));
}

void Metrics::addGauge(std::string family, std::string help, std::function<double()> read,
                       std::string labels) {
  add({std::move(family), std::move(help), std::move(labels), false, std::move(read)});
}

void Metrics::addCounter(std::string family, std::string help, std::function<double()> read,
                         std::string labels) {
  add({std::move(family), std::move(help), std::move(labels), true, std::move(read)});
}

bool Metrics::hasFamily(const std::string& family) const {
  std::lock_guard lock(callbacksMu_);
  for (const auto& c : callbacks_)
    if (c.family == family) return true;
  return false;
}

}  // namespace rkg::server
