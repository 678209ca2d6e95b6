// SPDX-License-Identifier: MIT
// Physical planning and evaluation of optimized algebra over term ids (rkg_query_eval).
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "query/algebra/algebra.h"
#include "query/eval/context.h"
#include "query/eval/operator.h"
#include "query/opt/optimizer.h"
#include "storage/quad_store.h"

namespace rkg::query::eval {

/// The slot of each variable in a plan's rows.
class VariableTable {
 public:
  /// The slot of `name`, created on first use.
  int slot(const std::string& name);
  /// The slot of `name`, or -1.
  int find(const std::string& name) const;
  const std::vector<std::string>& names() const { return names_; }
  std::size_t size() const { return names_.size(); }

 private:
  std::unordered_map<std::string, int> slots_;
  std::vector<std::string> names_;
};

/// Capped pattern counts shared by the queries of one engine while its statistics are
/// current (they only steer join order, so they may be as stale as the statistics).
/// Thread-safe.
class CountCache {
 public:
  /// The count of `pattern` up to `cap`, from the cache or from `snap`.
  std::uint64_t count(const storage::Snapshot& snap, const storage::QuadPattern& pattern,
                      std::uint64_t cap);
  void clear();

 private:
  using Key = std::array<std::uint64_t, 8>;  // flags, s, p, o, g, range lo, range hi, cap
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  std::mutex mutex_;
  std::unordered_map<Key, std::uint64_t, KeyHash> counts_;
};

/// Cardinality estimates from the store: exact counts up to a cap for patterns with
/// constant subjects or objects, per-predicate statistics otherwise, memoized per query
/// (and across queries through `counts` when given).
class StoreEstimator final : public opt::Estimator {
 public:
  StoreEstimator(ExecContext& ctx, const storage::StoreStats* stats, CountCache* counts = nullptr);
  double triple(const algebra::Triple& t, const std::set<std::string>& bound) const override;
  /// The query's deadline and cancellation.
  void check() const override { ctx_.check(); }
  /// The number of quads matching `pattern`, counting at most `cap`.
  std::uint64_t count(const storage::QuadPattern& pattern, std::uint64_t cap) const;

 private:
  const storage::StoreStats::Predicate* predicate(storage::TermId p) const;
  ExecContext& ctx_;
  const storage::StoreStats* stats_;
  CountCache* counts_;
  mutable std::vector<std::pair<storage::TermId, const storage::StoreStats::Predicate*>>
      byPredicate_;  // sorted by id
  using MemoKey = std::array<storage::TermId, 6>;
  struct MemoHash {
    std::size_t operator()(const MemoKey& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (auto x : k) h = (h ^ x) * 0xff51afd7ed558ccdull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  mutable std::unordered_map<MemoKey, double, MemoHash> memo_;
};

/// An executable plan: the operator tree, its variable layout, and the algebra it came from.
struct PhysicalPlan {
  std::shared_ptr<const algebra::Op> algebra;
  VariableTable vars;
  OperatorPtr root;
  std::shared_ptr<void> keepAlive;  // planner state shared by operators built lazily
  /// The operator tree, one operator per line.
  std::string explain() const;
};

/// Builds the physical plan of `op` (already optimized) for the dataset of `ctx`.
/// `extraVars` get slots even if `op` never binds them (e.g. DESCRIBE and CONSTRUCT names).
/// `estimator` (optional) shares the counts already taken by the optimizer.
PhysicalPlan buildPlan(algebra::Op op, ExecContext& ctx, const storage::StoreStats* stats,
                       const std::vector<std::string>& extraVars = {},
                       const StoreEstimator* estimator = nullptr);

/// Runs a plan from the root with no bindings, calling `f(row)` for every solution.
template <class F>
void forEachSolution(PhysicalPlan& plan, ExecContext& ctx, F&& f) {
  std::vector<storage::TermId> seed(plan.vars.size(), 0);
  Batch b(plan.vars.size());
  plan.root->open(ctx, seed.data());
  while (plan.root->next(b)) {
    ctx.checkNow();
    for (std::size_t i = 0; i < b.rows(); ++i)
      if (!f(b.row(i))) {
        plan.root->close();
        return;
      }
  }
  plan.root->close();
}

}  // namespace rkg::query::eval
