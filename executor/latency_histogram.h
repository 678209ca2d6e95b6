// SPDX-License-Identifier: MIT
// A fixed-size histogram of durations in microseconds, for quantiles of a stream that never
// ends (a server's tick-to-commit latencies): memory does not grow with the count.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

namespace rkg::executor {

/// Values below 64 µs are counted exactly; above, each power of two is split into 32 buckets,
/// so a quantile is within 1/32 (3.1%) of the true value. The largest value is kept exactly.
class LatencyHistogram {
 public:
  void add(std::uint32_t micros) {
    ++counts_[bucket(micros)];
    ++count_;
    max_ = std::max(max_, micros);
  }
  std::uint64_t count() const { return count_; }
  std::uint32_t max() const { return max_; }

  /// The q-quantile (0..1) in microseconds: the upper bound of the bucket that holds the
  /// ceil(q * count)-th smallest value (the exact maximum for the last), 0 when empty.
  double quantile(double q) const {
    if (count_ == 0) return 0;
    const double want = std::clamp(q, 0.0, 1.0) * static_cast<double>(count_);
    const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(want + 0.999999));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < counts_.size(); ++b) {
      seen += counts_[b];
      if (seen >= rank) return std::min<double>(upperBound(b), max_);
    }
    return max_;
  }

 private:
  static constexpr int kSubBits = 5;                       // 32 buckets per power of two
  static constexpr std::uint32_t kExact = 2u << kSubBits;  // 64: below, one bucket a value
  static constexpr std::size_t kBuckets = kExact + (32 - (kSubBits + 1)) * (1u << kSubBits);

  static std::size_t bucket(std::uint32_t v) {
    if (v < kExact) return v;
    const int top = 31 - std::countl_zero(v);  // >= kSubBits + 1
    const std::uint32_t sub = (v >> (top - kSubBits)) & ((1u << kSubBits) - 1);
    return kExact + static_cast<std::size_t>(top - (kSubBits + 1)) * (1u << kSubBits) + sub;
  }
  static double upperBound(std::size_t b) {
    if (b < kExact) return static_cast<double>(b);
    const std::size_t i = b - kExact;
    const int top = static_cast<int>(i >> kSubBits) + kSubBits + 1;
    const std::uint64_t sub = i & ((1u << kSubBits) - 1);
    const std::uint64_t low = (std::uint64_t{1} << top) + (sub << (top - kSubBits));
    return static_cast<double>(low + (std::uint64_t{1} << (top - kSubBits)) - 1);
  }

  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::uint32_t max_ = 0;
};

}  // namespace rkg::executor
