// SPDX-License-Identifier: MIT
// Time helpers every layer shares: proleptic Gregorian calendar days and thread CPU time.
#pragma once

#include <chrono>
#include <cstdint>

namespace rkg::storage {

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm; any year).
std::int64_t daysFromCivil(std::int64_t year, unsigned month, unsigned day);
/// The date of a day count from 1970-01-01 (the inverse of daysFromCivil).
void civilFromDays(std::int64_t days, std::int64_t& year, unsigned& month, unsigned& day);
/// Days in `month` (1-12) of `year`, leap years included.
unsigned daysInMonth(std::int64_t year, unsigned month);

/// CPU time the calling thread has used (CLOCK_THREAD_CPUTIME_ID).
std::chrono::nanoseconds threadCpuTime();
/// The same in seconds.
inline double threadCpuSeconds() { return std::chrono::duration<double>(threadCpuTime()).count(); }

}  // namespace rkg::storage
