// SPDX-License-Identifier: MIT
// Pass: FILTER conjuncts move towards the patterns that bind their variables (into a join
// side, the left of an OPTIONAL, both union branches, below BIND of another variable), so
// that BGP filters meet their scans (where ranges on inline ids become index ranges).
#include "query/opt/detail/passes.h"

namespace rkg::query::opt::detail {
namespace {

using algebra::Expr;
using algebra::Op;

bool movable(const Expr& e) {
  if (e.kind == query::ExprKind::Exists || e.kind == query::ExprKind::NotExists) return false;
  if (e.kind == query::ExprKind::Builtin &&
      (e.name == "RAND" || e.name == "NOW" || e.name == "UUID" || e.name == "STRUUID" ||
       e.name == "BNODE" || e.name == "BOUND" || e.name == "COALESCE" || e.name == "IF"))
    return false;
  for (const auto& a : e.args)
    if (!movable(a)) return false;
  return true;
}

bool subset(const std::set<std::string>& a, const std::set<std::string>& b) {
  for (const auto& v : a)
    if (!b.count(v)) return false;
  return true;
}

Op wrap(std::vector<Expr> exprs, Op op) {
  if (exprs.empty()) return op;
  return algebra::filter(std::move(exprs), std::move(op));
}

// Pushes `exprs` as deep into `op` as is correct; returns the rewritten operator.
Op push(std::vector<Expr> exprs, Op op) {
  std::vector<Expr> keep;
  if (op.is<algebra::Filter>()) {
    auto& f = op.as<algebra::Filter>();
    for (auto& e : f.exprs) exprs.push_back(std::move(e));
    return push(std::move(exprs), std::move(*f.input));
  }
  if (op.is<algebra::Join>()) {
    auto& j = op.as<algebra::Join>();
    auto lv = certainVariables(*j.left), rv = certainVariables(*j.right);
    std::vector<Expr> toL, toR;
    for (auto& e : exprs) {
      auto vars = expressionVariables(e);
      if (movable(e) && subset(vars, lv))
        toL.push_back(std::move(e));
      else if (movable(e) && subset(vars, rv))
        toR.push_back(std::move(e));
      else
        keep.push_back(std::move(e));
    }
    *j.left = push(std::move(toL), std::move(*j.left));
    *j.right = push(std::move(toR), std::move(*j.right));
    return wrap(std::move(keep), std::move(op));
  }
  if (op.is<algebra::LeftJoin>()) {
    auto& j = op.as<algebra::LeftJoin>();
    auto lv = certainVariables(*j.left);
    std::vector<Expr> toL;
    for (auto& e : exprs) {
      if (movable(e) && subset(expressionVariables(e), lv))
        toL.push_back(std::move(e));
      else
        keep.push_back(std::move(e));
    }
    *j.left = push(std::move(toL), std::move(*j.left));
    *j.right = push({}, std::move(*j.right));
    return wrap(std::move(keep), std::move(op));
  }
  if (op.is<algebra::Union>()) {
    auto& u = op.as<algebra::Union>();
    std::vector<Expr> both;
    for (auto& e : exprs) (movable(e) ? both : keep).push_back(std::move(e));
    *u.left = push(both, std::move(*u.left));
    *u.right = push(std::move(both), std::move(*u.right));
    return wrap(std::move(keep), std::move(op));
  }
  if (op.is<algebra::Extend>()) {
    auto& x = op.as<algebra::Extend>();
    std::vector<Expr> down;
    for (auto& e : exprs) {
      if (movable(e) && !expressionVariables(e).count(x.var))
        down.push_back(std::move(e));
      else
        keep.push_back(std::move(e));
    }
    *x.input = push(std::move(down), std::move(*x.input));
    return wrap(std::move(keep), std::move(op));
  }
  // Anything else is a barrier: rewrite its children on their own.
  forEachChild(op, [](Op& c) { c = push({}, std::move(c)); });
  return wrap(std::move(exprs), std::move(op));
}

}  // namespace

algebra::Op pushFilters(algebra::Op op) { return push({}, std::move(op)); }

}  // namespace rkg::query::opt::detail
