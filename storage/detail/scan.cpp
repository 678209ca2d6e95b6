// SPDX-License-Identifier: MIT
// The index and SQL of each scan shape.
#include "storage/detail/scan.h"

namespace rkg::storage::detail {

namespace {
// The primary key is SPOG; the other orders are covering indexes named after their order.
constexpr const char* kFrom[4] = {"quads", "quads INDEXED BY q_posg", "quads INDEXED BY q_ospg",
                                  "quads INDEXED BY q_gspo"};
}  // namespace

IndexOrder indexFor(unsigned m) {
  bool S = m & kS, P = m & kP, O = m & kO, G = m & kG, R = m & kRange;
  if (S && P && O) return IndexOrder::SPOG;
  if (G) {
    if (S) return IndexOrder::GSPO;
    if (P && (O || R)) return IndexOrder::POSG;
    if (O) return IndexOrder::OSPG;
    return IndexOrder::GSPO;
  }
  if (S) return (O && !P) ? IndexOrder::OSPG : IndexOrder::SPOG;
  if (P) return IndexOrder::POSG;
  if (O || R) return IndexOrder::OSPG;
  return IndexOrder::SPOG;
}

std::string scanSql(unsigned m, IndexOrder order, bool count) {
  std::string where;
  auto add = [&](const char* c) {
    where += where.empty() ? " WHERE " : " AND ";
    where += c;
  };
  if (m & kS) add("s=?1");
  if (m & kP) add("p=?2");
  if (m & kO) add("o=?3");
  if (m & kG) add("g=?4");
  if (m & kNamed) add("g<>0");
  if (m & kRange) add("o BETWEEN ?5 AND ?6");
  std::string from = kFrom[static_cast<int>(order)];
  // ORDER BY pins the primary key for SPOG scans; the indexed orders are pinned by INDEXED BY.
  if (order == IndexOrder::SPOG) where += " ORDER BY s, p, o, g";
  if (count) return "SELECT count(*) FROM (SELECT 1 FROM " + from + where + " LIMIT ?7)";
  return "SELECT s, p, o, g FROM " + from + where;
}

void bindPattern(Stmt& st, const QuadPattern& q) {
  if (q.s) st.bind(1, toSql(*q.s));
  if (q.p) st.bind(2, toSql(*q.p));
  if (q.o) st.bind(3, toSql(*q.o));
  if (q.g) st.bind(4, toSql(*q.g));
  if (q.objectRange && !q.o) {
    st.bind(5, toSql(q.objectRange->first));
    st.bind(6, toSql(q.objectRange->second));
  }
}

}  // namespace rkg::storage::detail
