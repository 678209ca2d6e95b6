// SPDX-License-Identifier: MIT
// Date, time and duration values after XML Schema 1.1 Part 2 and XPath F&O.
#include "query/expr/datetime.h"

#include <charconv>
#include <cstdint>

#include "storage/clock.h"

namespace rkg::query::expr {

using storage::civilFromDays;
using storage::daysFromCivil;
using storage::daysInMonth;

__extension__ typedef __int128 i128;

namespace {

/// Years are limited so that instants fit an int64 of seconds comfortably.
constexpr std::int64_t kMaxYear = 999999999;

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// Exactly n digits at s[i..].
bool fixedDigits(std::string_view s, std::size_t& i, int n, int& out) {
  if (i + static_cast<std::size_t>(n) > s.size()) return false;
  int v = 0;
  for (int k = 0; k < n; ++k) {
    char c = s[i + static_cast<std::size_t>(k)];
    if (!isDigit(c)) return false;
    v = v * 10 + (c - '0');
  }
  i += static_cast<std::size_t>(n);
  out = v;
  return true;
}

bool parseYear(std::string_view s, std::size_t& i, std::int64_t& year) {
  bool neg = false;
  if (i < s.size() && s[i] == '-') {
    neg = true;
    ++i;
  }
  std::size_t a = i;
  while (i < s.size() && isDigit(s[i])) ++i;
  std::size_t n = i - a;
  if (n < 4) return false;
  if (n > 4 && s[a] == '0') return false;
  if (n > 9) return false;  // beyond kMaxYear
  std::int64_t y = 0;
  for (std::size_t k = a; k < i; ++k) y = y * 10 + (s[k] - '0');
  year = neg ? -y : y;
  return true;
}

bool parseFraction(std::string_view s, std::size_t& i, std::uint64_t& frac) {
  frac = 0;
  if (i >= s.size() || s[i] != '.') return true;
  ++i;
  std::size_t a = i;
  std::uint64_t unit = kFracUnit / 10;
  while (i < s.size() && isDigit(s[i])) {
    if (unit > 0) {
      frac += static_cast<std::uint64_t>(s[i] - '0') * unit;
      unit /= 10;
    }
    ++i;
  }
  return i > a;
}

bool parseTz(std::string_view s, std::size_t& i, DateTime& v) {
  if (i == s.size()) return true;
  if (s[i] == 'Z') {
    ++i;
    v.hasTz = true;
    v.tzMinutes = 0;
    return i == s.size();
  }
  if (s[i] != '+' && s[i] != '-') return false;
  bool neg = s[i] == '-';
  ++i;
  int h, m;
  if (!fixedDigits(s, i, 2, h) || i >= s.size() || s[i] != ':') return false;
  ++i;
  if (!fixedDigits(s, i, 2, m)) return false;
  if (m > 59 || h > 14 || (h == 14 && m != 0)) return false;
  v.hasTz = true;
  v.tzMinutes = static_cast<std::int16_t>((neg ? -1 : 1) * (h * 60 + m));
  return i == s.size();
}

bool parseDatePart(std::string_view s, std::size_t& i, DateTime& v) {
  int mo, d;
  if (!parseYear(s, i, v.year)) return false;
  if (i >= s.size() || s[i] != '-') return false;
  ++i;
  if (!fixedDigits(s, i, 2, mo) || i >= s.size() || s[i] != '-') return false;
  ++i;
  if (!fixedDigits(s, i, 2, d)) return false;
  if (mo < 1 || mo > 12 || d < 1 || static_cast<unsigned>(d) > daysInMonth(v.year, static_cast<unsigned>(mo)))
    return false;
  v.month = static_cast<std::uint8_t>(mo);
  v.day = static_cast<std::uint8_t>(d);
  return true;
}

/// hh:mm:ss(.s+)? ; sets `endOfDay` for 24:00:00.
bool parseTimePart(std::string_view s, std::size_t& i, DateTime& v, bool& endOfDay) {
  int h, m, sec;
  if (!fixedDigits(s, i, 2, h) || i >= s.size() || s[i] != ':') return false;
  ++i;
  if (!fixedDigits(s, i, 2, m) || i >= s.size() || s[i] != ':') return false;
  ++i;
  if (!fixedDigits(s, i, 2, sec)) return false;
  if (!parseFraction(s, i, v.frac)) return false;
  endOfDay = false;
  if (h == 24) {
    if (m != 0 || sec != 0 || v.frac != 0) return false;
    endOfDay = true;
    h = 0;
  }
  if (h > 23 || m > 59 || sec > 59) return false;
  v.hour = static_cast<std::uint8_t>(h);
  v.minute = static_cast<std::uint8_t>(m);
  v.second = static_cast<std::uint8_t>(sec);
  return true;
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

void appendPadded(std::string& out, std::int64_t v, int width) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  int n = static_cast<int>(r.ptr - buf);
  for (int k = n; k < width; ++k) out += '0';
  out.append(buf, static_cast<std::size_t>(n));
}

void appendFraction(std::string& out, std::uint64_t frac) {
  if (frac == 0) return;
  char buf[19];
  std::uint64_t f = frac;
  for (int k = 17; k >= 0; --k) {
    buf[k] = static_cast<char>('0' + f % 10);
    f /= 10;
  }
  int n = 18;
  while (n > 0 && buf[n - 1] == '0') --n;
  out += '.';
  out.append(buf, static_cast<std::size_t>(n));
}

i128 totalAtto(const DateTime::Instant& i) {
  return static_cast<i128>(i.seconds) * static_cast<i128>(kFracUnit) + static_cast<i128>(i.frac);
}

DateTime::Instant fromAtto(i128 t) {
  i128 unit = static_cast<i128>(kFracUnit);
  i128 s = t / unit, f = t % unit;
  if (f < 0) {
    f += unit;
    s -= 1;
  }
  return {static_cast<std::int64_t>(s), static_cast<std::uint64_t>(f)};
}

i128 durationAtto(const Duration& d) {
  return static_cast<i128>(d.seconds) * static_cast<i128>(kFracUnit) + static_cast<i128>(d.frac);
}

Duration durationFromAtto(i128 t, std::int64_t months, DurationKind kind) {
  i128 unit = static_cast<i128>(kFracUnit);
  Duration d;
  d.kind = kind;
  d.months = months;
  d.seconds = static_cast<std::int64_t>(t / unit);  // truncation keeps frac's sign = seconds'
  d.frac = static_cast<std::int64_t>(t % unit);
  return d;
}

}  // namespace

DateTime::Instant DateTime::instant(int defaultTzMinutes) const {
  std::int64_t days = kind == TemporalKind::Time ? daysFromCivil(1972, 12, 31) : daysFromCivil(year, month, day);
  int tz = hasTz ? tzMinutes : defaultTzMinutes;
  std::int64_t s = days * 86400 + hour * 3600 + minute * 60 + second - tz * 60;
  return {s, frac};
}

Decimal DateTime::secondsDecimal() const {
  Decimal s(static_cast<std::int64_t>(second));
  if (frac == 0) return s;
  return s + Decimal::fromScaled(static_cast<std::int64_t>(frac), 18);
}

DateTime DateTime::fromInstant(Instant i, TemporalKind kind, bool hasTz, int tzMinutes) {
  DateTime v;
  v.kind = kind;
  v.hasTz = hasTz;
  v.tzMinutes = static_cast<std::int16_t>(hasTz ? tzMinutes : 0);
  std::int64_t local = i.seconds + (hasTz ? tzMinutes : 0) * 60;
  std::int64_t days = floorDiv(local, 86400);
  std::int64_t sod = local - days * 86400;
  v.hour = static_cast<std::uint8_t>(sod / 3600);
  v.minute = static_cast<std::uint8_t>(sod / 60 % 60);
  v.second = static_cast<std::uint8_t>(sod % 60);
  v.frac = i.frac;
  unsigned m, d;
  civilFromDays(days, v.year, m, d);
  v.month = static_cast<std::uint8_t>(m);
  v.day = static_cast<std::uint8_t>(d);
  if (kind == TemporalKind::Time) {
    v.year = 1972;
    v.month = 12;
    v.day = 31;
  }
  if (kind == TemporalKind::Date) v.hour = v.minute = v.second = 0, v.frac = 0;
  return v;
}

std::optional<DateTime> parseDateTime(std::string_view s) {
  DateTime v;
  v.kind = TemporalKind::DateTime;
  std::size_t i = 0;
  if (!parseDatePart(s, i, v)) return std::nullopt;
  if (i >= s.size() || s[i] != 'T') return std::nullopt;
  ++i;
  bool endOfDay;
  if (!parseTimePart(s, i, v, endOfDay)) return std::nullopt;
  if (!parseTz(s, i, v)) return std::nullopt;
  if (endOfDay) {
    std::int64_t days = daysFromCivil(v.year, v.month, v.day) + 1;
    unsigned m, d;
    civilFromDays(days, v.year, m, d);
    v.month = static_cast<std::uint8_t>(m);
    v.day = static_cast<std::uint8_t>(d);
    if (v.year > kMaxYear) return std::nullopt;
  }
  return v;
}

std::optional<DateTime> parseDate(std::string_view s) {
  DateTime v;
  v.kind = TemporalKind::Date;
  std::size_t i = 0;
  if (!parseDatePart(s, i, v)) return std::nullopt;
  if (!parseTz(s, i, v)) return std::nullopt;
  return v;
}

std::optional<DateTime> parseTime(std::string_view s) {
  DateTime v;
  v.kind = TemporalKind::Time;
  std::size_t i = 0;
  bool endOfDay;
  if (!parseTimePart(s, i, v, endOfDay)) return std::nullopt;
  if (!parseTz(s, i, v)) return std::nullopt;
  return v;
}

void appendTimezone(std::string& out, const DateTime& v) {
  if (!v.hasTz) return;
  if (v.tzMinutes == 0) {
    out += 'Z';
    return;
  }
  int t = v.tzMinutes;
  out += t < 0 ? '-' : '+';
  if (t < 0) t = -t;
  appendPadded(out, t / 60, 2);
  out += ':';
  appendPadded(out, t % 60, 2);
}

void appendDateTime(std::string& out, const DateTime& v) {
  if (v.kind != TemporalKind::Time) {
    if (v.year < 0) out += '-';
    appendPadded(out, v.year < 0 ? -v.year : v.year, 4);
    out += '-';
    appendPadded(out, v.month, 2);
    out += '-';
    appendPadded(out, v.day, 2);
  }
  if (v.kind == TemporalKind::DateTime) out += 'T';
  if (v.kind != TemporalKind::Date) {
    appendPadded(out, v.hour, 2);
    out += ':';
    appendPadded(out, v.minute, 2);
    out += ':';
    appendPadded(out, v.second, 2);
    appendFraction(out, v.frac);
  }
  appendTimezone(out, v);
}

PartialOrder compareTemporal(const DateTime& a, const DateTime& b) {
  auto toOrder = [](std::strong_ordering o) {
    return o < 0 ? PartialOrder::Less : o > 0 ? PartialOrder::Greater : PartialOrder::Equal;
  };
  if (a.hasTz == b.hasTz) return toOrder(a.instant(0) <=> b.instant(0));
  // One side without a time zone may lie anywhere between +14:00 (earliest) and -14:00.
  if (a.hasTz) {
    auto p = a.instant(0);
    if (p < b.instant(14 * 60)) return PartialOrder::Less;
    if (p > b.instant(-14 * 60)) return PartialOrder::Greater;
    return PartialOrder::Indeterminate;
  }
  auto q = b.instant(0);
  if (a.instant(-14 * 60) < q) return PartialOrder::Less;
  if (a.instant(14 * 60) > q) return PartialOrder::Greater;
  return PartialOrder::Indeterminate;
}

std::strong_ordering totalOrderTemporal(const DateTime& a, const DateTime& b) {
  return a.instant(0) <=> b.instant(0);
}

std::optional<Duration> parseDuration(std::string_view s, DurationKind kind) {
  std::size_t i = 0;
  bool neg = false;
  if (i < s.size() && s[i] == '-') {
    neg = true;
    ++i;
  }
  if (i >= s.size() || s[i] != 'P') return std::nullopt;
  ++i;
  i128 months = 0, atto = 0;
  bool any = false, inTime = false, timeAny = false;
  // Designators must come in this order: Y M D T H M S.
  int lastRank = -1;
  while (i < s.size()) {
    if (s[i] == 'T') {
      if (inTime) return std::nullopt;
      inTime = true;
      lastRank = 3;
      ++i;
      continue;
    }
    std::size_t a = i;
    while (i < s.size() && isDigit(s[i])) ++i;
    if (i == a || i - a > 15) return std::nullopt;
    std::int64_t n = 0;
    for (std::size_t k = a; k < i; ++k) n = n * 10 + (s[k] - '0');
    std::uint64_t frac = 0;
    bool hasFrac = false;
    if (i < s.size() && s[i] == '.') {
      if (!inTime) return std::nullopt;
      hasFrac = true;
      if (!parseFraction(s, i, frac)) return std::nullopt;
    }
    if (i >= s.size()) return std::nullopt;
    char d = s[i++];
    int rank;
    if (!inTime) {
      rank = d == 'Y' ? 0 : d == 'M' ? 1 : d == 'D' ? 2 : -1;
    } else {
      rank = d == 'H' ? 4 : d == 'M' ? 5 : d == 'S' ? 6 : -1;
    }
    if (rank < 0 || rank <= lastRank) return std::nullopt;
    if (hasFrac && rank != 6) return std::nullopt;
    lastRank = rank;
    any = true;
    if (inTime) timeAny = true;
    i128 unit = static_cast<i128>(kFracUnit);
    switch (rank) {
      case 0: months += static_cast<i128>(n) * 12; break;
      case 1: months += n; break;
      case 2: atto += static_cast<i128>(n) * 86400 * unit; break;
      case 4: atto += static_cast<i128>(n) * 3600 * unit; break;
      case 5: atto += static_cast<i128>(n) * 60 * unit; break;
      case 6: atto += static_cast<i128>(n) * unit + static_cast<i128>(frac); break;
    }
  }
  if (!any || (inTime && !timeAny)) return std::nullopt;
  // Keep seconds within an int64 (about 292 billion years).
  if (atto / static_cast<i128>(kFracUnit) > static_cast<i128>(INT64_MAX / 2)) return std::nullopt;
  if (kind == DurationKind::DayTime && months != 0) return std::nullopt;
  if (kind == DurationKind::YearMonth && (inTime || atto != 0)) return std::nullopt;
  if (kind == DurationKind::YearMonth) {
    // "P1D" is not a yearMonthDuration even with a zero value.
    for (char c : s)
      if (c == 'D') return std::nullopt;
  }
  if (kind == DurationKind::DayTime) {
    std::size_t t = s.find('T');
    std::string_view datePart = s.substr(0, t);
    for (char c : datePart)
      if (c == 'Y' || c == 'M') return std::nullopt;
  }
  if (neg) {
    months = -months;
    atto = -atto;
  }
  return durationFromAtto(atto, static_cast<std::int64_t>(months), kind);
}

void appendDuration(std::string& out, const Duration& d) {
  bool neg = d.months < 0 || d.seconds < 0 || d.frac < 0;
  if (d.isZero()) {
    out += d.kind == DurationKind::YearMonth ? "P0M" : "PT0S";
    return;
  }
  if (neg) out += '-';
  out += 'P';
  std::int64_t months = d.months < 0 ? -d.months : d.months;
  std::int64_t secs = d.seconds < 0 ? -d.seconds : d.seconds;
  std::uint64_t frac = static_cast<std::uint64_t>(d.frac < 0 ? -d.frac : d.frac);
  if (months / 12) appendPadded(out, months / 12, 1), out += 'Y';
  if (months % 12) appendPadded(out, months % 12, 1), out += 'M';
  std::int64_t days = secs / 86400, rest = secs % 86400;
  if (days) appendPadded(out, days, 1), out += 'D';
  if (rest || frac) {
    out += 'T';
    if (rest / 3600) appendPadded(out, rest / 3600, 1), out += 'H';
    if (rest / 60 % 60) appendPadded(out, rest / 60 % 60, 1), out += 'M';
    if (rest % 60 || frac) {
      appendPadded(out, rest % 60, 1);
      appendFraction(out, frac);
      out += 'S';
    }
  }
}

std::optional<Duration> subtractTemporal(const DateTime& a, const DateTime& b) {
  if (a.kind != b.kind) return std::nullopt;
  i128 diff = totalAtto(a.instant(0)) - totalAtto(b.instant(0));
  return durationFromAtto(diff, 0, DurationKind::DayTime);
}

std::optional<DateTime> addDuration(const DateTime& a, const Duration& d, int sign) {
  // Beyond the supported years anyway; keeps the instant arithmetic in range.
  if (d.seconds > INT64_MAX / 4 || d.seconds < -(INT64_MAX / 4) || d.months > kMaxYear * 24 ||
      d.months < -kMaxYear * 24)
    return std::nullopt;
  std::int64_t months = sign * d.months;
  i128 atto = sign * durationAtto(d);
  if (a.kind == TemporalKind::Time) {
    if (months != 0) return std::nullopt;
    i128 day = static_cast<i128>(86400) * static_cast<i128>(kFracUnit);
    // Time values wrap around the day; work on the local time of day.
    i128 local = (static_cast<i128>(a.hour) * 3600 + a.minute * 60 + a.second) * static_cast<i128>(kFracUnit) +
                 static_cast<i128>(a.frac);
    local = ((local + atto) % day + day) % day;
    DateTime r = a;
    std::int64_t s = static_cast<std::int64_t>(local / static_cast<i128>(kFracUnit));
    r.frac = static_cast<std::uint64_t>(local % static_cast<i128>(kFracUnit));
    r.hour = static_cast<std::uint8_t>(s / 3600);
    r.minute = static_cast<std::uint8_t>(s / 60 % 60);
    r.second = static_cast<std::uint8_t>(s % 60);
    return r;
  }
  DateTime r = a;
  if (months != 0) {
    i128 total = static_cast<i128>(a.year) * 12 + (a.month - 1) + months;
    i128 y = total >= 0 ? total / 12 : -((-total + 11) / 12);
    i128 m = total - y * 12;
    if (y > kMaxYear || y < -kMaxYear) return std::nullopt;
    r.year = static_cast<std::int64_t>(y);
    r.month = static_cast<std::uint8_t>(m + 1);
    unsigned dim = daysInMonth(r.year, r.month);
    if (r.day > dim) r.day = static_cast<std::uint8_t>(dim);
  }
  if (atto != 0) {
    // Date values move their starting instant and keep their time zone.
    auto moved = fromAtto(totalAtto(r.instant(0)) + atto);
    r = DateTime::fromInstant(moved, a.kind, a.hasTz, a.tzMinutes);
    if (r.year > kMaxYear || r.year < -kMaxYear) return std::nullopt;
  }
  return r;
}

std::optional<Duration> addDurations(const Duration& a, const Duration& b, int sign) {
  if (a.kind != b.kind || a.kind == DurationKind::Duration) return std::nullopt;
  std::int64_t m;
  if (__builtin_add_overflow(a.months, sign * b.months, &m)) return std::nullopt;
  i128 total = durationAtto(a) + sign * durationAtto(b);
  if (total / static_cast<i128>(kFracUnit) > static_cast<i128>(INT64_MAX / 2) ||
      total / static_cast<i128>(kFracUnit) < -static_cast<i128>(INT64_MAX / 2))
    return std::nullopt;
  i128 atto = durationAtto(a) + sign * durationAtto(b);
  std::int64_t months = a.months + sign * b.months;
  return durationFromAtto(atto, months, a.kind);
}

}  // namespace rkg::query::expr
