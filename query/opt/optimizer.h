// SPDX-License-Identifier: MIT
// The query optimizer: an ordered list of small algebra-to-algebra passes, each switchable
// and timed (merge BGPs, fold constants, push filters, order joins, push limits).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "query/algebra/algebra.h"

namespace rkg::query::opt {

/// Cardinality estimates the passes consult; the evaluator implements it over the store's
/// statistics (`count` with a cap, per-predicate counts).
class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Estimated matches of `t` when the variables in `bound` already have values.
  virtual double triple(const algebra::Triple& t, const std::set<std::string>& bound) const = 0;
  /// Called between passes and in long loops; throws to stop optimizing (the query's
  /// deadline or cancellation).
  virtual void check() const {}
};

/// Which passes run (all by default).
struct Options {
  bool mergeBgps = true;
  bool foldConstants = true;
  bool pushFilters = true;
  bool orderJoins = true;
  bool pushLimits = true;
};

/// How long one pass took.
struct PassTiming {
  std::string pass;
  double micros = 0;
};

/// Runs the enabled passes in order. `estimator` may be null (join ordering is then skipped).
algebra::Op optimize(algebra::Op op, const Options& options, const Estimator* estimator,
                     std::vector<PassTiming>* timings = nullptr);

/// Orders a BGP's triples greedily: the cheapest next (given the variables bound so far),
/// preferring triples that share a variable with those already placed. Above
/// kGreedyTriples triples (a long sequence path becomes one triple a step) each triple is
/// estimated once: the cheapest first, then the cheapest connected to those placed.
inline constexpr std::size_t kGreedyTriples = 64;
std::vector<algebra::Triple> orderTriples(std::vector<algebra::Triple> triples,
                                          std::set<std::string> bound, const Estimator& est);

/// The variables mentioned by an expression (EXISTS patterns included).
std::set<std::string> expressionVariables(const algebra::Expr& e);
/// The variables every solution of `op` binds.
std::set<std::string> certainVariables(const algebra::Op& op);

}  // namespace rkg::query::opt
