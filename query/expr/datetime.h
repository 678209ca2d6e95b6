// SPDX-License-Identifier: MIT
// xsd:dateTime, xsd:date, xsd:time and the xsd:duration family: parsing, canonical forms,
// the XSD partial order with time zones, component extraction and date arithmetic.
#pragma once

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "query/expr/decimal.h"

namespace rkg::query::expr {

enum class TemporalKind : std::uint8_t { DateTime, Date, Time };

/// Fractions of a second are kept to 18 digits (attoseconds); further digits are dropped.
inline constexpr std::uint64_t kFracUnit = 1000000000000000000ULL;

struct DateTime {
  TemporalKind kind = TemporalKind::DateTime;
  std::int64_t year = 1972;  // astronomical numbering: 0 is 1 BCE (XSD 1.1)
  std::uint8_t month = 12;   // 1..12
  std::uint8_t day = 31;     // 1..31
  std::uint8_t hour = 0;     // 0..23 (24:00:00 is normalised to the next day)
  std::uint8_t minute = 0;
  std::uint8_t second = 0;
  std::uint64_t frac = 0;  // units of 1e-18 s
  bool hasTz = false;
  std::int16_t tzMinutes = 0;  // -840..840

  /// Seconds of the time-line instant (tz-less values taken at `defaultTzMinutes`).
  struct Instant {
    std::int64_t seconds;
    std::uint64_t frac;
    auto operator<=>(const Instant&) const = default;
  };
  Instant instant(int defaultTzMinutes = 0) const;
  /// The seconds field with its fraction as an exact decimal (fn:seconds-from-dateTime).
  Decimal secondsDecimal() const;
  /// Built from a time-line instant, shown in the given time zone (or none).
  static DateTime fromInstant(Instant i, TemporalKind kind, bool hasTz, int tzMinutes);
};

/// Strict XSD lexical forms (no surrounding whitespace).
std::optional<DateTime> parseDateTime(std::string_view s);
std::optional<DateTime> parseDate(std::string_view s);
std::optional<DateTime> parseTime(std::string_view s);
/// The canonical lexical form of the value's kind (Z for +00:00, no trailing fraction zeros).
void appendDateTime(std::string& out, const DateTime& v);
/// The time zone as "Z", "-08:00" or "" (SPARQL TZ()).
void appendTimezone(std::string& out, const DateTime& v);

enum class PartialOrder : std::uint8_t { Less, Equal, Greater, Indeterminate };
/// XSD's order between two values of the same kind: values with and without a time zone
/// are compared over the ±14:00 range, and Indeterminate when that does not decide.
PartialOrder compareTemporal(const DateTime& a, const DateTime& b);
/// A total order for sorting: tz-less values taken as UTC.
std::strong_ordering totalOrderTemporal(const DateTime& a, const DateTime& b);

enum class DurationKind : std::uint8_t { Duration, DayTime, YearMonth };

/// A duration: months and seconds carry the same sign.
struct Duration {
  DurationKind kind = DurationKind::Duration;
  std::int64_t months = 0;
  std::int64_t seconds = 0;
  std::int64_t frac = 0;  // units of 1e-18 s, same sign as seconds, |frac| < kFracUnit
  bool operator==(const Duration& o) const {
    return months == o.months && seconds == o.seconds && frac == o.frac;
  }
  bool isZero() const { return months == 0 && seconds == 0 && frac == 0; }
};

std::optional<Duration> parseDuration(std::string_view s, DurationKind kind);
void appendDuration(std::string& out, const Duration& d);

/// dateTime - dateTime (and date - date, time - time) as a dayTimeDuration.
std::optional<Duration> subtractTemporal(const DateTime& a, const DateTime& b);
/// dateTime/date/time + duration (sign -1 subtracts). Months are added first, with the day
/// clamped to the month's length, then seconds. Time values only take day-time durations.
std::optional<DateTime> addDuration(const DateTime& a, const Duration& d, int sign);
/// Duration + duration of the same kind (sign -1 subtracts).
std::optional<Duration> addDurations(const Duration& a, const Duration& b, int sign);

}  // namespace rkg::query::expr
