// SPDX-License-Identifier: MIT
#include "query/expr/order.h"

#include <cmath>

#include "query/expr/unicode.h"

namespace rkg::query::expr {

namespace {

int rank(const Value& v) {
  switch (v.kind) {
    case ValueKind::Blank: return 1;
    case ValueKind::Iri: return 2;
    case ValueKind::String: return 3;
    case ValueKind::LangString: return 4;
    case ValueKind::Numeric: return 5;
    case ValueKind::Boolean: return 6;
    case ValueKind::Temporal:
      return v.dt.kind == TemporalKind::DateTime ? 7 : v.dt.kind == TemporalKind::Date ? 8 : 9;
    case ValueKind::Duration: return 10;
    case ValueKind::Other:
    case ValueKind::IllTyped: return 11;
  }
  return 11;
}

int sgn(int c) { return (c > 0) - (c < 0); }

template <typename T>
int cmp3(const T& a, const T& b) {
  return a < b ? -1 : b < a ? 1 : 0;
}

int compareNumbers(const Value& a, const Value& b) {
  if (a.num <= NumType::Decimal && b.num <= NumType::Decimal) {
    auto o = a.dec <=> b.dec;
    return o < 0 ? -1 : o > 0 ? 1 : 0;
  }
  double x = a.asDouble(), y = b.asDouble();
  bool nx = std::isnan(x), ny = std::isnan(y);
  if (nx || ny) return nx && ny ? 0 : nx ? -1 : 1;
  return cmp3(x, y);
}

int lexicalTieBreak(const Value& a, const Value& b) {
  int c = sgn(a.term.value.compare(b.term.value));
  if (c) return c;
  c = sgn(a.term.datatype.compare(b.term.datatype));
  if (c) return c;
  std::string la = asciiLower(a.term.lang), lb = asciiLower(b.term.lang);
  return sgn(la.compare(lb));
}

}  // namespace

int orderCompare(const Value& a, const Value& b) {
  int ra = rank(a), rb = rank(b);
  if (ra != rb) return ra < rb ? -1 : 1;
  int c = 0;
  switch (a.kind) {
    case ValueKind::Numeric: c = compareNumbers(a, b); break;
    case ValueKind::Boolean: c = cmp3(a.boolean, b.boolean); break;
    case ValueKind::Temporal: {
      auto o = totalOrderTemporal(a.dt, b.dt);
      c = o < 0 ? -1 : o > 0 ? 1 : 0;
      break;
    }
    case ValueKind::Duration: {
      c = cmp3(a.dur.months, b.dur.months);
      if (!c) c = cmp3(a.dur.seconds, b.dur.seconds);
      if (!c) c = cmp3(a.dur.frac, b.dur.frac);
      break;
    }
    case ValueKind::LangString: {
      c = sgn(a.term.value.compare(b.term.value));
      break;
    }
    case ValueKind::Other:
    case ValueKind::IllTyped: {
      c = sgn(a.term.datatype.compare(b.term.datatype));
      break;
    }
    default: break;  // IRIs, blank nodes, strings: lexical order below
  }
  if (c) return c;
  return lexicalTieBreak(a, b);
}

int orderCompare(const TermView* a, const TermView* b) {
  if (!a || !b) return (a != nullptr) - (b != nullptr);
  // Fast paths that need no value reading.
  if (a->kind != b->kind) return static_cast<int>(a->kind == TermKind::Blank ? 0 : a->kind == TermKind::Iri ? 1 : 2) <
                                         static_cast<int>(b->kind == TermKind::Blank ? 0 : b->kind == TermKind::Iri ? 1 : 2)
                                     ? -1
                                     : 1;
  if (a->kind != TermKind::Literal) return sgn(a->value.compare(b->value));
  return orderCompare(readValue(*a), readValue(*b));
}

int orderCompare(const std::optional<TermView>& a, const std::optional<TermView>& b) {
  return orderCompare(a ? &*a : nullptr, b ? &*b : nullptr);
}

}  // namespace rkg::query::expr
