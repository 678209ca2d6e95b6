// SPDX-License-Identifier: MIT
// Accumulators for the SPARQL aggregates that need value semantics (§18.5.1): SUM and AVG
// with numeric promotion, MIN and MAX in the ORDER BY order, GROUP_CONCAT. COUNT and SAMPLE
// need no values. DISTINCT is the evaluator's (it feeds each distinct term once).
// An error inside the group makes the aggregate an error (result() is nullopt), which the
// evaluator turns into an unbound value.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "query/expr/value.h"

namespace rkg::query::expr {

class SumAccumulator {
 public:
  /// A non-numeric term makes the sum an error.
  void add(TermView t);
  void add(const Term& t) { add(t.view()); }
  void add(const Value& v);
  void addError() { error_ = true; }
  /// "0"^^xsd:integer for an empty group.
  std::optional<Term> result() const;
  std::optional<Value> value() const;
  std::int64_t count() const { return count_; }

 private:
  Value sum_ = Value::integer(Decimal(0));
  std::int64_t count_ = 0;
  bool error_ = false;
};

class AvgAccumulator {
 public:
  void add(TermView t) { sum_.add(t); }
  void add(const Term& t) { sum_.add(t.view()); }
  void add(const Value& v) { sum_.add(v); }
  void addError() { sum_.addError(); }
  /// SUM / COUNT with op:numeric-divide (so integers average to a decimal); "0"^^xsd:integer
  /// for an empty group.
  std::optional<Term> result() const;

 private:
  SumAccumulator sum_;
};

class MinMaxAccumulator {
 public:
  explicit MinMaxAccumulator(bool max) : max_(max) {}
  void add(TermView t);
  void add(const Term& t) { add(t.view()); }
  void addError() { error_ = true; }
  /// nullopt for an empty group or after an error.
  std::optional<Term> result() const;

 private:
  bool max_;
  bool error_ = false;
  std::optional<Term> best_;
};

class GroupConcatAccumulator {
 public:
  explicit GroupConcatAccumulator(std::string separator = " ") : sep_(std::move(separator)) {}
  /// Literals contribute their lexical form; IRIs and blank nodes make it an error.
  void add(TermView t);
  void add(const Term& t) { add(t.view()); }
  void addError() { error_ = true; }
  /// A simple literal ("" for an empty group); the common language tag when every element
  /// had the same one.
  std::optional<Term> result() const;

 private:
  std::string sep_;
  std::string out_;
  std::string lang_;
  bool first_ = true;
  bool sameLang_ = true;
  bool error_ = false;
};

}  // namespace rkg::query::expr
