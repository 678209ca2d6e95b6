// SPDX-License-Identifier: MIT
// The pass list and shared analyses (variables of expressions, certainly bound variables).
#include "query/opt/optimizer.h"

#include <chrono>
#include <functional>

#include "query/opt/detail/passes.h"

namespace rkg::query::opt {

algebra::Op optimize(algebra::Op op, const Options& options, const Estimator* estimator,
                     std::vector<PassTiming>* timings) {
  struct Pass {
    const char* name;
    bool enabled;
    std::function<algebra::Op(algebra::Op)> run;
  };
  const Pass passes[] = {
      {"merge-bgps", options.mergeBgps, detail::mergeBgps},
      {"fold-constants", options.foldConstants, detail::foldConstants},
      {"push-filters", options.pushFilters, detail::pushFilters},
      {"merge-bgps", options.mergeBgps, detail::mergeBgps},
      {"order-joins", options.orderJoins && estimator != nullptr,
       [&](algebra::Op o) { return detail::orderJoins(std::move(o), *estimator); }},
      {"push-limits", options.pushLimits, detail::pushLimits},
  };
  for (const auto& p : passes) {
    if (!p.enabled) continue;
    if (estimator) estimator->check();
    auto t0 = std::chrono::steady_clock::now();
    op = p.run(std::move(op));
    if (timings)
      timings->push_back(
          {p.name, std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                       .count()});
  }
  return op;
}

namespace {
void collect(const algebra::Expr& e, std::set<std::string>& out);
void collectOp(const algebra::Op& op, std::set<std::string>& out) {
  for (auto& v : algebra::inScopeVariables(op)) out.insert(v);
}
void collect(const algebra::Expr& e, std::set<std::string>& out) {
  if (e.kind == query::ExprKind::Variable) out.insert(e.node.value);
  for (const auto& a : e.args) collect(a, out);
  if (e.pattern) collectOp(*e.pattern, out);
}
void nodeVar(const query::Node& n, std::set<std::string>& out) {
  if (n.isVar()) out.insert(n.value);
}
}  // namespace

std::set<std::string> expressionVariables(const algebra::Expr& e) {
  std::set<std::string> out;
  collect(e, out);
  return out;
}

std::set<std::string> certainVariables(const algebra::Op& op) {
  using namespace algebra;
  std::set<std::string> out;
  std::visit(
      [&](const auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, Bgp>) {
          for (const auto& t : n.triples) {
            nodeVar(t.s, out);
            nodeVar(t.p, out);
            nodeVar(t.o, out);
          }
        } else if constexpr (std::is_same_v<T, PathPattern>) {
          nodeVar(n.s, out);
          nodeVar(n.o, out);
        } else if constexpr (std::is_same_v<T, Join>) {
          out = certainVariables(*n.left);
          for (auto& v : certainVariables(*n.right)) out.insert(v);
        } else if constexpr (std::is_same_v<T, LeftJoin> || std::is_same_v<T, Minus>) {
          out = certainVariables(*n.left);
        } else if constexpr (std::is_same_v<T, Union>) {
          auto a = certainVariables(*n.left), b = certainVariables(*n.right);
          for (auto& v : a)
            if (b.count(v)) out.insert(v);
        } else if constexpr (std::is_same_v<T, Filter> || std::is_same_v<T, Extend> ||
                             std::is_same_v<T, OrderBy> || std::is_same_v<T, Distinct> ||
                             std::is_same_v<T, Reduced> || std::is_same_v<T, Slice>) {
          out = certainVariables(*n.input);
        } else if constexpr (std::is_same_v<T, Graph>) {
          out = certainVariables(*n.input);
          nodeVar(n.name, out);
        } else if constexpr (std::is_same_v<T, Project>) {
          auto in = certainVariables(*n.input);
          for (const auto& v : n.vars)
            if (in.count(v)) out.insert(v);
        } else if constexpr (std::is_same_v<T, Group>) {
          for (const auto& k : n.keys) {
            if (!k.var.empty()) continue;  // (expr AS ?v) may be an error
            if (k.expr.kind == ExprKind::Variable) {
              auto in = certainVariables(*n.input);
              if (in.count(k.expr.node.value)) out.insert(k.expr.node.value);
            }
          }
        } else if constexpr (std::is_same_v<T, Values>) {
          for (std::size_t i = 0; i < n.vars.size(); ++i) {
            bool all = !n.rows.empty();
            for (const auto& r : n.rows) all &= r[i].has_value();
            if (all) out.insert(n.vars[i]);
          }
        }
      },
      op.v);
  return out;
}

}  // namespace rkg::query::opt
