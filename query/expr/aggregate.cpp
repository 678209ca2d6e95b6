// SPDX-License-Identifier: MIT
#include "query/expr/aggregate.h"

#include "query/expr/operators.h"
#include "query/expr/order.h"
#include "query/expr/unicode.h"

namespace rkg::query::expr {

void SumAccumulator::add(TermView t) {
  if (error_) return;
  add(readValue(t));
}

void SumAccumulator::add(const Value& v) {
  if (error_) return;
  if (v.kind != ValueKind::Numeric) {
    error_ = true;
    return;
  }
  auto r = arithmetic(ArithOp::Add, sum_, v);
  if (!r) {
    error_ = true;
    return;
  }
  sum_ = std::move(*r);
  ++count_;
}

std::optional<Value> SumAccumulator::value() const {
  if (error_) return std::nullopt;
  return sum_;
}

std::optional<Term> SumAccumulator::result() const {
  if (error_) return std::nullopt;
  return toTerm(sum_);
}

std::optional<Term> AvgAccumulator::result() const {
  auto s = sum_.value();
  if (!s) return std::nullopt;
  if (sum_.count() == 0) return integerTerm(0);
  auto r = arithmetic(ArithOp::Div, *s, Value::integer(Decimal(sum_.count())));
  if (!r) return std::nullopt;
  return toTerm(*r);
}

void MinMaxAccumulator::add(TermView t) {
  if (error_) return;
  if (!best_) {
    best_ = Term::fromView(t);
    return;
  }
  TermView b = best_->view();
  int c = orderCompare(&t, &b);
  if (max_ ? c > 0 : c < 0) best_ = Term::fromView(t);
}

std::optional<Term> MinMaxAccumulator::result() const {
  if (error_) return std::nullopt;
  return best_;
}

void GroupConcatAccumulator::add(TermView t) {
  if (error_) return;
  if (t.kind != TermKind::Literal) {
    error_ = true;
    return;
  }
  if (first_) {
    lang_ = t.lang;
    first_ = false;
  } else {
    out_ += sep_;
    if (sameLang_ && !asciiEqualsIgnoreCase(lang_, t.lang)) sameLang_ = false;
  }
  out_ += t.value;
}

std::optional<Term> GroupConcatAccumulator::result() const {
  if (error_) return std::nullopt;
  if (!first_ && sameLang_ && !lang_.empty()) return Term::langLiteral(out_, lang_);
  return stringTerm(out_);
}

}  // namespace rkg::query::expr
