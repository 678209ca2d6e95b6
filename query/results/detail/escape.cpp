// SPDX-License-Identifier: MIT
// Escaping for JSON, XML, CSV and TSV output.
#include "query/results/detail/escape.h"

#include <array>
#include <cstdint>

#include "storage/term.h"

namespace rkg::query::results::escape {

namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD

// Byte classes: 0 plain ASCII, copied; 1 needs attention in the format at hand; 2 non-ASCII.
enum : std::uint8_t { kPlain = 0, kSpecial = 1, kHigh = 2 };

constexpr std::array<std::uint8_t, 256> makeTable(std::string_view specials, bool controls) {
  std::array<std::uint8_t, 256> t{};
  for (int c = 0; c < 256; ++c) {
    if (c >= 0x80)
      t[c] = kHigh;
    else if (controls && c < 0x20)
      t[c] = kSpecial;
  }
  for (char c : specials) t[static_cast<unsigned char>(c)] = kSpecial;
  return t;
}

constexpr auto kJsonTable = makeTable("\"\\", true);
constexpr auto kXmlTextTable = makeTable("&<>", true);
constexpr auto kXmlAttrTable = makeTable("&<>\"", true);
constexpr auto kCsvTable = [] {
  std::array<std::uint8_t, 256> t{};
  for (char c : std::string_view(",\"\r\n")) t[static_cast<unsigned char>(c)] = kSpecial;
  return t;
}();
/// Copies the run of plain bytes starting at i; returns the index of the first other byte.
template <const std::array<std::uint8_t, 256>& Table>
inline std::size_t copyPlain(std::string& out, std::string_view s, std::size_t i) {
  std::size_t j = i;
  while (j < s.size() && Table[static_cast<unsigned char>(s[j])] == kPlain) ++j;
  if (j > i) out.append(s.data() + i, j - i);
  return j;
}

/// The code point of the well-formed sequence of length n at s[i].
char32_t decode(std::string_view s, std::size_t i, std::size_t n) {
  auto b = [&](std::size_t k) {
    return static_cast<char32_t>(static_cast<unsigned char>(s[i + k]));
  };
  switch (n) {
    case 2:
      return ((b(0) & 0x1F) << 6) | (b(1) & 0x3F);
    case 3:
      return ((b(0) & 0x0F) << 12) | ((b(1) & 0x3F) << 6) | (b(2) & 0x3F);
    case 4:
      return ((b(0) & 0x07) << 18) | ((b(1) & 0x3F) << 12) | ((b(2) & 0x3F) << 6) | (b(3) & 0x3F);
    default:
      return b(0);
  }
}

void appendXml(std::string& out, std::string_view s, bool attribute) {
  const auto& table = attribute ? kXmlAttrTable : kXmlTextTable;
  std::size_t i = 0;
  while (i < s.size()) {
    i = attribute ? copyPlain<kXmlAttrTable>(out, s, i) : copyPlain<kXmlTextTable>(out, s, i);
    if (i >= s.size()) break;
    unsigned char c = static_cast<unsigned char>(s[i]);
    if (table[c] == kHigh) {
      std::size_t n = utf8SequenceLength(s, i);
      if (n == 0) {
        out += kReplacement;
        ++i;
        continue;
      }
      char32_t cp = decode(s, i, n);
      if (cp == 0xFFFE || cp == 0xFFFF)
        out += kReplacement;
      else
        out.append(s.data() + i, n);
      i += n;
      continue;
    }
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\r':
        out += "&#13;";
        break;
      case '\n':
        if (attribute)
          out += "&#10;";
        else
          out += '\n';
        break;
      case '\t':
        if (attribute)
          out += "&#9;";
        else
          out += '\t';
        break;
      default:
        out += kReplacement;
        break;  // a C0 control XML 1.0 cannot carry
    }
    ++i;
  }
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// Turtle INTEGER: [+-]?[0-9]+
bool isTurtleInteger(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (!isDigit(s[i])) return false;
  return true;
}

/// Turtle DECIMAL: [+-]?[0-9]*\.[0-9]+
bool isTurtleDecimal(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  while (i < s.size() && isDigit(s[i])) ++i;
  if (i == s.size() || s[i] != '.') return false;
  ++i;
  std::size_t frac = i;
  while (i < s.size() && isDigit(s[i])) ++i;
  return i > frac && i == s.size();
}

/// Turtle DOUBLE: [+-]?([0-9]+\.[0-9]*EXPONENT | \.[0-9]+EXPONENT | [0-9]+EXPONENT)
bool isTurtleDouble(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t intStart = i;
  while (i < s.size() && isDigit(s[i])) ++i;
  std::size_t intDigits = i - intStart;
  std::size_t fracDigits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    std::size_t fracStart = i;
    while (i < s.size() && isDigit(s[i])) ++i;
    fracDigits = i - fracStart;
  }
  if (intDigits == 0 && fracDigits == 0) return false;
  if (i == s.size() || (s[i] != 'e' && s[i] != 'E')) return false;
  ++i;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t expStart = i;
  while (i < s.size() && isDigit(s[i])) ++i;
  return i > expStart && i == s.size();
}

}  // namespace

std::size_t utf8SequenceLength(std::string_view s, std::size_t i) {
  auto at = [&](std::size_t k) -> int {
    return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : -1;
  };
  auto cont = [&](std::size_t k, int lo = 0x80, int hi = 0xBF) {
    int b = at(k);
    return b >= lo && b <= hi;
  };
  int b0 = at(0);
  if (b0 < 0) return 0;
  if (b0 < 0x80) return 1;
  if (b0 < 0xC2) return 0;  // continuation byte or overlong 2-byte lead
  if (b0 <= 0xDF) return cont(1) ? 2 : 0;
  if (b0 == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
  if (b0 == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;  // no surrogates
  if (b0 <= 0xEF) return cont(1) && cont(2) ? 3 : 0;
  if (b0 == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
  if (b0 <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
  if (b0 == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
  return 0;
}

void appendJsonString(std::string& out, std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    i = copyPlain<kJsonTable>(out, s, i);
    if (i >= s.size()) break;
    unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      std::size_t n = utf8SequenceLength(s, i);
      if (n == 0) {
        out += kReplacement;
        ++i;
        continue;
      }
      if (n == 3 && c == 0xE2 && static_cast<unsigned char>(s[i + 1]) == 0x80 &&
          (static_cast<unsigned char>(s[i + 2]) == 0xA8 ||
           static_cast<unsigned char>(s[i + 2]) == 0xA9)) {
        out += static_cast<unsigned char>(s[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
      } else {
        out.append(s.data() + i, n);
      }
      i += n;
      continue;
    }
    storage::appendEscapedByte(out, c);
    ++i;
  }
}

void appendXmlText(std::string& out, std::string_view s) { appendXml(out, s, false); }
void appendXmlAttribute(std::string& out, std::string_view s) { appendXml(out, s, true); }

void appendCsvField(std::string& out, std::string_view s) {
  std::size_t plain = 0;
  while (plain < s.size() && kCsvTable[static_cast<unsigned char>(s[plain])] == kPlain) ++plain;
  if (plain == s.size()) {
    out += s;
    return;
  }
  out += '"';
  std::size_t start = 0;
  for (std::size_t q = s.find('"'); q != std::string_view::npos; q = s.find('"', start)) {
    out.append(s.data() + start, q + 1 - start);
    out += '"';
    start = q + 1;
  }
  out.append(s.data() + start, s.size() - start);
  out += '"';
}

bool isAbbreviableNumber(storage::TermView t) {
  using namespace storage::vocab;
  if (!t.isLiteral() || !t.lang.empty()) return false;
  if (t.datatype == kXsdInteger) return isTurtleInteger(t.value);
  if (t.datatype == kXsdDecimal) return isTurtleDecimal(t.value);
  if (t.datatype == kXsdDouble) return isTurtleDouble(t.value);
  return false;
}

std::string_view turtleNumberDatatype(std::string_view s) {
  using namespace storage::vocab;
  if (isTurtleInteger(s)) return kXsdInteger;
  if (isTurtleDecimal(s)) return kXsdDecimal;
  if (isTurtleDouble(s)) return kXsdDouble;
  return {};
}

void appendTsvTerm(std::string& out, storage::TermView t) {
  // TSV is N-Triples term syntax, with numbers abbreviated where Turtle allows it.
  if (t.kind == storage::TermKind::Literal && isAbbreviableNumber(t))
    out += t.value;
  else
    storage::appendNTriples(out, t);
}

}  // namespace rkg::query::results::escape
