// SPDX-License-Identifier: MIT
// `rkg outbox`: the replication outbox of a store, read-only.
#include "server/upstream/outbox_cli.h"

#include <chrono>
#include <cstdio>

#include "storage/outbox.h"

namespace rkg::server::upstream {

int printOutbox(const std::string& db, std::size_t rows) {
  storage::StoreOptions so;
  so.readOnly = true;
  storage::QuadStore store(db, so);
  storage::ReadTxn txn = store.read();
  const storage::OutboxCounts c = storage::Outbox::count(txn);
  if (!c.exists) {
    std::printf("no outbox in %s (rkgd never ran with --upstream on it)\n", db.c_str());
    return 1;
  }
  const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  std::printf(
      "rows          %llu\nquads         %llu\ngraph clears  %llu\nresyncs       %llu\n"
      "bytes (est.)  %llu\nfirst seq     %lld\nlast seq      %lld\n",
      static_cast<unsigned long long>(c.rows), static_cast<unsigned long long>(c.quads),
      static_cast<unsigned long long>(c.graphOps), static_cast<unsigned long long>(c.resyncs),
      static_cast<unsigned long long>(c.bytes()), static_cast<long long>(c.firstSeq),
      static_cast<long long>(c.lastSeq));
  if (c.rows > 0)
    std::printf("oldest        %.3f s ago\n", static_cast<double>(now - c.oldestMicros) / 1e6);
  if (rows == 0 || c.rows == 0) return 0;
  std::printf("\n");
  static const char* const kOps[] = {"?", "insert", "delete", "clear", "resync"};
  auto name = [&txn](storage::TermId id, bool graph) {
    if (graph && id == storage::kDefaultGraph) return std::string("(default)");
    return storage::toNTriples(txn.decode(id));
  };
  for (const storage::OutboxRow& r : storage::Outbox::fetch(txn, 0, rows)) {
    const int op = static_cast<int>(r.op);
    std::printf("%lld %s ", static_cast<long long>(r.seq), kOps[op >= 1 && op <= 4 ? op : 0]);
    if (r.op == storage::OutboxOp::Insert || r.op == storage::OutboxOp::Delete)
      std::printf("%s %s %s ", name(r.quad.s, false).c_str(), name(r.quad.p, false).c_str(),
                  name(r.quad.o, false).c_str());
    std::printf("%s\n", name(r.quad.g, true).c_str());
  }
  return 0;
}

}  // namespace rkg::server::upstream
