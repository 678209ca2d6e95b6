// SPDX-License-Identifier: MIT
#include "query/expr/operators.h"

#include <cmath>

#include "query/expr/unicode.h"

namespace rkg::query::expr {

namespace {

Order fromOrdering(std::strong_ordering o) {
  return o < 0 ? Order::Less : o > 0 ? Order::Greater : Order::Equal;
}

Order compareDoubles(double x, double y) {
  if (std::isnan(x) || std::isnan(y)) return Order::Unordered;
  return x < y ? Order::Less : x > y ? Order::Greater : Order::Equal;
}

Order compareNumeric(const Value& a, const Value& b) {
  if (a.num <= NumType::Decimal && b.num <= NumType::Decimal) return fromOrdering(a.dec <=> b.dec);
  return compareDoubles(a.asDouble(), b.asDouble());
}

bool identicalLiteral(const Value& a, const Value& b) {
  return a.term.value == b.term.value && a.term.datatype == b.term.datatype &&
         asciiEqualsIgnoreCase(a.term.lang, b.term.lang);
}

Order compareDurations(const Duration& a, const Duration& b) {
  bool ym = a.kind == DurationKind::YearMonth && b.kind == DurationKind::YearMonth;
  bool dt = a.kind == DurationKind::DayTime && b.kind == DurationKind::DayTime;
  if (ym) return fromOrdering(a.months <=> b.months);
  if (dt) {
    auto o = a.seconds <=> b.seconds;
    if (o == 0) o = a.frac <=> b.frac;
    return fromOrdering(o);
  }
  return a == b ? Order::EqualNoOrder : Order::NotEqual;
}

}  // namespace

Order compareValues(const Value& a, const Value& b) {
  if (a.kind == ValueKind::Iri || a.kind == ValueKind::Blank || b.kind == ValueKind::Iri ||
      b.kind == ValueKind::Blank) {
    return a.kind == b.kind && a.term.value == b.term.value ? Order::EqualNoOrder : Order::NotEqual;
  }
  if (a.kind == ValueKind::Other || a.kind == ValueKind::IllTyped || b.kind == ValueKind::Other ||
      b.kind == ValueKind::IllTyped) {
    return identicalLiteral(a, b) ? Order::EqualNoOrder : Order::Indeterminate;
  }
  if (a.kind != b.kind) return Order::NotEqual;
  switch (a.kind) {
    case ValueKind::Numeric: return compareNumeric(a, b);
    case ValueKind::String: {
      int c = a.term.value.compare(b.term.value);
      return c < 0 ? Order::Less : c > 0 ? Order::Greater : Order::Equal;
    }
    case ValueKind::LangString: {
      if (!asciiEqualsIgnoreCase(a.term.lang, b.term.lang)) return Order::NotEqual;
      int c = a.term.value.compare(b.term.value);
      return c < 0 ? Order::Less : c > 0 ? Order::Greater : Order::Equal;
    }
    case ValueKind::Boolean: return fromOrdering(a.boolean <=> b.boolean);
    case ValueKind::Temporal: {
      if (a.dt.kind != b.dt.kind) return Order::NotEqual;
      switch (compareTemporal(a.dt, b.dt)) {
        case PartialOrder::Less: return Order::Less;
        case PartialOrder::Equal: return Order::Equal;
        case PartialOrder::Greater: return Order::Greater;
        case PartialOrder::Indeterminate: return Order::Indeterminate;
      }
      return Order::Indeterminate;
    }
    case ValueKind::Duration: return compareDurations(a.dur, b.dur);
    default: return Order::TypeError;
  }
}

std::optional<bool> applyCompare(CompareOp op, Order o) {
  switch (o) {
    case Order::Indeterminate:
    case Order::TypeError: return std::nullopt;
    case Order::Unordered: return op == CompareOp::Ne;
    case Order::NotEqual:
      if (op == CompareOp::Eq) return false;
      if (op == CompareOp::Ne) return true;
      return std::nullopt;
    case Order::Less:
      return op == CompareOp::Ne || op == CompareOp::Lt || op == CompareOp::Le;
    case Order::Greater:
      return op == CompareOp::Ne || op == CompareOp::Gt || op == CompareOp::Ge;
    case Order::Equal:
      return op == CompareOp::Eq || op == CompareOp::Le || op == CompareOp::Ge;
    case Order::EqualNoOrder:
      if (op == CompareOp::Eq) return true;
      if (op == CompareOp::Ne) return false;
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<bool> compare(CompareOp op, TermView a, TermView b) {
  return applyCompare(op, compareValues(readValue(a), readValue(b)));
}

std::optional<bool> rdfTermEqual(TermView a, TermView b) {
  if (sameTerm(a, b)) return true;
  if (a.kind == TermKind::Literal && b.kind == TermKind::Literal) return std::nullopt;
  return false;
}

bool sameTerm(TermView a, TermView b) {
  return a.kind == b.kind && a.value == b.value && a.datatype == b.datatype && asciiEqualsIgnoreCase(a.lang, b.lang);
}

std::optional<bool> effectiveBooleanValue(const Value& v) {
  switch (v.kind) {
    case ValueKind::Boolean: return v.boolean;
    case ValueKind::Numeric:
      if (v.num <= NumType::Decimal) return !v.dec.isZero();
      return !(v.dbl == 0 || std::isnan(v.dbl));
    case ValueKind::String:
    case ValueKind::LangString: return !v.term.value.empty();
    case ValueKind::IllTyped:
      if (v.type == XsdType::Boolean || isNumericType(v.type)) return false;
      return std::nullopt;
    default: return std::nullopt;
  }
}

std::optional<bool> effectiveBooleanValue(TermView t) {
  // Fast paths for the literals FILTER sees most.
  if (t.kind == TermKind::Literal && t.datatype == vocab::kXsdBoolean) {
    if (t.value == "true") return true;
    if (t.value == "false") return false;
  }
  return effectiveBooleanValue(readValue(t));
}

namespace {

std::optional<Value> numericArith(ArithOp op, const Value& a, const Value& b) {
  NumType t = std::max(a.num, b.num);
  switch (t) {
    case NumType::Integer:
    case NumType::Decimal: {
      switch (op) {
        case ArithOp::Add: return t == NumType::Integer ? Value::integer(a.dec + b.dec) : Value::decimal(a.dec + b.dec);
        case ArithOp::Sub: return t == NumType::Integer ? Value::integer(a.dec - b.dec) : Value::decimal(a.dec - b.dec);
        case ArithOp::Mul: return t == NumType::Integer ? Value::integer(a.dec * b.dec) : Value::decimal(a.dec * b.dec);
        case ArithOp::Div: {
          auto q = Decimal::divide(a.dec, b.dec);
          if (!q) return std::nullopt;
          return Value::decimal(std::move(*q));
        }
      }
      return std::nullopt;
    }
    case NumType::Float: {
      float x = static_cast<float>(a.asDouble()), y = static_cast<float>(b.asDouble());
      switch (op) {
        case ArithOp::Add: return Value::ofFloat(x + y);
        case ArithOp::Sub: return Value::ofFloat(x - y);
        case ArithOp::Mul: return Value::ofFloat(x * y);
        case ArithOp::Div: return Value::ofFloat(x / y);
      }
      return std::nullopt;
    }
    case NumType::Double: {
      double x = a.asDouble(), y = b.asDouble();
      switch (op) {
        case ArithOp::Add: return Value::ofDouble(x + y);
        case ArithOp::Sub: return Value::ofDouble(x - y);
        case ArithOp::Mul: return Value::ofDouble(x * y);
        case ArithOp::Div: return Value::ofDouble(x / y);
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Value> arithmetic(ArithOp op, const Value& a, const Value& b) {
  if (a.kind == ValueKind::Numeric && b.kind == ValueKind::Numeric) return numericArith(op, a, b);
  if (a.kind == ValueKind::Temporal && b.kind == ValueKind::Temporal && op == ArithOp::Sub) {
    auto d = subtractTemporal(a.dt, b.dt);
    if (!d) return std::nullopt;
    return Value::ofDuration(*d);
  }
  if (a.kind == ValueKind::Temporal && b.kind == ValueKind::Duration && (op == ArithOp::Add || op == ArithOp::Sub)) {
    auto r = addDuration(a.dt, b.dur, op == ArithOp::Add ? 1 : -1);
    if (!r) return std::nullopt;
    return Value::ofDateTime(*r);
  }
  if (a.kind == ValueKind::Duration && b.kind == ValueKind::Temporal && op == ArithOp::Add) {
    auto r = addDuration(b.dt, a.dur, 1);
    if (!r) return std::nullopt;
    return Value::ofDateTime(*r);
  }
  if (a.kind == ValueKind::Duration && b.kind == ValueKind::Duration && (op == ArithOp::Add || op == ArithOp::Sub)) {
    auto r = addDurations(a.dur, b.dur, op == ArithOp::Add ? 1 : -1);
    if (!r) return std::nullopt;
    return Value::ofDuration(*r);
  }
  return std::nullopt;
}

std::optional<Term> arithmetic(ArithOp op, TermView a, TermView b) {
  auto r = arithmetic(op, readValue(a), readValue(b));
  if (!r) return std::nullopt;
  return toTerm(*r);
}

std::optional<Value> unaryMinus(const Value& a) {
  if (a.kind == ValueKind::Numeric) {
    switch (a.num) {
      case NumType::Integer: return Value::integer(-a.dec);
      case NumType::Decimal: return Value::decimal(-a.dec);
      case NumType::Float: return Value::ofFloat(-static_cast<float>(a.dbl));
      case NumType::Double: return Value::ofDouble(-a.dbl);
    }
  }
  if (a.kind == ValueKind::Duration) {
    Duration d = a.dur;
    d.months = -d.months;
    d.seconds = -d.seconds;
    d.frac = -d.frac;
    return Value::ofDuration(d);
  }
  return std::nullopt;
}

std::optional<Value> unaryPlus(const Value& a) {
  if (a.kind != ValueKind::Numeric && a.kind != ValueKind::Duration) return std::nullopt;
  Value r = a;
  if (r.kind == ValueKind::Numeric && isIntegerType(r.type)) r.type = XsdType::Integer;
  return r;
}

std::optional<Term> unaryMinus(TermView a) {
  auto r = unaryMinus(readValue(a));
  if (!r) return std::nullopt;
  return toTerm(*r);
}

std::optional<Term> unaryPlus(TermView a) {
  auto r = unaryPlus(readValue(a));
  if (!r) return std::nullopt;
  return toTerm(*r);  // the operand itself: unary plus keeps the term as written
}

Tri inList(TermView lhs, std::span<const std::optional<TermView>> list) {
  Value l = readValue(lhs);
  bool error = false;
  for (const auto& e : list) {
    if (!e) {
      error = true;
      continue;
    }
    auto r = compare(CompareOp::Eq, l, readValue(*e));
    if (!r) error = true;
    else if (*r) return Tri::True;
  }
  return error ? Tri::Error : Tri::False;
}

Tri inList(TermView lhs, std::span<const TermView> list) {
  Value l = readValue(lhs);
  bool error = false;
  for (const auto& e : list) {
    auto r = compare(CompareOp::Eq, l, readValue(e));
    if (!r) error = true;
    else if (*r) return Tri::True;
  }
  return error ? Tri::Error : Tri::False;
}

}  // namespace rkg::query::expr
