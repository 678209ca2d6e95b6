// SPDX-License-Identifier: MIT
// Counters and latency histograms, rendered in the Prometheus text exposition format.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace rkg::server {

/// A latency histogram with fixed buckets (seconds), safe to observe from any thread.
class Histogram {
 public:
  static constexpr std::array<double, 12> kBounds{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                  0.05,   0.1,   0.25,   0.5,   1,    5};
  void observe(double seconds);
  /// Appends the _bucket/_sum/_count lines of `name` with the label set `labels` ("" or
  /// `kind="query"`).
  void render(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  std::array<std::atomic<std::uint64_t>, kBounds.size() + 1> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> micros_{0};
};

/// What /metrics reports; the server updates it as requests finish.
struct Metrics {
  enum Kind { Query, Update, GraphRead, GraphWrite, Other, kKinds };
  std::array<std::atomic<std::uint64_t>, kKinds> requests{};
  std::array<std::atomic<std::uint64_t>, kKinds> errors{};  ///< answered 4xx/5xx
  std::array<Histogram, kKinds> latency;
  std::atomic<std::uint64_t> rejectedBusy{0};  ///< 503s for too many concurrent queries
  std::atomic<int> queriesRunning{0};
  std::atomic<std::uint64_t> queriesHere{0};  ///< queries run on the HTTP thread

  void record(Kind kind, int status, double seconds);
  /// The Prometheus text of the counters above and of every registered gauge (the server
  /// appends store and writer figures).
  std::string render() const;

  /// Registers a value that is read each time /metrics is rendered, e.g. executor state:
  ///   metrics.addGauge("rkg_executor_running", "1 while a task runs.", [&] { return ...; });
  /// `labels` (`state="queued"`) lets several values share one family; HELP and TYPE are
  /// written once per family. `read` runs on an HTTP thread: it must be thread-safe and quick.
  void addGauge(std::string family, std::string help, std::function<double()> read,
                std::string labels = {});
  /// The same for a monotonically increasing value (TYPE counter).
  void addCounter(std::string family, std::string help, std::function<double()> read,
                  std::string labels = {});
  /// True when a gauge or counter of this family is registered.
  bool hasFamily(const std::string& family) const;

 private:
  struct Callback {
    std::string family, help, labels;
    bool counter;
    std::function<double()> read;
  };
  void add(Callback c);
  mutable std::mutex callbacksMu_;
  std::vector<Callback> callbacks_;
};

}  // namespace rkg::server
