// SPDX-License-Identifier: MIT
// Reading terms as XSD values and writing computed values as canonical literals.
#include "query/expr/value.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace rkg::query::expr {

namespace {

struct TypeName {
  std::string_view local;
  XsdType type;
};

constexpr TypeName kTypes[] = {
    {"string", XsdType::String},
    {"boolean", XsdType::Boolean},
    {"decimal", XsdType::Decimal},
    {"integer", XsdType::Integer},
    {"nonPositiveInteger", XsdType::NonPositiveInteger},
    {"negativeInteger", XsdType::NegativeInteger},
    {"long", XsdType::Long},
    {"int", XsdType::Int},
    {"short", XsdType::Short},
    {"byte", XsdType::Byte},
    {"nonNegativeInteger", XsdType::NonNegativeInteger},
    {"unsignedLong", XsdType::UnsignedLong},
    {"unsignedInt", XsdType::UnsignedInt},
    {"unsignedShort", XsdType::UnsignedShort},
    {"unsignedByte", XsdType::UnsignedByte},
    {"positiveInteger", XsdType::PositiveInteger},
    {"float", XsdType::Float},
    {"double", XsdType::Double},
    {"dateTime", XsdType::DateTime},
    {"dateTimeStamp", XsdType::DateTimeStamp},
    {"date", XsdType::Date},
    {"time", XsdType::Time},
    {"duration", XsdType::Duration},
    {"dayTimeDuration", XsdType::DayTimeDuration},
    {"yearMonthDuration", XsdType::YearMonthDuration},
};

constexpr std::string_view kXsdIris[] = {
    "http://www.w3.org/2001/XMLSchema#string",
    "http://www.w3.org/1999/02/22-rdf-syntax-ns#langString",
    "http://www.w3.org/2001/XMLSchema#boolean",
    "http://www.w3.org/2001/XMLSchema#decimal",
    "http://www.w3.org/2001/XMLSchema#integer",
    "http://www.w3.org/2001/XMLSchema#nonPositiveInteger",
    "http://www.w3.org/2001/XMLSchema#negativeInteger",
    "http://www.w3.org/2001/XMLSchema#long",
    "http://www.w3.org/2001/XMLSchema#int",
    "http://www.w3.org/2001/XMLSchema#short",
    "http://www.w3.org/2001/XMLSchema#byte",
    "http://www.w3.org/2001/XMLSchema#nonNegativeInteger",
    "http://www.w3.org/2001/XMLSchema#unsignedLong",
    "http://www.w3.org/2001/XMLSchema#unsignedInt",
    "http://www.w3.org/2001/XMLSchema#unsignedShort",
    "http://www.w3.org/2001/XMLSchema#unsignedByte",
    "http://www.w3.org/2001/XMLSchema#positiveInteger",
    "http://www.w3.org/2001/XMLSchema#float",
    "http://www.w3.org/2001/XMLSchema#double",
    "http://www.w3.org/2001/XMLSchema#dateTime",
    "http://www.w3.org/2001/XMLSchema#dateTimeStamp",
    "http://www.w3.org/2001/XMLSchema#date",
    "http://www.w3.org/2001/XMLSchema#time",
    "http://www.w3.org/2001/XMLSchema#duration",
    "http://www.w3.org/2001/XMLSchema#dayTimeDuration",
    "http://www.w3.org/2001/XMLSchema#yearMonthDuration",
    "",
};

bool inRange(const Decimal& v, XsdType t) {
  auto i = v.toInt64();
  switch (t) {
    case XsdType::Integer: return true;
    case XsdType::NonPositiveInteger: return v.sign() <= 0;
    case XsdType::NegativeInteger: return v.sign() < 0;
    case XsdType::NonNegativeInteger: return v.sign() >= 0;
    case XsdType::PositiveInteger: return v.sign() > 0;
    case XsdType::Long: return i.has_value();
    case XsdType::Int: return i && *i >= INT32_MIN && *i <= INT32_MAX;
    case XsdType::Short: return i && *i >= INT16_MIN && *i <= INT16_MAX;
    case XsdType::Byte: return i && *i >= INT8_MIN && *i <= INT8_MAX;
    case XsdType::UnsignedInt: return i && *i >= 0 && *i <= UINT32_MAX;
    case XsdType::UnsignedShort: return i && *i >= 0 && *i <= UINT16_MAX;
    case XsdType::UnsignedByte: return i && *i >= 0 && *i <= UINT8_MAX;
    case XsdType::UnsignedLong: {
      if (v.sign() < 0) return false;
      if (i) return true;
      static const Decimal kMax = *Decimal::parseInteger("18446744073709551615");
      return v <= kMax;
    }
    default: return false;
  }
}

bool isXsdDoubleLexical(std::string_view s) {
  if (s == "INF" || s == "+INF" || s == "-INF" || s == "NaN") return true;
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t e = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    if (i == e) return false;
  }
  return i == s.size();
}

template <typename F>
std::optional<F> parseFloating(std::string_view s) {
  if (!isXsdDoubleLexical(s)) return std::nullopt;
  if (s == "INF" || s == "+INF") return std::numeric_limits<F>::infinity();
  if (s == "-INF") return -std::numeric_limits<F>::infinity();
  if (s == "NaN") return std::numeric_limits<F>::quiet_NaN();
  if (s[0] == '+') s.remove_prefix(1);
  F v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc::result_out_of_range) {
    // Overflow goes to the infinities, underflow to zero (IEEE rounding of the literal).
    bool neg = s[0] == '-';
    std::size_t e = s.find_first_of("eE");
    bool bigExp = e != std::string_view::npos && s[e + 1] != '-';
    if (bigExp) return neg ? -std::numeric_limits<F>::infinity() : std::numeric_limits<F>::infinity();
    return neg ? -F(0) : F(0);
  }
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

template <typename F>
void appendScientific(std::string& out, F v) {
  if (std::isnan(v)) {
    out += "NaN";
    return;
  }
  if (std::isinf(v)) {
    out += v < 0 ? "-INF" : "INF";
    return;
  }
  if (v == 0) {
    out += std::signbit(v) ? "-0.0E0" : "0.0E0";
    return;
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string_view s(buf, static_cast<std::size_t>(r.ptr - buf));
  std::size_t e = s.find('e');
  std::string_view mant = s.substr(0, e);
  out += mant;
  if (mant.find('.') == std::string_view::npos) out += ".0";
  out += 'E';
  std::string_view ex = s.substr(e + 1);
  bool neg = ex[0] == '-';
  ex.remove_prefix(1);
  while (ex.size() > 1 && ex[0] == '0') ex.remove_prefix(1);
  if (neg) out += '-';
  out += ex;
}

/// XPath cast of a double/float to string.
template <typename F>
void appendXPathString(std::string& out, F v) {
  if (std::isnan(v) || std::isinf(v)) {
    appendScientific(out, v);
    return;
  }
  if (v == 0) {
    out += std::signbit(v) ? "-0" : "0";
    return;
  }
  F a = std::fabs(v);
  if (a >= F(1e-6) && a < F(1e6)) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
    out.append(buf, static_cast<std::size_t>(r.ptr - buf));
    return;
  }
  appendScientific(out, v);
}

}  // namespace

XsdType xsdTypeOf(std::string_view iri) {
  constexpr std::string_view kX = storage::vocab::kXsd;
  if (iri.size() > kX.size() && iri.compare(0, kX.size(), kX) == 0) {
    std::string_view local = iri.substr(kX.size());
    for (const auto& t : kTypes)
      if (t.local.size() == local.size() && t.local[0] == local[0] && t.local == local) return t.type;
    return XsdType::Other;
  }
  if (iri == storage::vocab::kRdfLangString) return XsdType::LangString;
  return XsdType::Other;
}

std::string_view xsdTypeIri(XsdType t) { return kXsdIris[static_cast<int>(t)]; }

bool isIntegerType(XsdType t) { return t >= XsdType::Integer && t <= XsdType::PositiveInteger; }

bool isNumericType(XsdType t) { return t >= XsdType::Decimal && t <= XsdType::Double; }

std::optional<double> parseXsdDouble(std::string_view s) { return parseFloating<double>(s); }
std::optional<float> parseXsdFloat(std::string_view s) { return parseFloating<float>(s); }

std::optional<bool> parseXsdBoolean(std::string_view s) {
  if (s == "true" || s == "1") return true;
  if (s == "false" || s == "0") return false;
  return std::nullopt;
}

Value Value::integer(Decimal v) {
  Value r;
  r.kind = ValueKind::Numeric;
  r.type = XsdType::Integer;
  r.num = NumType::Integer;
  r.dec = std::move(v);
  return r;
}

Value Value::decimal(Decimal v) {
  Value r;
  r.kind = ValueKind::Numeric;
  r.type = XsdType::Decimal;
  r.num = NumType::Decimal;
  r.dec = std::move(v);
  return r;
}

Value Value::ofDouble(double v) {
  Value r;
  r.kind = ValueKind::Numeric;
  r.type = XsdType::Double;
  r.num = NumType::Double;
  r.dbl = v;
  return r;
}

Value Value::ofFloat(float v) {
  Value r;
  r.kind = ValueKind::Numeric;
  r.type = XsdType::Float;
  r.num = NumType::Float;
  r.dbl = static_cast<double>(v);
  return r;
}

Value Value::ofBool(bool b) {
  Value r;
  r.kind = ValueKind::Boolean;
  r.type = XsdType::Boolean;
  r.boolean = b;
  return r;
}

Value Value::ofDateTime(const DateTime& v) {
  Value r;
  r.kind = ValueKind::Temporal;
  r.type = v.kind == TemporalKind::DateTime ? XsdType::DateTime
           : v.kind == TemporalKind::Date   ? XsdType::Date
                                            : XsdType::Time;
  r.dt = v;
  return r;
}

Value Value::ofDuration(const expr::Duration& d) {
  Value r;
  r.kind = ValueKind::Duration;
  r.type = d.kind == DurationKind::DayTime     ? XsdType::DayTimeDuration
           : d.kind == DurationKind::YearMonth ? XsdType::YearMonthDuration
                                               : XsdType::Duration;
  r.dur = d;
  return r;
}

double Value::asDouble() const {
  if (num == NumType::Float || num == NumType::Double) return dbl;
  return dec.toDouble();
}

Value readValue(TermView t) {
  Value v;
  v.term = t;
  if (t.kind == TermKind::Iri) {
    v.kind = ValueKind::Iri;
    return v;
  }
  if (t.kind == TermKind::Blank) {
    v.kind = ValueKind::Blank;
    return v;
  }
  if (t.datatype.empty()) {
    v.type = t.lang.empty() ? XsdType::String : XsdType::LangString;
  } else {
    v.type = xsdTypeOf(t.datatype);
  }
  std::string_view s = t.value;
  v.kind = ValueKind::IllTyped;
  switch (v.type) {
    case XsdType::String:
      v.kind = ValueKind::String;
      break;
    case XsdType::LangString:
      if (!t.lang.empty()) v.kind = ValueKind::LangString;
      break;
    case XsdType::Boolean:
      if (auto b = parseXsdBoolean(s)) {
        v.kind = ValueKind::Boolean;
        v.boolean = *b;
      }
      break;
    case XsdType::Decimal:
      if (auto d = Decimal::parseDecimal(s)) {
        v.kind = ValueKind::Numeric;
        v.num = NumType::Decimal;
        v.dec = std::move(*d);
      }
      break;
    case XsdType::Float:
      if (auto f = parseXsdFloat(s)) {
        v.kind = ValueKind::Numeric;
        v.num = NumType::Float;
        v.dbl = static_cast<double>(*f);
      }
      break;
    case XsdType::Double:
      if (auto d = parseXsdDouble(s)) {
        v.kind = ValueKind::Numeric;
        v.num = NumType::Double;
        v.dbl = *d;
      }
      break;
    case XsdType::DateTime:
    case XsdType::DateTimeStamp:
      if (auto d = parseDateTime(s); d && (v.type == XsdType::DateTime || d->hasTz)) {
        v.kind = ValueKind::Temporal;
        v.dt = *d;
      }
      break;
    case XsdType::Date:
      if (auto d = parseDate(s)) {
        v.kind = ValueKind::Temporal;
        v.dt = *d;
      }
      break;
    case XsdType::Time:
      if (auto d = parseTime(s)) {
        v.kind = ValueKind::Temporal;
        v.dt = *d;
      }
      break;
    case XsdType::Duration:
    case XsdType::DayTimeDuration:
    case XsdType::YearMonthDuration: {
      DurationKind k = v.type == XsdType::DayTimeDuration     ? DurationKind::DayTime
                       : v.type == XsdType::YearMonthDuration ? DurationKind::YearMonth
                                                              : DurationKind::Duration;
      if (auto d = parseDuration(s, k)) {
        v.kind = ValueKind::Duration;
        v.dur = *d;
      }
      break;
    }
    case XsdType::Other:
      v.kind = ValueKind::Other;
      break;
    default:  // the integer types
      if (auto d = Decimal::parseInteger(s); d && inRange(*d, v.type)) {
        v.kind = ValueKind::Numeric;
        v.num = NumType::Integer;
        v.dec = std::move(*d);
      }
      break;
  }
  return v;
}

void appendCanonicalDouble(std::string& out, double v) { appendScientific(out, v); }
void appendCanonicalFloat(std::string& out, float v) { appendScientific(out, v); }

void appendCanonical(std::string& out, const Value& v) {
  switch (v.kind) {
    case ValueKind::Numeric:
      switch (v.num) {
        case NumType::Integer: v.dec.appendTo(out, false); break;
        case NumType::Decimal: v.dec.appendTo(out, true); break;
        case NumType::Float: appendScientific(out, static_cast<float>(v.dbl)); break;
        case NumType::Double: appendScientific(out, v.dbl); break;
      }
      break;
    case ValueKind::Boolean: out += v.boolean ? "true" : "false"; break;
    case ValueKind::Temporal: appendDateTime(out, v.dt); break;
    case ValueKind::Duration: appendDuration(out, v.dur); break;
    default: out += v.term.value; break;
  }
}

Term toTerm(const Value& v) {
  bool computed = v.term.value.empty() && v.term.datatype.empty() && v.term.lang.empty();
  if (!computed) return Term::fromView(v.term);
  std::string lex;
  appendCanonical(lex, v);
  std::string_view dt;
  switch (v.kind) {
    case ValueKind::Numeric:
      dt = v.num == NumType::Integer   ? vocab::kXsdInteger
           : v.num == NumType::Decimal ? vocab::kXsdDecimal
           : v.num == NumType::Float   ? vocab::kXsdFloat
                                       : vocab::kXsdDouble;
      break;
    case ValueKind::Boolean: dt = vocab::kXsdBoolean; break;
    case ValueKind::Temporal:
    case ValueKind::Duration: dt = xsdTypeIri(v.type); break;
    default: return Term::fromView(v.term);
  }
  return Term{TermKind::Literal, std::move(lex), std::string(dt), {}};
}

Term integerTerm(std::int64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return Term{TermKind::Literal, std::string(buf, static_cast<std::size_t>(r.ptr - buf)),
              std::string(vocab::kXsdInteger), {}};
}

Term integerTerm(const Decimal& v) {
  return Term{TermKind::Literal, v.toString(false), std::string(vocab::kXsdInteger), {}};
}

Term decimalTerm(const Decimal& v, bool forcePoint) {
  return Term{TermKind::Literal, v.toString(forcePoint), std::string(vocab::kXsdDecimal), {}};
}

Term doubleTerm(double v) {
  std::string s;
  appendScientific(s, v);
  return Term{TermKind::Literal, std::move(s), std::string(vocab::kXsdDouble), {}};
}

Term floatTerm(float v) {
  std::string s;
  appendScientific(s, v);
  return Term{TermKind::Literal, std::move(s), std::string(vocab::kXsdFloat), {}};
}

Term booleanTerm(bool b) {
  return Term{TermKind::Literal, b ? "true" : "false", std::string(vocab::kXsdBoolean), {}};
}

Term stringTerm(std::string_view s) {
  return Term{TermKind::Literal, std::string(s), std::string(vocab::kXsdString), {}};
}

std::optional<std::string> castToStringLexical(const Value& v) {
  std::string out;
  switch (v.kind) {
    case ValueKind::Iri:
    case ValueKind::String:
    case ValueKind::LangString:
    case ValueKind::Other:
      return std::string(v.term.value);
    case ValueKind::Blank:
    case ValueKind::IllTyped:
      return std::nullopt;
    case ValueKind::Numeric:
      switch (v.num) {
        case NumType::Integer:
        case NumType::Decimal: v.dec.appendTo(out, false); break;
        case NumType::Float: appendXPathString(out, static_cast<float>(v.dbl)); break;
        case NumType::Double: appendXPathString(out, v.dbl); break;
      }
      return out;
    default:
      appendCanonical(out, v);
      return out;
  }
}

}  // namespace rkg::query::expr
