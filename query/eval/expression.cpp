// SPDX-License-Identifier: MIT
// Evaluation of compiled expressions with SPARQL's error semantics, fast paths on inline ids.
#include "query/eval/expression.h"

#include "query/algebra/algebra.h"
#include "query/expr/value.h"

namespace rkg::query::eval {
namespace {

using expr::Tri;
using query::ExprKind;
using storage::IdTag;

bool isCompare(ExprKind k) {
  return k == ExprKind::Equal || k == ExprKind::NotEqual || k == ExprKind::Less ||
         k == ExprKind::Greater || k == ExprKind::LessEqual || k == ExprKind::GreaterEqual;
}

expr::CompareOp compareOp(ExprKind k) {
  switch (k) {
    case ExprKind::Equal:
      return expr::CompareOp::Eq;
    case ExprKind::NotEqual:
      return expr::CompareOp::Ne;
    case ExprKind::Less:
      return expr::CompareOp::Lt;
    case ExprKind::Greater:
      return expr::CompareOp::Gt;
    case ExprKind::LessEqual:
      return expr::CompareOp::Le;
    default:
      return expr::CompareOp::Ge;
  }
}

// Ids that a simple argument (variable or constant) has without evaluation.
std::optional<TermId> directId(const CompiledExpr& e, const TermId* row) {
  if (e.kind == ExprKind::Variable) {
    TermId id = row[e.slot];
    if (id == 0) return std::nullopt;
    return id;
  }
  if (e.kind == ExprKind::Constant && e.constId != 0) return e.constId;
  return std::nullopt;
}

bool simple(const CompiledExpr& e) {
  return e.kind == ExprKind::Variable || (e.kind == ExprKind::Constant && e.constId != 0);
}

// Compares inline ids of the same numeric/temporal kind without decoding.
std::optional<bool> fastCompare(ExprKind k, TermId a, TermId b) {
  IdTag ta = storage::idTag(a), tb = storage::idTag(b);
  std::optional<int> c;
  if (ta == tb && (ta == IdTag::Integer || ta == IdTag::Boolean)) {
    auto x = static_cast<std::int64_t>(a), y = static_cast<std::int64_t>(b);
    c = x < y ? -1 : x > y ? 1 : 0;
  } else if (ta == tb && ta == IdTag::DateTime) {
    auto x = storage::inlineDateTimeMillis(a), y = storage::inlineDateTimeMillis(b);
    c = x < y ? -1 : x > y ? 1 : 0;
  } else if ((k == ExprKind::Equal || k == ExprKind::NotEqual) &&
             (ta == IdTag::Iri || ta == IdTag::Blank || tb == IdTag::Iri || tb == IdTag::Blank)) {
    // An IRI or blank node equals only itself (RDFterm-equal), whatever the other side is.
    bool eq = a == b;
    return k == ExprKind::Equal ? eq : !eq;
  }
  if (!c) return std::nullopt;
  switch (k) {
    case ExprKind::Equal:
      return *c == 0;
    case ExprKind::NotEqual:
      return *c != 0;
    case ExprKind::Less:
      return *c < 0;
    case ExprKind::Greater:
      return *c > 0;
    case ExprKind::LessEqual:
      return *c <= 0;
    default:
      return *c >= 0;
  }
}

std::optional<bool> evalExists(const CompiledExpr& e, const TermId* row, ExecContext& ctx) {
  Batch b(e.exists->width);
  e.exists->open(ctx, row);
  bool any = e.exists->next(b);
  e.exists->close();
  return any;
}

std::optional<Term> evalTerm(const CompiledExpr& e, const TermId* row, ExecContext& ctx);

// The arguments' values, and views of them for the function tables (false: an argument is
// an expression error).
bool argumentViews(const std::vector<CompiledExpr>& args, const TermId* row, ExecContext& ctx,
                   std::vector<Term>& vals, std::vector<storage::TermView>& views) {
  vals.reserve(args.size());
  for (const auto& a : args) {
    auto v = evalTerm(a, row, ctx);
    if (!v) return false;
    vals.push_back(std::move(*v));
  }
  views.reserve(vals.size());
  for (const auto& v : vals) views.push_back(v.view());
  return true;
}

std::optional<Term> boolTerm(Tri t) {
  if (t == Tri::Error) return std::nullopt;
  return expr::booleanTerm(t == Tri::True);
}

std::optional<Term> evalBuiltin(const CompiledExpr& e, const TermId* row, ExecContext& ctx) {
  using expr::Builtin;
  Builtin b = *e.builtin;
  switch (b) {
    case Builtin::Bound:
      return expr::booleanTerm(!e.args.empty() && e.args[0].kind == ExprKind::Variable &&
                               row[e.args[0].slot] != 0);
    case Builtin::If: {
      Tri c = evalBool(e.args[0], row, ctx);
      if (c == Tri::Error) return std::nullopt;
      return evalTerm(e.args[c == Tri::True ? 1 : 2], row, ctx);
    }
    case Builtin::Coalesce:
      for (const auto& a : e.args)
        if (auto v = evalTerm(a, row, ctx)) return v;
      return std::nullopt;
    case Builtin::Exists:
    case Builtin::NotExists:
      return std::nullopt;
    case Builtin::SameTerm: {
      auto a = evalId(e.args[0], row, ctx), c = evalId(e.args[1], row, ctx);
      if (!a || !c) return std::nullopt;
      if (*a == *c) return expr::booleanTerm(true);
      return expr::booleanTerm(expr::sameTerm(ctx.term(*a).view(), ctx.term(*c).view()));
    }
    default:
      break;
  }
  std::vector<Term> vals;
  std::vector<storage::TermView> views;
  if (!argumentViews(e.args, row, ctx, vals, views)) return std::nullopt;
  return expr::callBuiltin(b, views, ctx.functions());
}

// The execution context as extension functions on ids see it.
class Scope final : public expr::IdScope {
 public:
  explicit Scope(ExecContext& ctx) : ctx_(ctx) {}
  const storage::Snapshot& snapshot() const override { return ctx_.snapshot(); }
  const Term& term(TermId id) override { return ctx_.term(id); }
  TermId intern(const Term& t) override { return ctx_.intern(t); }
  expr::FunctionContext& functions() override { return ctx_.functions(); }

 private:
  ExecContext& ctx_;
};

bool arityFits(const expr::ExtensionFunction* f, std::size_t n) {
  return f && n >= f->arity.min && (f->arity.max == expr::kVariadic || n <= f->arity.max);
}

// A call of an extension function with onIds: its arguments as ids.
std::optional<TermId> callOnIds(const CompiledExpr& e, const TermId* row, ExecContext& ctx) {
  std::vector<TermId> ids;
  ids.reserve(e.args.size());
  for (const auto& a : e.args) {
    auto id = evalId(a, row, ctx);
    if (!id) return std::nullopt;
    ids.push_back(*id);
  }
  Scope scope(ctx);
  return e.function->onIds(ids, scope);
}

// A call of an extension function: on ids when it has onIds, else on the argument terms.
std::optional<Term> evalFunction(const CompiledExpr& e, const TermId* row, ExecContext& ctx) {
  if (!arityFits(e.function, e.args.size())) return std::nullopt;
  if (e.function->onIds) {
    auto id = callOnIds(e, row, ctx);
    if (!id) return std::nullopt;
    return ctx.term(*id);
  }
  std::vector<Term> vals;
  std::vector<storage::TermView> views;
  if (!argumentViews(e.args, row, ctx, vals, views)) return std::nullopt;
  return e.function->onValues(views, ctx.functions());
}

std::optional<Term> evalTerm(const CompiledExpr& e, const TermId* row, ExecContext& ctx) {
  switch (e.kind) {
    case ExprKind::Constant:
      return e.constTerm;
    case ExprKind::Variable: {
      TermId id = row[e.slot];
      if (id == 0) return std::nullopt;
      return ctx.term(id);
    }
    case ExprKind::Or:
    case ExprKind::And:
    case ExprKind::Not:
    case ExprKind::Equal:
    case ExprKind::NotEqual:
    case ExprKind::Less:
    case ExprKind::Greater:
    case ExprKind::LessEqual:
    case ExprKind::GreaterEqual:
    case ExprKind::In:
    case ExprKind::NotIn:
    case ExprKind::Exists:
    case ExprKind::NotExists:
      return boolTerm(evalBool(e, row, ctx));
    case ExprKind::Add:
    case ExprKind::Subtract:
    case ExprKind::Multiply:
    case ExprKind::Divide: {
      auto a = evalTerm(e.args[0], row, ctx);
      if (!a) return std::nullopt;
      auto b = evalTerm(e.args[1], row, ctx);
      if (!b) return std::nullopt;
      expr::ArithOp op = e.kind == ExprKind::Add        ? expr::ArithOp::Add
                         : e.kind == ExprKind::Subtract ? expr::ArithOp::Sub
                         : e.kind == ExprKind::Multiply ? expr::ArithOp::Mul
                                                        : expr::ArithOp::Div;
      return expr::arithmetic(op, a->view(), b->view());
    }
    case ExprKind::UnaryPlus:
    case ExprKind::UnaryMinus: {
      auto a = evalTerm(e.args[0], row, ctx);
      if (!a) return std::nullopt;
      return e.kind == ExprKind::UnaryPlus ? expr::unaryPlus(a->view())
                                           : expr::unaryMinus(a->view());
    }
    case ExprKind::Builtin:
      if (!e.builtin) return std::nullopt;
      return evalBuiltin(e, row, ctx);
    case ExprKind::Function:
      return evalFunction(e, row, ctx);
    case ExprKind::Aggregate:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

Tri evalBool(const CompiledExpr& e, const TermId* row, ExecContext& ctx) {
  switch (e.kind) {
    case ExprKind::Or: {
      Tri a = evalBool(e.args[0], row, ctx);
      if (a == Tri::True) return a;
      return expr::logicalOr(a, evalBool(e.args[1], row, ctx));
    }
    case ExprKind::And: {
      Tri a = evalBool(e.args[0], row, ctx);
      if (a == Tri::False) return a;
      return expr::logicalAnd(a, evalBool(e.args[1], row, ctx));
    }
    case ExprKind::Not:
      return expr::logicalNot(evalBool(e.args[0], row, ctx));
    case ExprKind::Exists:
      return expr::toTri(evalExists(e, row, ctx));
    case ExprKind::NotExists:
      return expr::logicalNot(expr::toTri(evalExists(e, row, ctx)));
    case ExprKind::In:
    case ExprKind::NotIn: {
      auto lhs = evalTerm(e.args[0], row, ctx);
      if (!lhs) return Tri::Error;
      std::vector<std::optional<Term>> items;
      for (std::size_t i = 1; i < e.args.size(); ++i)
        items.push_back(evalTerm(e.args[i], row, ctx));
      std::vector<std::optional<storage::TermView>> views;
      for (const auto& it : items) views.push_back(it ? std::optional(it->view()) : std::nullopt);
      Tri r = expr::inList(lhs->view(), views);
      return e.kind == ExprKind::In ? r : expr::logicalNot(r);
    }
    default:
      break;
  }
  if (isCompare(e.kind)) {
    if (simple(e.args[0]) && simple(e.args[1])) {
      auto a = directId(e.args[0], row), b = directId(e.args[1], row);
      if (!a || !b) return Tri::Error;
      if (auto r = fastCompare(e.kind, *a, *b)) return expr::toTri(*r);
      return expr::toTri(
          expr::compare(compareOp(e.kind), ctx.term(*a).view(), ctx.term(*b).view()));
    }
    auto a = evalTerm(e.args[0], row, ctx);
    if (!a) return Tri::Error;
    auto b = evalTerm(e.args[1], row, ctx);
    if (!b) return Tri::Error;
    return expr::toTri(expr::compare(compareOp(e.kind), a->view(), b->view()));
  }
  if (e.kind == ExprKind::Variable) {
    TermId id = row[e.slot];
    if (id == 0) return Tri::Error;
    if (storage::idTag(id) == IdTag::Boolean) return expr::toTri(storage::inlineInteger(id) != 0);
    if (storage::idTag(id) == IdTag::Integer) return expr::toTri(storage::inlineInteger(id) != 0);
    return expr::toTri(expr::effectiveBooleanValue(ctx.term(id).view()));
  }
  auto t = evalTerm(e, row, ctx);
  if (!t) return Tri::Error;
  return expr::toTri(expr::effectiveBooleanValue(t->view()));
}

std::optional<TermId> evalId(const CompiledExpr& e, const TermId* row, ExecContext& ctx) {
  if (e.kind == ExprKind::Variable) {
    TermId id = row[e.slot];
    if (id == 0) return std::nullopt;
    return id;
  }
  if (e.kind == ExprKind::Constant && e.constId != 0) return e.constId;
  if (e.kind == ExprKind::Function && e.function && e.function->onIds &&
      arityFits(e.function, e.args.size()))
    return callOnIds(e, row, ctx);
  auto t = evalTerm(e, row, ctx);
  if (!t) return std::nullopt;
  return ctx.intern(*t);
}

std::string describe(const CompiledExpr& e) {
  switch (e.kind) {
    case ExprKind::Variable:
      return "#" + std::to_string(e.slot);
    case ExprKind::Constant:
      return storage::toNTriples(e.constTerm);
    default:
      break;
  }
  std::string s = "(";
  s += e.name.empty() ? std::to_string(static_cast<int>(e.kind)) : e.name;
  for (const auto& a : e.args) s += " " + describe(a);
  if (e.exists) s += " {pattern}";
  return s + ")";
}

}  // namespace rkg::query::eval
