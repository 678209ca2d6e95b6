// SPDX-License-Identifier: MIT
// The optimizer passes (one file each) and a helper to rewrite an operator's children.
#pragma once

#include "query/opt/optimizer.h"

namespace rkg::query::opt::detail {

algebra::Op mergeBgps(algebra::Op op);
algebra::Op foldConstants(algebra::Op op);
algebra::Op pushFilters(algebra::Op op);
algebra::Op orderJoins(algebra::Op op, const Estimator& est);
algebra::Op pushLimits(algebra::Op op);

/// Applies `f` to every direct child operator of `op` (EXISTS patterns excluded).
template <class F>
void forEachChild(algebra::Op& op, F&& f) {
  std::visit(
      [&](auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (requires { n.left; }) {
          f(*n.left);
          f(*n.right);
        } else if constexpr (requires { n.input; }) {
          f(*n.input);
        }
        (void)sizeof(T);
      },
      op.v);
}

}  // namespace rkg::query::opt::detail
