// SPDX-License-Identifier: MIT
// The ORDER BY order (§15.1): a total order over optional terms for sorting, also used by
// MIN and MAX. Unbound < blank nodes < IRIs < literals. Literals are grouped by kind of
// value (strings, language-tagged strings, numbers, booleans, dateTimes, dates, times,
// durations, then other and ill-typed literals); within a group by value where values
// compare (numbers across types, dates with time zones taken as UTC when absent, NaN
// first), ties and the rest by lexical form, datatype IRI and language tag — so two terms
// compare equal only when they are the same term.
#pragma once

#include <optional>

#include "query/expr/value.h"

namespace rkg::query::expr {

/// <0, 0, >0. A null pointer is an unbound value.
int orderCompare(const TermView* a, const TermView* b);
int orderCompare(const std::optional<TermView>& a, const std::optional<TermView>& b);
inline int orderCompare(TermView a, TermView b) { return orderCompare(&a, &b); }
/// Same on values read beforehand (an evaluator can read each sort key once).
int orderCompare(const Value& a, const Value& b);

/// Strict-weak-ordering functor for std::sort over terms.
struct TermOrderLess {
  bool operator()(const Term& a, const Term& b) const {
    TermView x = a.view(), y = b.view();
    return orderCompare(&x, &y) < 0;
  }
};

}  // namespace rkg::query::expr
