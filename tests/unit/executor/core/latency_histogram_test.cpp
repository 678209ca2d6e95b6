// SPDX-License-Identifier: MIT
// The fixed-size latency histogram: quantiles within its stated precision of the exact ones.
#include "executor/latency_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using rkg::executor::LatencyHistogram;

namespace {
double exactQuantile(std::vector<std::uint32_t> v, double q) {
  std::sort(v.begin(), v.end());
  auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(k, 1, v.size()) - 1];
}
}  // namespace

TEST(LatencyHistogram, EmptyIsZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.quantile(0.99), 0);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  LatencyHistogram h;
  for (std::uint32_t v = 0; v < 64; ++v) h.add(v);
  EXPECT_EQ(h.count(), 64u);
  EXPECT_EQ(h.quantile(0.5), 31);
  EXPECT_EQ(h.quantile(1.0), 63);
  EXPECT_EQ(h.quantile(0.0), 0);
}

TEST(LatencyHistogram, QuantilesOfALongTailWithinThreePercent) {
  // Latencies like a writer's: mostly a few hundred microseconds, a tail to seconds.
  std::mt19937 rng(7);
  std::lognormal_distribution<double> dist(std::log(300.0), 1.2);
  std::vector<std::uint32_t> values;
  LatencyHistogram h;
  for (int i = 0; i < 200000; ++i) {
    const auto v = static_cast<std::uint32_t>(std::min(dist(rng), 4e9));
    values.push_back(v);
    h.add(v);
  }
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const double exact = exactQuantile(values, q);
    EXPECT_GE(h.quantile(q), exact) << q;  // the bucket's upper bound
    EXPECT_LE(h.quantile(q), exact * (1 + 1.0 / 32) + 1) << q;
  }
  EXPECT_EQ(h.quantile(1.0), *std::max_element(values.begin(), values.end()));
  EXPECT_EQ(h.max(), *std::max_element(values.begin(), values.end()));
}

TEST(LatencyHistogram, TheLargestValuesHaveBuckets) {
  LatencyHistogram h;
  h.add(UINT32_MAX);
  h.add(1u << 31);
  EXPECT_EQ(h.quantile(0.5), static_cast<double>((1u << 31) + (1u << 26) - 1));
  EXPECT_EQ(h.quantile(1.0), static_cast<double>(UINT32_MAX));
}
