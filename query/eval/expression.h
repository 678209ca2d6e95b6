// SPDX-License-Identifier: MIT
// Expressions compiled against the plan's variable slots and evaluated on rows of ids.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "query/algebra/algebra.h"
#include "query/eval/context.h"
#include "query/eval/operator.h"
#include "query/expr/extension.h"
#include "query/expr/functions.h"
#include "query/expr/operators.h"

namespace rkg::query::eval {

/// A compiled expression node. EXISTS holds the plan of its pattern, opened per row with the
/// row as seed (the substitution of §18.6).
struct CompiledExpr {
  query::ExprKind kind = query::ExprKind::Constant;
  int slot = -1;       // Variable
  TermId constId = 0;  // Constant (0 when absent from store and query)
  Term constTerm;      // Constant
  std::optional<expr::Builtin> builtin;
  const expr::ExtensionFunction* function = nullptr;  // Function: null when unknown
  std::string name;                                   // Builtin / Function name
  std::vector<CompiledExpr> args;
  std::shared_ptr<Operator> exists;
};

/// The value of an expression: an id (store, inline or local), or an error.
std::optional<TermId> evalId(const CompiledExpr& e, const TermId* row, ExecContext& ctx);
/// The effective boolean value (FILTER semantics: error is not true).
expr::Tri evalBool(const CompiledExpr& e, const TermId* row, ExecContext& ctx);
/// Single-line form for EXPLAIN.
std::string describe(const CompiledExpr& e);

}  // namespace rkg::query::eval
