// SPDX-License-Identifier: MIT
// The shape of a scan: which positions a pattern binds, the index that answers it, its SQL.
#pragma once

#include <string>

#include "storage/detail/sqlite.h"
#include "storage/quad_store.h"

namespace rkg::storage::detail {

/// Bits of a pattern's shape: the positions bound, GRAPH ?g (named graphs only), an object range.
constexpr unsigned kS = 1, kP = 2, kO = 4, kG = 8, kNamed = 16, kRange = 32;

inline unsigned maskOf(const QuadPattern& q) {
  return (q.s ? kS : 0) | (q.p ? kP : 0) | (q.o ? kO : 0) | (q.g ? kG : 0) |
         (!q.g && q.namedGraphsOnly ? kNamed : 0) | (q.objectRange && !q.o ? kRange : 0);
}

/// The index whose order has the bound positions first.
IndexOrder indexFor(unsigned mask);

/// The scan (or, with `count`, the capped count: LIMIT ?7) of a shape on its index, with the
/// pattern's values as parameters ?1..?6 (bindPattern).
std::string scanSql(unsigned mask, IndexOrder order, bool count);

/// Binds the pattern's values to the parameters of its scanSql statement.
void bindPattern(Stmt& st, const QuadPattern& q);

}  // namespace rkg::storage::detail
