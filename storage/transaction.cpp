// SPDX-License-Identifier: MIT
// The transaction API: cursors, the snapshot's reads, read and write transactions.
#include <sqlite3.h>

#include <algorithm>
#include <tuple>
#include <unordered_map>

#include "storage/commit_observer.h"
#include "storage/detail/connection.h"
#include "storage/detail/connection_pool.h"
#include "storage/detail/hot_cache.h"
#include "storage/detail/scan.h"
#include "storage/quad_store.h"

namespace rkg::storage {

using detail::Connection;

// ---------------------------------------------------------------- cursor

QuadCursor::QuadCursor(QuadCursor&& o) noexcept { *this = std::move(o); }

QuadCursor& QuadCursor::operator=(QuadCursor&& o) noexcept {
  if (this != &o) {
    release();
    slot_ = o.slot_;
    order_ = o.order_;
    done_ = o.done_;
    hot_ = o.hot_;
    mask_ = o.mask_;
    graphFilter_ = o.graphFilter_;
    namedOnly_ = o.namedOnly_;
    row_ = o.row_;
    end_ = o.end_;
    p_ = o.p_;
    g_ = o.g_;
    run_ = o.run_;
    seekPos_ = o.seekPos_;
    seekKey_ = o.seekKey_;
    conn_ = o.conn_;
    demandKey_ = o.demandKey_;
    read_ = o.read_;
    o.slot_ = nullptr;
    o.conn_ = nullptr;
    o.row_ = o.end_ = nullptr;
    o.hot_ = 0;
    o.run_ = nullptr;
    o.seekPos_ = nullptr;
  }
  return *this;
}

QuadCursor::~QuadCursor() { release(); }

void QuadCursor::release() {
  if (slot_) {
    slot_->stmt.reset();
    sqlite3_clear_bindings(slot_->stmt.get());
    slot_->busy = false;
    slot_ = nullptr;
  }
  if (conn_) {
    conn_->addDemand(demandKey_, detail::kProbeUnits + read_);
    conn_ = nullptr;
  }
}

bool QuadCursor::nextSql(Quad& q) {
  if (done_ || !slot_) return false;
  if (!slot_->stmt.step()) {
    done_ = true;
    return false;
  }
  ++read_;
  sqlite3_stmt* st = slot_->stmt.get();
  q.s = fromSql(sqlite3_column_int64(st, 0));
  q.p = fromSql(sqlite3_column_int64(st, 1));
  q.o = fromSql(sqlite3_column_int64(st, 2));
  q.g = fromSql(sqlite3_column_int64(st, 3));
  return true;
}

// ---------------------------------------------------------------- snapshot

std::optional<TermId> Snapshot::lookup(const TermView& t) const { return conn_->lookup(t); }

Term Snapshot::decode(TermId id) const { return conn_->decode(id); }

QuadCursor Snapshot::scan(const QuadPattern& pattern) const {
  QuadCursor c;
  open(c, pattern);
  return c;
}

void Snapshot::rescan(QuadCursor& c, const QuadPattern& pattern) const { open(c, pattern); }

void Snapshot::open(QuadCursor& c, const QuadPattern& pattern) const {
  unsigned mask = detail::maskOf(pattern);
  if (c.hot_ && c.mask_ == mask && c.p_ == *pattern.p &&
      detail::runServes(*c.run_, pattern, mask)) {
    // A probe of the same shape: same array (arrays stay for the snapshot), same order; the
    // search goes on from the last one when the key did not go down.
    const detail::HotRun& run = *c.run_;
    auto key = detail::hotKey(run, pattern, mask);
    const bool on = key && c.seekPos_ && *key >= c.seekKey_;
    std::tie(c.row_, c.end_) = detail::hotBounds(run, pattern, mask, on ? c.seekPos_ : nullptr);
    c.done_ = false;
    c.seekPos_ = key ? c.row_ : nullptr;
    c.seekKey_ = key.value_or(0);
    c.g_ = pattern.g.value_or(0);
    return;
  }
  IndexOrder order = detail::indexFor(mask);
  if (int ho = detail::hotOrderFor(mask); ho && conn_->version) {
    const detail::HotRun* run = conn_->hotRun(*pattern.p, ho == 2);
    if (run && detail::runServes(*run, pattern, mask)) {
      auto key = detail::hotKey(*run, pattern, mask);
      const detail::HotRow* from =
          c.hot_ && c.run_ == run && key && c.seekPos_ && *key >= c.seekKey_ ? c.seekPos_ : nullptr;
      if (!c.hot_) c = QuadCursor();
      std::tie(c.row_, c.end_) = detail::hotBounds(*run, pattern, mask, from);
      c.order_ = order;
      c.done_ = false;
      c.hot_ = static_cast<std::uint8_t>(ho);
      c.mask_ = static_cast<std::uint8_t>(mask);
      c.run_ = run;
      c.seekPos_ = key ? c.row_ : nullptr;
      c.seekKey_ = key.value_or(0);
      c.p_ = *pattern.p;
      c.graphFilter_ = pattern.g.has_value();
      c.g_ = pattern.g.value_or(0);
      c.namedOnly_ = (mask & detail::kNamed) != 0;
      return;
    }
  }
  c = QuadCursor();
  c.order_ = order;
  c.done_ = false;
  if (int ho = detail::hotOrderFor(mask); ho && conn_->version) {
    c.conn_ = conn_;
    c.demandKey_ = detail::HotCache::key(*pattern.p, ho == 2);
  }
  auto& slot = conn_->scanStatement(mask, order, false);
  slot.busy = true;
  detail::bindPattern(slot.stmt, pattern);
  c.slot_ = &slot;
}

bool Snapshot::inMemory(const QuadPattern& pattern) const {
  unsigned mask = detail::maskOf(pattern);
  int ho = detail::hotOrderFor(mask);
  return ho && conn_->version &&
         conn_->hasHot(*pattern.p, ho == 2,
                       detail::graphOnly(mask) ? pattern.g : std::optional<TermId>());
}

std::uint64_t Snapshot::count(const QuadPattern& pattern, std::uint64_t cap) const {
  unsigned mask = detail::maskOf(pattern);
  if (int ho = detail::hotOrderFor(mask); ho && conn_->version) {
    const detail::HotRun* run = conn_->hotRun(*pattern.p, ho == 2);
    if (run && detail::runServes(*run, pattern, mask)) {
      auto [b, e] = detail::hotBounds(*run, pattern, mask);
      if (!pattern.g && !(mask & detail::kNamed))
        return std::min<std::uint64_t>(cap, static_cast<std::uint64_t>(e - b));
      std::uint64_t n = 0;
      for (; b != e && n < cap; ++b) n += pattern.g ? b->g == *pattern.g : b->g != kDefaultGraph;
      return n;
    }
  }
  auto& slot = conn_->scanStatement(mask, detail::indexFor(mask), true);
  detail::bindPattern(slot.stmt, pattern);
  slot.stmt.bind(
      7, cap > static_cast<std::uint64_t>(INT64_MAX) ? INT64_MAX : static_cast<std::int64_t>(cap));
  std::uint64_t n = slot.stmt.step() ? static_cast<std::uint64_t>(slot.stmt.int64(0)) : 0;
  slot.stmt.reset();
  return n;
}

std::optional<std::uint64_t> Snapshot::dataVersion() const { return conn_->version; }

std::vector<TermId> Snapshot::namedGraphs() const {
  std::vector<TermId> out;
  while (conn_->namedGraphs.step()) out.push_back(fromSql(conn_->namedGraphs.int64(0)));
  conn_->namedGraphs.reset();
  return out;
}

bool Snapshot::graphExists(TermId g) const {
  if (g == kDefaultGraph) return true;
  conn_->graphExists.bind(1, toSql(g));
  bool found = conn_->graphExists.step();
  conn_->graphExists.reset();
  return found;
}

StoreStats Snapshot::stats() const {
  StoreStats s;
  auto one = [&](const char* sql) {
    detail::Stmt st(conn_->db.get(), sql);
    return st.step() ? static_cast<std::uint64_t>(st.int64(0)) : 0;
  };
  s.quads = one("SELECT count(*) FROM quads");
  s.terms = one("SELECT count(*) FROM terms");
  s.namedGraphs = one("SELECT count(*) FROM graphs");
  {
    detail::Stmt size(conn_->db.get(),
                      "SELECT page_count * page_size, page_size FROM pragma_page_count(), "
                      "pragma_page_size()");
    if (size.step()) {
      s.fileBytes = static_cast<std::uint64_t>(size.int64(0));
      s.pageSize = static_cast<std::uint64_t>(size.int64(1));
    }
  }
  detail::Stmt st(conn_->db.get(),
                  "SELECT p, quads, subjects, objects FROM pstats ORDER BY quads DESC");
  while (st.step())
    s.predicates.push_back({fromSql(st.int64(0)), static_cast<std::uint64_t>(st.int64(1)),
                            static_cast<std::uint64_t>(st.int64(2)),
                            static_cast<std::uint64_t>(st.int64(3))});
  return s;
}

SqlStatement& Snapshot::statement(std::string_view sql) const { return conn_->userStatement(sql); }

std::string Snapshot::integrityCheck() const {
  detail::Stmt st(conn_->db.get(), "PRAGMA integrity_check");
  std::string out;
  while (st.step()) {
    if (!out.empty()) out += '\n';
    out += st.text(0);
  }
  return out;
}

// ---------------------------------------------------------------- transactions

ReadTxn::ReadTxn(std::shared_ptr<detail::ConnectionPool> pool, Connection* c)
    : Snapshot(c), pool_(std::move(pool)) {
  try {
    conn_->begin.run();
    // A WAL read transaction starts at the first read: take the snapshot (and its data
    // version) now.
    conn_->beginRead();
  } catch (...) {
    pool_->releaseReader(conn_);
    throw;
  }
}

ReadTxn::ReadTxn(ReadTxn&& o) noexcept : Snapshot(o.conn_), pool_(std::move(o.pool_)) {
  o.conn_ = nullptr;
}

ReadTxn::~ReadTxn() {
  if (!conn_) return;
  if (conn_->hasUserStatements()) conn_->resetUserStatements();
  try {
    conn_->endRead();
  } catch (...) {
  }
  try {
    conn_->rollback.run();
  } catch (...) {
  }
  pool_->releaseReader(conn_);
}

WriteTxn::WriteTxn(std::shared_ptr<detail::ConnectionPool> pool)
    : Snapshot(nullptr), pool_(std::move(pool)) {
  conn_ = pool_->acquireWriter();
  try {
    conn_->beginImmediate.run();
    open_ = true;
    conn_->changesAtBegin = sqlite3_total_changes64(conn_->db.get());
    // Another process may have written since: trust the graph cache within one transaction.
    conn_->knownGraphs.clear();
    conn_->maxTermId.step();
    conn_->nextSeq = (conn_->maxTermId.int64(0) >> 3) + 1;
    conn_->maxTermId.reset();
    conn_->recorder.clear();
    conn_->delta = pool_->observers.empty() ? nullptr : &conn_->recorder;
    conn_->changedPredicates.clear();
    conn_->changedAll = false;
  } catch (...) {
    if (open_) conn_->rollback.run();
    pool_->releaseWriter();
    throw;
  }
}

WriteTxn::WriteTxn(WriteTxn&& o) noexcept
    : Snapshot(o.conn_), pool_(std::move(o.pool_)), open_(o.open_) {
  o.conn_ = nullptr;
  o.open_ = false;
}

WriteTxn::~WriteTxn() {
  if (!conn_) return;
  if (open_) {
    try {
      rollback();
    } catch (...) {
    }
  }
  pool_->releaseWriter();
}

TermId WriteTxn::intern(const TermView& t) {
  if (auto id = conn_->lookup(t)) return *id;
  IdTag tag = dictionaryTag(t);
  TermId dt = 0;
  if (tag == IdTag::TypedLiteral) dt = intern(TermView{TermKind::Iri, t.datatype, {}, {}});
  TermId id = (static_cast<TermId>(conn_->nextSeq++) << 3) | static_cast<TermId>(tag);
  conn_->insertTermRow(id, detail::termHash(detail::termKey(t, tag)), t.value, dt, t.lang);
  return id;
}

bool WriteTxn::insert(const Quad& q) {
  detail::Connection::bindQuad(conn_->insertQuad, q);
  conn_->insertQuad.run();
  if (sqlite3_changes(conn_->db.get()) == 0) return false;
  if (q.g != kDefaultGraph && !conn_->knownGraphs.count(q.g)) {
    conn_->insertGraph.bind(1, toSql(q.g));
    conn_->insertGraph.run();
    conn_->knownGraphs.insert(q.g);
  }
  conn_->noteChanged(q.p);
  if (conn_->delta) noteInserted(q);
  return true;
}

void WriteTxn::noteInserted(const Quad& q) {
  conn_->delta->inserted(q);
  if (conn_->delta->size() >= detail::DeltaRecorder::kPartQuads) notifyObservers(false);
}

bool WriteTxn::erase(const Quad& q) {
  detail::Connection::bindQuad(conn_->deleteQuad, q);
  conn_->deleteQuad.run();
  if (sqlite3_changes(conn_->db.get()) == 0) return false;
  conn_->noteChanged(q.p);
  if (conn_->delta) {
    conn_->delta->erased(q);
    if (conn_->delta->size() >= detail::DeltaRecorder::kPartQuads) notifyObservers(false);
  }
  return true;
}

bool WriteTxn::createGraph(TermId g) {
  if (g == kDefaultGraph) return false;
  conn_->insertGraph.bind(1, toSql(g));
  conn_->insertGraph.run();
  return sqlite3_changes(conn_->db.get()) > 0;
}

std::uint64_t WriteTxn::clearGraph(TermId g, bool drop) {
  detail::Stmt st(conn_->db.get(), "DELETE FROM quads WHERE g=?1");
  st.bind(1, toSql(g));
  st.run();
  std::uint64_t removed = static_cast<std::uint64_t>(sqlite3_changes(conn_->db.get()));
  if (removed > 0) conn_->changedAll = true;
  bool forgotten = false;
  if (drop && g != kDefaultGraph) {
    conn_->deleteGraph.bind(1, toSql(g));
    conn_->deleteGraph.run();
    forgotten = sqlite3_changes(conn_->db.get()) > 0;
    conn_->knownGraphs.erase(g);
  }
  if (conn_->delta && (removed > 0 || forgotten)) conn_->delta->cleared(g, forgotten);
  return removed;
}

void WriteTxn::analyze() {
  sqlite3* h = conn_->db.get();
  detail::Stmt(h, "DELETE FROM pstats").run();
  detail::Stmt ins(h, "INSERT INTO pstats(p, quads, subjects, objects) VALUES(?1, ?2, ?3, ?4)");
  struct Acc {
    std::int64_t quads = 0, objects = 0, subjects = 0;
  };
  std::unordered_map<std::int64_t, Acc> acc;
  {
    detail::Stmt st(h, "SELECT p, o FROM quads INDEXED BY q_posg");
    std::int64_t lastP = 0, lastO = 0;
    bool first = true;
    while (st.step()) {
      std::int64_t p = st.int64(0), o = st.int64(1);
      Acc& a = acc[p];
      ++a.quads;
      if (first || p != lastP || o != lastO) ++a.objects;
      lastP = p, lastO = o, first = false;
    }
  }
  {
    detail::Stmt st(h, "SELECT s, p FROM quads ORDER BY s, p, o, g");
    std::int64_t lastS = 0, lastP = 0;
    bool first = true;
    while (st.step()) {
      std::int64_t sv = st.int64(0), p = st.int64(1);
      if (first || sv != lastS || p != lastP) ++acc[p].subjects;
      lastS = sv, lastP = p, first = false;
    }
  }
  for (auto& [p, a] : acc) {
    ins.bind(1, p);
    ins.bind(2, a.quads);
    ins.bind(3, a.subjects);
    ins.bind(4, a.objects);
    ins.run();
  }
}

void WriteTxn::notifyObservers(bool last) {
  detail::DeltaRecorder& rec = *conn_->delta;
  if (rec.empty() && !(last && rec.reported)) return;
  const Delta delta = rec.take(last);
  rec.reported = !last;
  CommitContext ctx(*this);
  for (const auto& observer : pool_->observers) observer->onCommit(ctx, delta);
}

void WriteTxn::commit() {
  if (!open_) throw StorageError("commit without an open write transaction");
  if (conn_->delta) {
    try {
      notifyObservers(true);
    } catch (...) {
      rollback();
      throw;
    }
  }
  if (conn_->hasUserStatements()) conn_->resetUserStatements();
  // Inside the transaction, so that a snapshot's version names exactly the data it sees.
  if (sqlite3_total_changes64(conn_->db.get()) != conn_->changesAtBegin) {
    const std::uint64_t version =
        conn_->bumpVersion.step() ? static_cast<std::uint64_t>(conn_->bumpVersion.int64(0)) : 0;
    conn_->bumpVersion.reset();
    // Before COMMIT: no snapshot of the new version may find the cache unaware of it.
    if (conn_->hotCache && version)
      conn_->hotCache->noteCommit(version, conn_->changedPredicates, conn_->changedAll);
    try {
      conn_->commit.run();
    } catch (...) {
      if (conn_->hotCache) conn_->hotCache->noteFailure();
      throw;
    }
  } else {
    conn_->commit.run();
  }
  open_ = false;
  conn_->delta = nullptr;
}

void WriteTxn::rollback() {
  if (!open_) return;
  open_ = false;
  conn_->delta = nullptr;
  conn_->recorder.clear();
  conn_->clearCaches();  // ids handed out in this transaction may be reused later
  if (conn_->hasUserStatements()) conn_->resetUserStatements();
  conn_->rollback.run();
}

}  // namespace rkg::storage
