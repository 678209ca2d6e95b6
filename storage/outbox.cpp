// SPDX-License-Identifier: MIT
// The replication outbox: rows written by a commit observer, read and removed by the shipper.
#include "storage/outbox.h"

#include <chrono>
#include <unordered_set>

namespace rkg::storage {
namespace {

std::int64_t nowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t sql(TermId id) { return static_cast<std::int64_t>(id); }

constexpr const char* kInsertRow =
    "INSERT INTO rkg_outbox(at, op, s, p, o, g) VALUES(?1, ?2, ?3, ?4, ?5, ?6)";

}  // namespace

void Outbox::onAttach(CommitContext& txn) {
  // AUTOINCREMENT: a sequence number is never handed out twice, even once the table is empty
  // (the shipper remembers the last one it sent). The partial index finds a graph's pending
  // Resync row.
  txn.exec(
      "CREATE TABLE IF NOT EXISTS rkg_outbox(seq INTEGER PRIMARY KEY AUTOINCREMENT, "
      "at INTEGER NOT NULL, op INTEGER NOT NULL, s INTEGER NOT NULL, p INTEGER NOT NULL, "
      "o INTEGER NOT NULL, g INTEGER NOT NULL);"
      "CREATE INDEX IF NOT EXISTS rkg_outbox_resync ON rkg_outbox(g, seq) WHERE op = 4;");
  recount(count(txn.snapshot()));
}

void Outbox::resync(CommitContext& txn, TermId g, std::int64_t at) {
  // A Resync row for g that the shipper has not started yet covers this change too.
  SqlStatement& pending =
      txn.statement("SELECT 1 FROM rkg_outbox WHERE op = 4 AND g = ?1 AND seq > ?2 LIMIT 1");
  pending.bind(1, sql(g)).bind(2, position_.load());
  const bool found = pending.step();
  pending.reset();
  if (found) return;
  SqlStatement& ins = txn.statement(kInsertRow);
  ins.bind(1, at).bind(2, static_cast<std::int64_t>(OutboxOp::Resync));
  ins.bind(3, 0).bind(4, 0).bind(5, 0).bind(6, sql(g));
  ins.run();
  rows_.fetch_add(1);
  written_.fetch_add(1);
  resyncsWritten_.fetch_add(1);
}

void Outbox::onCommit(CommitContext& txn, const Delta& delta) {
  const std::int64_t at = nowMicros();
  const std::uint64_t n = delta.added.size() + delta.removed.size() + delta.clearedGraphs.size();
  if (n == 0) return;
  const std::uint64_t cap = options_.maxBytes / OutboxCounts::kRowBytes;
  const std::uint64_t rows = rows_.load();
  // Hysteresis: full at the cap, not full again until under half of it.
  bool full = overflowed_.load() ? rows > cap / 2 : rows + n > cap;
  overflowed_.store(full);
  if (full) {
    std::unordered_set<TermId> graphs;
    for (TermId g : delta.clearedGraphs) graphs.insert(g);
    for (const Quad& q : delta.removed) graphs.insert(q.g);
    for (const Quad& q : delta.added) graphs.insert(q.g);
    for (TermId g : graphs) resync(txn, g, at);
    commits_.fetch_add(1);
    return;
  }
  SqlStatement& ins = txn.statement(kInsertRow);
  auto row = [&](OutboxOp op, const Quad& q) {
    ins.bind(1, at).bind(2, static_cast<std::int64_t>(op));
    ins.bind(3, sql(q.s)).bind(4, sql(q.p)).bind(5, sql(q.o)).bind(6, sql(q.g));
    ins.run();
  };
  // The delta's own order: cleared graphs, then removed quads, then added ones.
  for (TermId g : delta.clearedGraphs) row(OutboxOp::Clear, Quad{0, 0, 0, g});
  for (const Quad& q : delta.removed) row(OutboxOp::Delete, q);
  for (const Quad& q : delta.added) row(OutboxOp::Insert, q);
  rows_.fetch_add(n);
  quads_.fetch_add(delta.added.size() + delta.removed.size());
  written_.fetch_add(n);
  commits_.fetch_add(1);
}

std::vector<OutboxRow> Outbox::fetch(const Snapshot& txn, std::int64_t afterSeq,
                                     std::size_t limit) {
  SqlStatement& st = txn.statement(
      "SELECT seq, at, op, s, p, o, g FROM rkg_outbox WHERE seq > ?1 ORDER BY seq LIMIT ?2");
  st.bind(1, afterSeq).bind(2, static_cast<std::int64_t>(limit));
  std::vector<OutboxRow> out;
  while (st.step()) {
    OutboxRow r;
    r.seq = st.int64(0);
    r.atMicros = st.int64(1);
    r.op = static_cast<OutboxOp>(st.int64(2));
    r.quad = Quad{static_cast<TermId>(st.int64(3)), static_cast<TermId>(st.int64(4)),
                  static_cast<TermId>(st.int64(5)), static_cast<TermId>(st.int64(6))};
    out.push_back(r);
  }
  st.reset();
  return out;
}

OutboxCounts Outbox::count(const Snapshot& txn) {
  OutboxCounts c;
  SqlStatement& exists =
      txn.statement("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'rkg_outbox'");
  c.exists = exists.step();
  exists.reset();
  if (!c.exists) return c;
  SqlStatement& st = txn.statement(
      "SELECT count(*), coalesce(sum(op <= 2), 0), coalesce(sum(op = 3), 0), "
      "coalesce(sum(op = 4), 0), coalesce(min(seq), 0), coalesce(max(seq), 0) FROM rkg_outbox");
  if (st.step()) {
    c.rows = static_cast<std::uint64_t>(st.int64(0));
    c.quads = static_cast<std::uint64_t>(st.int64(1));
    c.graphOps = static_cast<std::uint64_t>(st.int64(2));
    c.resyncs = static_cast<std::uint64_t>(st.int64(3));
    c.firstSeq = st.int64(4);
    c.lastSeq = st.int64(5);
  }
  st.reset();
  if (c.rows > 0) {
    SqlStatement& first = txn.statement("SELECT at FROM rkg_outbox WHERE seq = ?1");
    first.bind(1, c.firstSeq);
    if (first.step()) c.oldestMicros = first.int64(0);
    first.reset();
  }
  return c;
}

std::uint64_t Outbox::acknowledge(WriteTxn& txn, std::int64_t seq) {
  SqlStatement& st = txn.statement("DELETE FROM rkg_outbox WHERE seq <= ?1");
  st.bind(1, seq);
  st.run();
  SqlStatement& changes = txn.statement("SELECT changes()");
  std::uint64_t removed = changes.step() ? static_cast<std::uint64_t>(changes.int64(0)) : 0;
  changes.reset();
  return removed;
}

void Outbox::acknowledged(std::uint64_t rows, std::uint64_t quads) {
  auto sub = [](std::atomic<std::uint64_t>& a, std::uint64_t v) {
    std::uint64_t cur = a.load();
    while (!a.compare_exchange_weak(cur, cur > v ? cur - v : 0)) {
    }
  };
  sub(rows_, rows);
  sub(quads_, quads);
}

void Outbox::recount(const OutboxCounts& exact) {
  rows_.store(exact.rows);
  quads_.store(exact.quads);
}

OutboxCounts Outbox::approx() const {
  OutboxCounts c;
  c.exists = true;
  c.rows = rows_.load();
  c.quads = quads_.load();
  return c;
}

}  // namespace rkg::storage
