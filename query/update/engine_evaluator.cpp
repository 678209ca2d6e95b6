// SPDX-License-Identifier: MIT
// WHERE clauses of updates: algebra -> optimize -> plan -> solutions, as in query/engine.cpp.
#include "query/update/engine_evaluator.h"

#include "query/algebra/algebra.h"
#include "query/eval/eval.h"
#include "query/opt/optimizer.h"

namespace rkg::query::update {
namespace {

using storage::Term;
using storage::TermId;

class EngineEvaluator final : public PatternEvaluator {
 public:
  void evaluate(const storage::Snapshot& snap, const ast::GroupGraphPattern& where,
                const UpdateDataset& dataset,
                const std::function<void(const Solution&)>& onSolution) override {
    auto ids = [&](const std::vector<std::string>& iris) {
      return query::eval::graphIds(snap, iris);
    };
    query::eval::Dataset ds;
    if (dataset.defaultGraphs) ds.defaultGraphs = ids(*dataset.defaultGraphs);
    if (dataset.namedGraphs) ds.namedGraphs = ids(*dataset.namedGraphs);
    query::eval::ExecContext ctx(snap, std::move(ds));
    query::algebra::Op op = query::algebra::translate(where);
    query::eval::StoreEstimator estimator(ctx, nullptr);
    op = query::opt::optimize(std::move(op), query::opt::Options{}, &estimator);
    query::eval::PhysicalPlan plan = query::eval::buildPlan(std::move(op), ctx, nullptr);
    std::vector<std::pair<std::string, int>> vars;
    for (const auto& name : plan.vars.names())
      if (!name.empty() && name[0] != '?' && name[0] != '.')
        vars.emplace_back(name, plan.vars.find(name));
    Solution sol;
    query::eval::forEachSolution(plan, ctx, [&](const TermId* row) {
      sol.clear();
      for (const auto& [name, slot] : vars)
        if (TermId id = row[slot]) sol.emplace(name, ctx.term(id));
      onSolution(sol);
      return true;
    });
  }
};

}  // namespace

std::unique_ptr<PatternEvaluator> makeEngineEvaluator() {
  return std::make_unique<EngineEvaluator>();
}

}  // namespace rkg::query::update
