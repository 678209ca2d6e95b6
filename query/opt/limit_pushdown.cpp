// SPDX-License-Identifier: MIT
// Pass: LIMIT/OFFSET copied into the branches of a UNION (each needs at most offset+limit
// rows). ORDER BY + LIMIT becomes a top-k sort in the planner.
#include "query/opt/detail/passes.h"

namespace rkg::query::opt::detail {

algebra::Op pushLimits(algebra::Op op) {
  forEachChild(op, [](algebra::Op& c) { c = pushLimits(std::move(c)); });
  if (!op.is<algebra::Slice>()) return op;
  auto& s = op.as<algebra::Slice>();
  if (!s.limit) return op;
  std::uint64_t need = s.offset.value_or(0) + *s.limit;
  algebra::Op* inner = s.input.get();
  if (inner->is<algebra::Project>()) inner = inner->as<algebra::Project>().input.get();
  if (inner->is<algebra::Union>()) {
    auto& u = inner->as<algebra::Union>();
    for (auto* side : {&u.left, &u.right}) {
      if ((*side)->is<algebra::Slice>()) continue;
      algebra::Op child = std::move(**side);
      **side = algebra::Op{algebra::Slice{std::move(child), std::nullopt, need}};
    }
  }
  return op;
}

}  // namespace rkg::query::opt::detail
