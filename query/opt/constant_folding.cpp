// SPDX-License-Identifier: MIT
// Pass: sub-expressions over constants only (arithmetic, comparisons, logic) are computed
// once; FILTER conjuncts that fold to true disappear.
#include "query/expr/operators.h"
#include "query/expr/value.h"
#include "query/opt/detail/passes.h"

namespace rkg::query::opt::detail {
namespace {

using algebra::Expr;
using query::ExprKind;

bool isConst(const Expr& e) { return e.kind == ExprKind::Constant; }

Expr constant(const storage::Term& t) { return Expr::constant(query::Node::fromTerm(t)); }

void fold(Expr& e) {
  for (auto& a : e.args) fold(a);
  if (e.pattern) *e.pattern = foldConstants(std::move(*e.pattern));
  const bool binary = e.args.size() == 2 && isConst(e.args[0]) && isConst(e.args[1]);
  switch (e.kind) {
    case ExprKind::Add:
    case ExprKind::Subtract:
    case ExprKind::Multiply:
    case ExprKind::Divide: {
      if (!binary) return;
      auto op = e.kind == ExprKind::Add        ? expr::ArithOp::Add
                : e.kind == ExprKind::Subtract ? expr::ArithOp::Sub
                : e.kind == ExprKind::Multiply ? expr::ArithOp::Mul
                                               : expr::ArithOp::Div;
      if (auto r = expr::arithmetic(op, e.args[0].node.termView(), e.args[1].node.termView()))
        e = constant(*r);
      return;
    }
    case ExprKind::Equal:
    case ExprKind::NotEqual:
    case ExprKind::Less:
    case ExprKind::Greater:
    case ExprKind::LessEqual:
    case ExprKind::GreaterEqual: {
      if (!binary) return;
      auto op = e.kind == ExprKind::Equal       ? expr::CompareOp::Eq
                : e.kind == ExprKind::NotEqual  ? expr::CompareOp::Ne
                : e.kind == ExprKind::Less      ? expr::CompareOp::Lt
                : e.kind == ExprKind::Greater   ? expr::CompareOp::Gt
                : e.kind == ExprKind::LessEqual ? expr::CompareOp::Le
                                                : expr::CompareOp::Ge;
      if (auto r = expr::compare(op, e.args[0].node.termView(), e.args[1].node.termView()))
        e = constant(expr::booleanTerm(*r));
      return;
    }
    default:
      return;
  }
}

bool isTrue(const Expr& e) {
  if (!isConst(e) || !e.node.isLiteral()) return false;
  auto b = expr::effectiveBooleanValue(e.node.termView());
  return b && *b;
}

}  // namespace

algebra::Op foldConstants(algebra::Op op) {
  forEachChild(op, [](algebra::Op& c) { c = foldConstants(std::move(c)); });
  if (op.is<algebra::Filter>()) {
    auto& f = op.as<algebra::Filter>();
    std::vector<Expr> kept;
    for (auto& e : f.exprs) {
      fold(e);
      if (!isTrue(e)) kept.push_back(std::move(e));
    }
    if (kept.empty()) return std::move(*f.input);
    f.exprs = std::move(kept);
  } else if (op.is<algebra::LeftJoin>()) {
    for (auto& e : op.as<algebra::LeftJoin>().filter) fold(e);
  } else if (op.is<algebra::Extend>()) {
    fold(op.as<algebra::Extend>().expr);
  }
  return op;
}

}  // namespace rkg::query::opt::detail
