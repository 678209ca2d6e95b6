// SPDX-License-Identifier: MIT
// Counters and latency histograms, rendered in the Prometheus text exposition format.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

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

  void record(Kind kind, int status, double seconds);
  /// The Prometheus text of the counters above (the server appends store and writer gauges).
  std::string render() const;
};

}  // namespace rkg::server
