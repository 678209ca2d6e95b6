// SPDX-License-Identifier: MIT
// Inline encodings of canonical integers, UTC dateTimes and booleans.
#include "storage/term_id.h"

#include <charconv>

#include "storage/clock.h"

namespace rkg::storage {

namespace {

constexpr std::int64_t kMaxInline = (std::int64_t{1} << 59) - 1;

TermId pack(std::int64_t payload, IdTag tag) {
  return static_cast<TermId>(payload * 8) | static_cast<TermId>(tag);
}
std::int64_t unpack(TermId id) { return static_cast<std::int64_t>(id) >> 3; }

bool digits(std::string_view s, size_t pos, size_t n, int& out) {
  if (pos + n > s.size()) return false;
  out = 0;
  for (size_t i = pos; i < pos + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    out = out * 10 + (s[i] - '0');
  }
  return true;
}

std::optional<TermId> inlineInteger(std::string_view s) {
  if (s.empty() || s.size() > 19) return std::nullopt;
  size_t start = s[0] == '-' ? 1 : 0;
  if (start == s.size()) return std::nullopt;
  if (s[start] == '0' && (s.size() > start + 1 || start == 1)) return std::nullopt;  // 007, -0
  std::int64_t v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  if (v > kMaxInline || v < -kMaxInline) return std::nullopt;
  return pack(v, IdTag::Integer);
}

// Canonical-enough UTC dateTime: YYYY-MM-DDThh:mm:ss[.f{1,3}]Z, year 0001..9999.
std::optional<TermId> inlineDateTime(std::string_view s) {
  int y, mo, d, h, mi, se;
  if (s.size() < 20 || !digits(s, 0, 4, y) || s[4] != '-' || !digits(s, 5, 2, mo) || s[7] != '-' ||
      !digits(s, 8, 2, d) || s[10] != 'T' || !digits(s, 11, 2, h) || s[13] != ':' ||
      !digits(s, 14, 2, mi) || s[16] != ':' || !digits(s, 17, 2, se))
    return std::nullopt;
  if (y < 1 || mo < 1 || mo > 12 || d < 1 || d > static_cast<int>(daysInMonth(y, mo)) || h > 23 ||
      mi > 59 || se > 59)
    return std::nullopt;
  size_t pos = 19;
  int fracDigits = 0, frac = 0;
  if (s[pos] == '.') {
    ++pos;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
      if (++fracDigits > 3) return std::nullopt;
      frac = frac * 10 + (s[pos] - '0');
      ++pos;
    }
    if (fracDigits == 0) return std::nullopt;
  }
  if (pos + 1 != s.size() || s[pos] != 'Z') return std::nullopt;
  for (int i = fracDigits; i < 3; ++i) frac *= 10;
  std::int64_t ms = (daysFromCivil(y, mo, d) * 86400 + h * 3600 + mi * 60 + se) * 1000 + frac;
  return pack(ms * 4 + fracDigits, IdTag::DateTime);
}

}  // namespace

std::optional<TermId> inlineId(const TermView& t) {
  if (t.kind != TermKind::Literal || !t.lang.empty()) return std::nullopt;
  if (t.datatype == vocab::kXsdInteger) return inlineInteger(t.value);
  if (t.datatype == vocab::kXsdDateTime) return inlineDateTime(t.value);
  if (t.datatype == vocab::kXsdBoolean) {
    if (t.value == "true") return pack(1, IdTag::Boolean);
    if (t.value == "false") return pack(0, IdTag::Boolean);
  }
  return std::nullopt;
}

IdTag dictionaryTag(const TermView& t) {
  switch (t.kind) {
    case TermKind::Iri:
      return IdTag::Iri;
    case TermKind::Blank:
      return IdTag::Blank;
    case TermKind::Literal:
      return !t.lang.empty() || t.datatype.empty() || t.datatype == vocab::kXsdString
                 ? IdTag::StringLiteral
                 : IdTag::TypedLiteral;
  }
  return IdTag::Iri;
}

std::int64_t inlineInteger(TermId id) { return unpack(id); }
std::int64_t inlineDateTimeMillis(TermId id) { return unpack(id) >> 2; }

Term inlineTerm(TermId id) {
  switch (idTag(id)) {
    case IdTag::Integer:
      return Term::literal(std::to_string(unpack(id)), vocab::kXsdInteger);
    case IdTag::Boolean:
      return Term::literal(unpack(id) ? "true" : "false", vocab::kXsdBoolean);
    case IdTag::DateTime: {
      std::int64_t payload = unpack(id);
      int fracDigits = static_cast<int>(payload & 3);
      std::int64_t ms = payload >> 2;
      std::int64_t secs = ms >= 0 ? ms / 1000 : (ms - 999) / 1000;
      int frac = static_cast<int>(ms - secs * 1000);
      std::int64_t days = secs >= 0 ? secs / 86400 : (secs - 86399) / 86400;
      int sod = static_cast<int>(secs - days * 86400);
      std::int64_t y;
      unsigned m, d;
      civilFromDays(days, y, m, d);
      // Written by hand: snprintf cost ~3,000 instructions a term (CONSTRUCT answers
      // decode hundreds of timestamps). Years are 0001..9999 (inlineDateTime's range).
      char buf[24];
      auto put = [&buf](int at, unsigned v, int width) {
        for (int i = at + width - 1; i >= at; --i, v /= 10)
          buf[i] = static_cast<char>('0' + v % 10);
      };
      put(0, static_cast<unsigned>(y), 4);
      buf[4] = '-';
      put(5, m, 2);
      buf[7] = '-';
      put(8, d, 2);
      buf[10] = 'T';
      put(11, static_cast<unsigned>(sod / 3600), 2);
      buf[13] = ':';
      put(14, static_cast<unsigned>((sod / 60) % 60), 2);
      buf[16] = ':';
      put(17, static_cast<unsigned>(sod % 60), 2);
      int n = 19;
      if (fracDigits > 0) {
        buf[n++] = '.';
        put(n, static_cast<unsigned>(frac), 3);
        n += fracDigits;
      }
      buf[n++] = 'Z';
      std::string_view s(buf, static_cast<size_t>(n));
      return Term::literal(s, vocab::kXsdDateTime);
    }
    default:
      return Term{};
  }
}

std::pair<TermId, TermId> integerIdRange(std::int64_t lo, std::int64_t hi) {
  lo = std::max(lo, -kMaxInline);
  hi = std::min(hi, kMaxInline);
  return {pack(lo, IdTag::Integer), pack(hi, IdTag::Integer)};
}

std::pair<TermId, TermId> dateTimeIdRange(std::int64_t loMillis, std::int64_t hiMillis) {
  return {pack(loMillis * 4, IdTag::DateTime), pack(hiMillis * 4 + 3, IdTag::DateTime)};
}

}  // namespace rkg::storage
