// SPDX-License-Identifier: MIT
// The shared time helpers: calendar days both ways, month lengths, thread CPU time.
#include "storage/clock.h"

#include <gtest/gtest.h>

using namespace rkg::storage;

TEST(Clock, DaysFromCivilKnownDates) {
  EXPECT_EQ(daysFromCivil(1970, 1, 1), 0);
  EXPECT_EQ(daysFromCivil(1969, 12, 31), -1);
  EXPECT_EQ(daysFromCivil(2000, 3, 1), 11017);
  EXPECT_EQ(daysFromCivil(2026, 12, 23), 20810);
  EXPECT_EQ(daysFromCivil(1, 1, 1), -719162);
  EXPECT_EQ(daysFromCivil(0, 3, 1), -719468);  // the algorithm's epoch: year 0 is a leap year
}

TEST(Clock, CivilFromDaysInvertsDaysFromCivil) {
  // Every day of four centuries either side of the epoch, and far years (xsd:dateTime allows
  // any year).
  for (std::int64_t days = -146097 * 4; days <= 146097 * 4; ++days) {
    std::int64_t y;
    unsigned m, d;
    civilFromDays(days, y, m, d);
    ASSERT_GE(m, 1u);
    ASSERT_LE(m, 12u);
    ASSERT_GE(d, 1u);
    ASSERT_LE(d, daysInMonth(y, m));
    ASSERT_EQ(daysFromCivil(y, m, d), days) << y << "-" << m << "-" << d;
  }
  std::int64_t y;
  unsigned m, d;
  civilFromDays(daysFromCivil(-12345, 2, 29), y, m, d);  // -12345 % 4 != 0: no Feb 29th ...
  EXPECT_EQ(y, -12345);
  EXPECT_EQ(m, 3u);  // ... so it is March 1st
  EXPECT_EQ(d, 1u);
  civilFromDays(daysFromCivil(100000, 12, 31), y, m, d);
  EXPECT_EQ(y, 100000);
  EXPECT_EQ(m, 12u);
  EXPECT_EQ(d, 31u);
}

TEST(Clock, MonthLengths) {
  EXPECT_EQ(daysInMonth(2024, 2), 29u);
  EXPECT_EQ(daysInMonth(2023, 2), 28u);
  EXPECT_EQ(daysInMonth(1900, 2), 28u);
  EXPECT_EQ(daysInMonth(2000, 2), 29u);
  EXPECT_EQ(daysInMonth(-4, 2), 29u);
  EXPECT_EQ(daysInMonth(2023, 4), 30u);
  EXPECT_EQ(daysInMonth(2023, 12), 31u);
}

TEST(Clock, ThreadCpuTimeGrowsWithWork) {
  const auto t0 = threadCpuTime();
  volatile std::uint64_t x = 0;
  while (threadCpuTime() - t0 < std::chrono::milliseconds(5)) x = x + 1;
  const double s = threadCpuSeconds();
  EXPECT_GE(s, std::chrono::duration<double>(t0).count() + 0.005);
}
