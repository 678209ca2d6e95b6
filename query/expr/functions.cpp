// SPDX-License-Identifier: MIT
// SPARQL 1.1 built-in functions and XSD casts.
#include "query/expr/functions.h"

#include <openssl/evp.h>

#include <cmath>

#include "query/expr/iri.h"
#include "query/expr/operators.h"
#include "query/expr/unicode.h"

namespace rkg::query::expr {

namespace {

// The built-ins: keyword, spelling, arity, special form, deterministic.
constexpr BuiltinSpec kBuiltins[] = {
    {Builtin::Bound, "BOUND", "BOUND", {1, 1}, true, true},
    {Builtin::If, "IF", "IF", {3, 3}, true, true},
    {Builtin::Coalesce, "COALESCE", "COALESCE", {0, kVariadic}, true, true},
    {Builtin::Exists, "EXISTS", "EXISTS", {1, 1}, true, true},
    {Builtin::NotExists, "NOT EXISTS", "NOT EXISTS", {1, 1}, true, true},
    {Builtin::Str, "STR", "STR", {1, 1}, false, true},
    {Builtin::Lang, "LANG", "LANG", {1, 1}, false, true},
    {Builtin::LangMatches, "LANGMATCHES", "LANGMATCHES", {2, 2}, false, true},
    {Builtin::Datatype, "DATATYPE", "DATATYPE", {1, 1}, false, true},
    {Builtin::Iri, "IRI", "IRI", {1, 1}, false, true},
    {Builtin::Uri, "URI", "URI", {1, 1}, false, true},
    {Builtin::BNode, "BNODE", "BNODE", {0, 1}, false, false},
    {Builtin::Rand, "RAND", "RAND", {0, 0}, false, false},
    {Builtin::Abs, "ABS", "ABS", {1, 1}, false, true},
    {Builtin::Ceil, "CEIL", "CEIL", {1, 1}, false, true},
    {Builtin::Floor, "FLOOR", "FLOOR", {1, 1}, false, true},
    {Builtin::Round, "ROUND", "ROUND", {1, 1}, false, true},
    {Builtin::Concat, "CONCAT", "CONCAT", {0, kVariadic}, false, true},
    {Builtin::Strlen, "STRLEN", "STRLEN", {1, 1}, false, true},
    {Builtin::Ucase, "UCASE", "UCASE", {1, 1}, false, true},
    {Builtin::Lcase, "LCASE", "LCASE", {1, 1}, false, true},
    {Builtin::EncodeForUri, "ENCODE_FOR_URI", "ENCODE_FOR_URI", {1, 1}, false, true},
    {Builtin::Contains, "CONTAINS", "CONTAINS", {2, 2}, false, true},
    {Builtin::StrStarts, "STRSTARTS", "STRSTARTS", {2, 2}, false, true},
    {Builtin::StrEnds, "STRENDS", "STRENDS", {2, 2}, false, true},
    {Builtin::StrBefore, "STRBEFORE", "STRBEFORE", {2, 2}, false, true},
    {Builtin::StrAfter, "STRAFTER", "STRAFTER", {2, 2}, false, true},
    {Builtin::Year, "YEAR", "YEAR", {1, 1}, false, true},
    {Builtin::Month, "MONTH", "MONTH", {1, 1}, false, true},
    {Builtin::Day, "DAY", "DAY", {1, 1}, false, true},
    {Builtin::Hours, "HOURS", "HOURS", {1, 1}, false, true},
    {Builtin::Minutes, "MINUTES", "MINUTES", {1, 1}, false, true},
    {Builtin::Seconds, "SECONDS", "SECONDS", {1, 1}, false, true},
    {Builtin::Timezone, "TIMEZONE", "TIMEZONE", {1, 1}, false, true},
    {Builtin::Tz, "TZ", "TZ", {1, 1}, false, true},
    {Builtin::Now, "NOW", "NOW", {0, 0}, false, false},
    {Builtin::Uuid, "UUID", "UUID", {0, 0}, false, false},
    {Builtin::StrUuid, "STRUUID", "STRUUID", {0, 0}, false, false},
    {Builtin::Md5, "MD5", "MD5", {1, 1}, false, true},
    {Builtin::Sha1, "SHA1", "SHA1", {1, 1}, false, true},
    {Builtin::Sha256, "SHA256", "SHA256", {1, 1}, false, true},
    {Builtin::Sha384, "SHA384", "SHA384", {1, 1}, false, true},
    {Builtin::Sha512, "SHA512", "SHA512", {1, 1}, false, true},
    {Builtin::StrLang, "STRLANG", "STRLANG", {2, 2}, false, true},
    {Builtin::StrDt, "STRDT", "STRDT", {2, 2}, false, true},
    {Builtin::SameTerm, "SAMETERM", "sameTerm", {2, 2}, false, true},
    {Builtin::IsIri, "ISIRI", "isIRI", {1, 1}, false, true},
    {Builtin::IsUri, "ISURI", "isURI", {1, 1}, false, true},
    {Builtin::IsBlank, "ISBLANK", "isBLANK", {1, 1}, false, true},
    {Builtin::IsLiteral, "ISLITERAL", "isLITERAL", {1, 1}, false, true},
    {Builtin::IsNumeric, "ISNUMERIC", "isNUMERIC", {1, 1}, false, true},
    {Builtin::Regex, "REGEX", "REGEX", {2, 3}, false, true},
    {Builtin::Substr, "SUBSTR", "SUBSTR", {2, 3}, false, true},
    {Builtin::Replace, "REPLACE", "REPLACE", {3, 4}, false, true},
};

// ---- argument classes -------------------------------------------------------------------

bool isLiteral(TermView t) { return t.kind == TermKind::Literal; }

/// A simple literal or an xsd:string literal.
bool isPlainString(TermView t) {
  return t.kind == TermKind::Literal && t.lang.empty() &&
         (t.datatype.empty() || t.datatype == vocab::kXsdString);
}

/// A string literal: simple, xsd:string or language-tagged.
bool isStringLiteral(TermView t) {
  if (t.kind != TermKind::Literal) return false;
  if (!t.lang.empty()) return t.datatype.empty() || t.datatype == vocab::kRdfLangString;
  return t.datatype.empty() || t.datatype == vocab::kXsdString;
}

/// A literal shaped like `src` (same language tag, or a simple literal).
Term likeSource(TermView src, std::string lexical) {
  if (!src.lang.empty())
    return Term{TermKind::Literal, std::move(lexical), std::string(vocab::kRdfLangString),
                std::string(src.lang)};
  return Term{TermKind::Literal, std::move(lexical), std::string(vocab::kXsdString), {}};
}

std::optional<Term> boolResult(std::optional<bool> b) {
  if (!b) return std::nullopt;
  return booleanTerm(*b);
}

// ---- numeric functions ------------------------------------------------------------------

double xpathRoundDouble(double x) {
  if (std::isnan(x) || std::isinf(x) || x == 0) return x;
  double r = std::floor(x);
  if (x - r >= 0.5) r += 1;
  if (r == 0 && x < 0) return -0.0;
  return r;
}

enum class NumFn { Abs, Ceil, Floor, Round };

std::optional<Term> numericFunction(NumFn fn, TermView arg) {
  Value v = readValue(arg);
  if (v.kind != ValueKind::Numeric) return std::nullopt;
  switch (v.num) {
    case NumType::Integer:
      return integerTerm(fn == NumFn::Abs ? v.dec.abs() : v.dec);
    case NumType::Decimal:
      switch (fn) {
        case NumFn::Abs:
          return decimalTerm(v.dec.abs(), true);
        case NumFn::Ceil:
          return decimalTerm(v.dec.ceil(), false);
        case NumFn::Floor:
          return decimalTerm(v.dec.floor(), false);
        case NumFn::Round:
          return decimalTerm(v.dec.round(), false);
      }
      break;
    case NumType::Float:
    case NumType::Double: {
      double x = v.dbl, r = x;
      switch (fn) {
        case NumFn::Abs:
          r = std::fabs(x);
          break;
        case NumFn::Ceil:
          r = std::ceil(x);
          break;
        case NumFn::Floor:
          r = std::floor(x);
          break;
        case NumFn::Round:
          r = xpathRoundDouble(x);
          break;
      }
      return v.num == NumType::Float ? floatTerm(static_cast<float>(r)) : doubleTerm(r);
    }
  }
  return std::nullopt;
}

// ---- string functions -------------------------------------------------------------------

std::optional<Term> concat(std::span<const TermView> args) {
  std::string out;
  std::string_view lang;
  bool sameLang = !args.empty();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const TermView& a = args[i];
    if (!isStringLiteral(a)) return std::nullopt;
    out += a.value;
    if (i == 0)
      lang = a.lang;
    else if (!asciiEqualsIgnoreCase(lang, a.lang))
      sameLang = false;
  }
  if (sameLang && !lang.empty())
    return Term{TermKind::Literal, std::move(out), std::string(vocab::kRdfLangString),
                std::string(lang)};
  return stringTerm(out);
}

std::optional<Term> substr(std::span<const TermView> args) {
  const TermView& src = args[0];
  if (!isStringLiteral(src)) return std::nullopt;
  Value sv = readValue(args[1]);
  if (sv.kind != ValueKind::Numeric) return std::nullopt;
  double start = xpathRoundDouble(sv.asDouble());
  double end = INFINITY;
  if (args.size() == 3) {
    Value lv = readValue(args[2]);
    if (lv.kind != ValueKind::Numeric) return std::nullopt;
    end = start + xpathRoundDouble(lv.asDouble());
  }
  std::string_view s = src.value;
  double n = static_cast<double>(utf8Length(s));
  // Code points at positions p (1-based) with start <= p < end.
  double first = std::max(start, 1.0);
  double last = std::min(end, n + 1);  // exclusive
  if (!(first < last)) return likeSource(src, {});
  auto from = static_cast<std::size_t>(first) - 1;
  auto to = static_cast<std::size_t>(last) - 1;
  std::size_t b = utf8Offset(s, from);
  std::size_t e = utf8Offset(s, to);
  return likeSource(src, std::string(s.substr(b, e - b)));
}

enum class Affix { Before, After };

std::optional<Term> strAffix(Affix which, TermView a, TermView b) {
  if (!argCompatible(a, b)) return std::nullopt;
  std::size_t pos = a.value.find(b.value);
  if (pos == std::string_view::npos) return stringTerm("");
  if (which == Affix::Before) return likeSource(a, std::string(a.value.substr(0, pos)));
  return likeSource(a, std::string(a.value.substr(pos + b.value.size())));
}

bool validLangTag(std::string_view s) {
  // BCP 47 shape: 1-8 letters, then -subtags of 1-8 letters or digits.
  if (s.empty()) return false;
  std::size_t i = 0, n = 0;
  while (i < s.size() && s[i] != '-') {
    char c = s[i];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))) return false;
    ++i, ++n;
  }
  if (n < 1 || n > 8) return false;
  while (i < s.size()) {
    ++i;  // '-'
    n = 0;
    while (i < s.size() && s[i] != '-') {
      char c = s[i];
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')))
        return false;
      ++i, ++n;
    }
    if (n < 1 || n > 8) return false;
  }
  return true;
}

std::optional<Term> hash(const EVP_MD* md, TermView arg) {
  if (!isPlainString(arg)) return std::nullopt;
  unsigned char out[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(arg.value.data(), arg.value.size(), out, &len, md, nullptr) != 1)
    return std::nullopt;
  return stringTerm(toHex(out, len));
}

// ---- dates ------------------------------------------------------------------------------

/// The temporal value of a dateTime argument; date and time arguments are accepted for the
/// components they have.
std::optional<DateTime> temporalArg(TermView t, bool needDate, bool needTime) {
  Value v = readValue(t);
  if (v.kind != ValueKind::Temporal) return std::nullopt;
  if (needDate && v.dt.kind == TemporalKind::Time) return std::nullopt;
  if (needTime && v.dt.kind == TemporalKind::Date) return std::nullopt;
  return v.dt;
}

// ---- casts ------------------------------------------------------------------------------

std::string_view trimXmlSpace(std::string_view s) {
  auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && ws(s.front())) s.remove_prefix(1);
  while (!s.empty() && ws(s.back())) s.remove_suffix(1);
  return s;
}

Term temporalTerm(const DateTime& d) {
  std::string s;
  appendDateTime(s, d);
  std::string_view dt = d.kind == TemporalKind::DateTime ? vocab::kXsdDateTime
                        : d.kind == TemporalKind::Date   ? vocab::kXsdDate
                                                         : vocab::kXsdTime;
  return Term{TermKind::Literal, std::move(s), std::string(dt), {}};
}

std::optional<Term> castFromString(CastTarget target, std::string_view lex) {
  std::string_view s = trimXmlSpace(lex);
  switch (target) {
    case CastTarget::String:
      return stringTerm(lex);
    case CastTarget::Boolean: {
      auto b = parseXsdBoolean(s);
      if (!b) return std::nullopt;
      return booleanTerm(*b);
    }
    case CastTarget::Integer: {
      auto d = Decimal::parseInteger(s);
      if (!d) return std::nullopt;
      return integerTerm(*d);
    }
    case CastTarget::Decimal: {
      auto d = Decimal::parseDecimal(s);
      if (!d) return std::nullopt;
      return decimalTerm(*d, true);
    }
    case CastTarget::Float: {
      auto f = parseXsdFloat(s);
      if (!f) return std::nullopt;
      return floatTerm(*f);
    }
    case CastTarget::Double: {
      auto d = parseXsdDouble(s);
      if (!d) return std::nullopt;
      return doubleTerm(*d);
    }
    case CastTarget::DateTime: {
      auto d = parseDateTime(s);
      if (!d) return std::nullopt;
      return temporalTerm(*d);
    }
    case CastTarget::Date: {
      auto d = parseDate(s);
      if (!d) return std::nullopt;
      return temporalTerm(*d);
    }
    case CastTarget::Time: {
      auto d = parseTime(s);
      if (!d) return std::nullopt;
      return temporalTerm(*d);
    }
  }
  return std::nullopt;
}

std::optional<Term> castFromNumeric(CastTarget target, const Value& v) {
  bool floating = v.num == NumType::Float || v.num == NumType::Double;
  switch (target) {
    case CastTarget::Boolean:
      if (floating) return booleanTerm(!(v.dbl == 0 || std::isnan(v.dbl)));
      return booleanTerm(!v.dec.isZero());
    case CastTarget::Integer: {
      if (!floating) return integerTerm(v.dec.truncate());
      if (!std::isfinite(v.dbl)) return std::nullopt;
      auto d = Decimal::fromDouble(std::trunc(v.dbl));
      if (!d) return std::nullopt;
      return integerTerm(*d);
    }
    case CastTarget::Decimal: {
      if (!floating) return decimalTerm(v.dec, true);
      auto d = v.num == NumType::Float ? Decimal::fromFloat(static_cast<float>(v.dbl))
                                       : Decimal::fromDouble(v.dbl);
      if (!d) return std::nullopt;
      return decimalTerm(*d, true);
    }
    case CastTarget::Float:
      if (floating) return floatTerm(static_cast<float>(v.dbl));
      return floatTerm(v.dec.toFloat());
    case CastTarget::Double:
      return doubleTerm(v.asDouble());
    default:
      return std::nullopt;
  }
}

}  // namespace

// ---- public -----------------------------------------------------------------------------

std::span<const BuiltinSpec> builtins() { return kBuiltins; }

const BuiltinSpec* findBuiltin(std::string_view keyword) {
  for (const auto& s : kBuiltins)
    if (asciiEqualsIgnoreCase(s.keyword, keyword)) return &s;
  return nullptr;
}

const BuiltinSpec& builtinSpec(Builtin b) {
  for (const auto& s : kBuiltins)
    if (s.id == b) return s;
  return kBuiltins[0];
}

bool argCompatible(TermView a, TermView b) {
  if (!isStringLiteral(a) || !isStringLiteral(b)) return false;
  if (b.lang.empty()) return true;
  return !a.lang.empty() && asciiEqualsIgnoreCase(a.lang, b.lang);
}

std::optional<bool> langMatches(TermView tag, TermView range) {
  if (!isPlainString(tag) || !isPlainString(range)) return std::nullopt;
  std::string_view t = tag.value, r = range.value;
  if (r == "*") return !t.empty();
  if (r.empty()) return t.empty();
  if (t.size() < r.size()) return false;
  if (!asciiEqualsIgnoreCase(t.substr(0, r.size()), r)) return false;
  return t.size() == r.size() || t[r.size()] == '-';
}

std::optional<bool> regexMatch(TermView text, TermView pattern, const TermView* flags,
                               FunctionContext& ctx) {
  if (!isStringLiteral(text) || !isPlainString(pattern)) return std::nullopt;
  std::string_view f;
  if (flags) {
    if (!isPlainString(*flags)) return std::nullopt;
    f = flags->value;
  }
  return ctx.regexes().matches(text.value, pattern.value, f);
}

FunctionContext::FunctionContext(std::string base, std::uint64_t seed)
    : baseIri(std::move(base)), nowTime_(std::chrono::system_clock::now()), seed_(seed) {}

std::mt19937_64& FunctionContext::rng() {
  if (!rng_) {
    if (seed_ == 0) {
      std::random_device rd;
      seed_ = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
    }
    rng_.emplace(seed_);
  }
  return *rng_;
}

const std::string& FunctionContext::blankPrefix() {
  if (blankPrefix_.empty()) {
    static const char* hex = "0123456789abcdef";
    blankPrefix_ = "g";
    std::uint64_t r = rng()();
    for (int i = 0; i < 8; ++i) blankPrefix_ += hex[(r >> (4 * i)) & 15];
    blankPrefix_ += 'n';
  }
  return blankPrefix_;
}

const Term& FunctionContext::now() const {
  if (!now_) {
    auto us =
        std::chrono::duration_cast<std::chrono::microseconds>(nowTime_.time_since_epoch()).count();
    std::int64_t secs = us / 1000000, rem = us % 1000000;
    if (rem < 0) rem += 1000000, secs -= 1;
    DateTime d = DateTime::fromInstant({secs, static_cast<std::uint64_t>(rem) * 1000000000000ULL},
                                       TemporalKind::DateTime, true, 0);
    now_ = temporalTerm(d);
  }
  return *now_;
}

Term FunctionContext::freshBlank() {
  return Term::blank(blankPrefix() + std::to_string(++blankCounter_));
}

Term FunctionContext::blankFor(std::string_view label) {
  auto it = bnodeScope_.find(std::string(label));
  if (it != bnodeScope_.end()) return Term::blank(it->second);
  std::string l = blankPrefix() + std::to_string(++blankCounter_);
  bnodeScope_.emplace(std::string(label), l);
  return Term::blank(l);
}

double FunctionContext::random() {
  return static_cast<double>(rng()() >> 11) * 0x1.0p-53;
}  // [0, 1)

std::string FunctionContext::randomUuid() {
  std::uint64_t hi = rng()(), lo = rng()();
  hi = (hi & 0xFFFFFFFFFFFF0FFFULL) | 0x0000000000004000ULL;  // version 4
  lo = (lo & 0x3FFFFFFFFFFFFFFFULL) | 0x8000000000000000ULL;  // variant 10
  unsigned char b[16];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(hi >> (56 - 8 * i));
  for (int i = 0; i < 8; ++i) b[8 + i] = static_cast<unsigned char>(lo >> (56 - 8 * i));
  std::string h = toHex(b, 16);
  return h.substr(0, 8) + "-" + h.substr(8, 4) + "-" + h.substr(12, 4) + "-" + h.substr(16, 4) +
         "-" + h.substr(20);
}

std::optional<Term> callBuiltin(Builtin b, std::span<const TermView> args, FunctionContext& ctx) {
  Arity ar = builtinArity(b);
  if (args.size() < ar.min || (ar.max != kVariadic && args.size() > ar.max)) return std::nullopt;
  switch (b) {
    case Builtin::Bound:
    case Builtin::If:
    case Builtin::Coalesce:
    case Builtin::Exists:
    case Builtin::NotExists:
      return std::nullopt;

    case Builtin::Str:
      if (args[0].kind == TermKind::Blank) return std::nullopt;
      return stringTerm(args[0].value);
    case Builtin::Lang:
      if (!isLiteral(args[0])) return std::nullopt;
      return stringTerm(args[0].lang);
    case Builtin::LangMatches:
      return boolResult(langMatches(args[0], args[1]));
    case Builtin::Datatype: {
      const TermView& t = args[0];
      if (!isLiteral(t)) return std::nullopt;
      if (!t.datatype.empty()) return Term::iri(t.datatype);
      return Term::iri(t.lang.empty() ? vocab::kXsdString : vocab::kRdfLangString);
    }
    case Builtin::Iri:
    case Builtin::Uri: {
      const TermView& t = args[0];
      if (t.kind == TermKind::Iri) return Term::fromView(t);
      if (!isPlainString(t)) return std::nullopt;
      if (!isValidIriChars(t.value)) return std::nullopt;
      if (hasIriScheme(t.value)) return Term::iri(t.value);  // absolute: kept as written
      auto r = resolveIri(ctx.baseIri, t.value);
      if (!r) {
        if (ctx.baseIri.empty()) return Term::iri(t.value);  // no base: keep the reference as is
        return std::nullopt;
      }
      return Term::iri(*r);
    }
    case Builtin::BNode:
      if (args.empty()) return ctx.freshBlank();
      if (!isPlainString(args[0])) return std::nullopt;
      return ctx.blankFor(args[0].value);
    case Builtin::Rand:
      return doubleTerm(ctx.random());
    case Builtin::Abs:
      return numericFunction(NumFn::Abs, args[0]);
    case Builtin::Ceil:
      return numericFunction(NumFn::Ceil, args[0]);
    case Builtin::Floor:
      return numericFunction(NumFn::Floor, args[0]);
    case Builtin::Round:
      return numericFunction(NumFn::Round, args[0]);
    case Builtin::Concat:
      return concat(args);
    case Builtin::Strlen:
      if (!isStringLiteral(args[0])) return std::nullopt;
      return integerTerm(static_cast<std::int64_t>(utf8Length(args[0].value)));
    case Builtin::Ucase:
      if (!isStringLiteral(args[0])) return std::nullopt;
      return likeSource(args[0], toUpperCase(args[0].value));
    case Builtin::Lcase:
      if (!isStringLiteral(args[0])) return std::nullopt;
      return likeSource(args[0], toLowerCase(args[0].value));
    case Builtin::EncodeForUri:
      if (!isStringLiteral(args[0])) return std::nullopt;
      return stringTerm(encodeForUri(args[0].value));
    case Builtin::Contains:
      if (!argCompatible(args[0], args[1])) return std::nullopt;
      return booleanTerm(args[0].value.find(args[1].value) != std::string_view::npos);
    case Builtin::StrStarts:
      if (!argCompatible(args[0], args[1])) return std::nullopt;
      return booleanTerm(args[0].value.substr(0, args[1].value.size()) == args[1].value);
    case Builtin::StrEnds:
      if (!argCompatible(args[0], args[1])) return std::nullopt;
      return booleanTerm(args[0].value.size() >= args[1].value.size() &&
                         args[0].value.substr(args[0].value.size() - args[1].value.size()) ==
                             args[1].value);
    case Builtin::StrBefore:
      return strAffix(Affix::Before, args[0], args[1]);
    case Builtin::StrAfter:
      return strAffix(Affix::After, args[0], args[1]);
    case Builtin::Year: {
      auto d = temporalArg(args[0], true, false);
      if (!d) return std::nullopt;
      return integerTerm(d->year);
    }
    case Builtin::Month: {
      auto d = temporalArg(args[0], true, false);
      if (!d) return std::nullopt;
      return integerTerm(d->month);
    }
    case Builtin::Day: {
      auto d = temporalArg(args[0], true, false);
      if (!d) return std::nullopt;
      return integerTerm(d->day);
    }
    case Builtin::Hours: {
      auto d = temporalArg(args[0], false, true);
      if (!d) return std::nullopt;
      return integerTerm(d->hour);
    }
    case Builtin::Minutes: {
      auto d = temporalArg(args[0], false, true);
      if (!d) return std::nullopt;
      return integerTerm(d->minute);
    }
    case Builtin::Seconds: {
      auto d = temporalArg(args[0], false, true);
      if (!d) return std::nullopt;
      return decimalTerm(d->secondsDecimal(), false);
    }
    case Builtin::Timezone: {
      auto d = temporalArg(args[0], false, false);
      if (!d || !d->hasTz) return std::nullopt;
      Duration dur;
      dur.kind = DurationKind::DayTime;
      dur.seconds = static_cast<std::int64_t>(d->tzMinutes) * 60;
      std::string s;
      appendDuration(s, dur);
      return Term{TermKind::Literal, std::move(s), std::string(vocab::kXsdDayTimeDuration), {}};
    }
    case Builtin::Tz: {
      auto d = temporalArg(args[0], false, false);
      if (!d) return std::nullopt;
      std::string s;
      appendTimezone(s, *d);
      return stringTerm(s);
    }
    case Builtin::Now:
      return ctx.now();
    case Builtin::Uuid:
      return Term::iri("urn:uuid:" + ctx.randomUuid());
    case Builtin::StrUuid:
      return stringTerm(ctx.randomUuid());
    case Builtin::Md5:
      return hash(EVP_md5(), args[0]);
    case Builtin::Sha1:
      return hash(EVP_sha1(), args[0]);
    case Builtin::Sha256:
      return hash(EVP_sha256(), args[0]);
    case Builtin::Sha384:
      return hash(EVP_sha384(), args[0]);
    case Builtin::Sha512:
      return hash(EVP_sha512(), args[0]);
    case Builtin::StrLang:
      if (!isPlainString(args[0]) || !isPlainString(args[1]) || !validLangTag(args[1].value))
        return std::nullopt;
      return Term::langLiteral(args[0].value, asciiLower(args[1].value));
    case Builtin::StrDt:
      if (!isPlainString(args[0]) || args[1].kind != TermKind::Iri) return std::nullopt;
      if (args[1].value == vocab::kRdfLangString) return std::nullopt;
      return Term::literal(args[0].value, args[1].value);
    case Builtin::SameTerm:
      return booleanTerm(sameTerm(args[0], args[1]));
    case Builtin::IsIri:
    case Builtin::IsUri:
      return booleanTerm(args[0].kind == TermKind::Iri);
    case Builtin::IsBlank:
      return booleanTerm(args[0].kind == TermKind::Blank);
    case Builtin::IsLiteral:
      return booleanTerm(args[0].kind == TermKind::Literal);
    case Builtin::IsNumeric:
      return booleanTerm(readValue(args[0]).kind == ValueKind::Numeric);
    case Builtin::Regex:
      return boolResult(regexMatch(args[0], args[1], args.size() > 2 ? &args[2] : nullptr, ctx));
    case Builtin::Substr:
      return substr(args);
    case Builtin::Replace: {
      if (!isStringLiteral(args[0]) || !isPlainString(args[1]) || !isPlainString(args[2]))
        return std::nullopt;
      std::string_view flags;
      if (args.size() > 3) {
        if (!isPlainString(args[3])) return std::nullopt;
        flags = args[3].value;
      }
      auto r = ctx.regexes().replace(args[0].value, args[1].value, args[2].value, flags);
      if (!r) return std::nullopt;
      return likeSource(args[0], std::move(*r));
    }
  }
  return std::nullopt;
}

std::optional<CastTarget> lookupCast(std::string_view iri) {
  switch (xsdTypeOf(iri)) {
    case XsdType::String:
      return CastTarget::String;
    case XsdType::Boolean:
      return CastTarget::Boolean;
    case XsdType::Integer:
      return CastTarget::Integer;
    case XsdType::Decimal:
      return CastTarget::Decimal;
    case XsdType::Float:
      return CastTarget::Float;
    case XsdType::Double:
      return CastTarget::Double;
    case XsdType::DateTime:
      return CastTarget::DateTime;
    case XsdType::Date:
      return CastTarget::Date;
    case XsdType::Time:
      return CastTarget::Time;
    default:
      return std::nullopt;
  }
}

std::optional<Term> castTo(CastTarget target, TermView arg) {
  if (arg.kind == TermKind::Blank) return std::nullopt;
  if (arg.kind == TermKind::Iri) {
    if (target == CastTarget::String) return stringTerm(arg.value);
    return std::nullopt;
  }
  Value v = readValue(arg);
  if (target == CastTarget::String) {
    auto s = castToStringLexical(v);
    if (!s) return std::nullopt;
    return stringTerm(*s);
  }
  switch (v.kind) {
    case ValueKind::String:
      return castFromString(target, arg.value);
    case ValueKind::Numeric:
      return castFromNumeric(target, v);
    case ValueKind::Boolean:
      switch (target) {
        case CastTarget::Boolean:
          return booleanTerm(v.boolean);
        case CastTarget::Integer:
          return integerTerm(v.boolean ? 1 : 0);
        case CastTarget::Decimal:
          return decimalTerm(Decimal(v.boolean ? 1 : 0), true);
        case CastTarget::Float:
          return floatTerm(v.boolean ? 1.0f : 0.0f);
        case CastTarget::Double:
          return doubleTerm(v.boolean ? 1.0 : 0.0);
        default:
          return std::nullopt;
      }
    case ValueKind::Temporal: {
      const DateTime& d = v.dt;
      switch (target) {
        case CastTarget::DateTime:
          if (d.kind == TemporalKind::Time) return std::nullopt;
          {
            DateTime r = d;
            r.kind = TemporalKind::DateTime;
            return temporalTerm(r);
          }
        case CastTarget::Date:
          if (d.kind == TemporalKind::Time) return std::nullopt;
          {
            DateTime r = d;
            r.kind = TemporalKind::Date;
            r.hour = r.minute = r.second = 0;
            r.frac = 0;
            return temporalTerm(r);
          }
        case CastTarget::Time:
          if (d.kind == TemporalKind::Date) return std::nullopt;
          {
            DateTime r = d;
            r.kind = TemporalKind::Time;
            r.year = 1972;
            r.month = 12;
            r.day = 31;
            return temporalTerm(r);
          }
        default:
          return std::nullopt;
      }
    }
    default:
      return std::nullopt;
  }
}

}  // namespace rkg::query::expr
