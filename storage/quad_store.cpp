// SPDX-License-Identifier: MIT
// QuadStore: schema, connection pool, dictionary, scans and the write transaction.
#include "storage/quad_store.h"

#include <xxhash.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <tuple>

#include "storage/detail/connection.h"
#include "storage/detail/wal_vfs.h"

namespace rkg::storage {

namespace detail {

namespace {

// The primary key is SPOG; the other orders are covering indexes named after their order.
constexpr const char* kFrom[4] = {"quads", "quads INDEXED BY q_posg", "quads INDEXED BY q_ospg",
                                  "quads INDEXED BY q_gspo"};

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS terms(id INTEGER PRIMARY KEY, hash INTEGER NOT NULL,
  lex TEXT NOT NULL, dt INTEGER NOT NULL DEFAULT 0, lang TEXT NOT NULL DEFAULT '');
CREATE INDEX IF NOT EXISTS terms_hash ON terms(hash);
CREATE TABLE IF NOT EXISTS graphs(g INTEGER PRIMARY KEY);
CREATE TABLE IF NOT EXISTS quads(s INTEGER NOT NULL, p INTEGER NOT NULL, o INTEGER NOT NULL,
  g INTEGER NOT NULL, PRIMARY KEY(s, p, o, g)) WITHOUT ROWID;
CREATE INDEX IF NOT EXISTS q_posg ON quads(p, o, s, g);
CREATE INDEX IF NOT EXISTS q_ospg ON quads(o, s, p, g);
CREATE INDEX IF NOT EXISTS q_gspo ON quads(g, s, p, o);
CREATE TABLE IF NOT EXISTS pstats(p INTEGER PRIMARY KEY, quads INTEGER, subjects INTEGER,
  objects INTEGER);
INSERT OR IGNORE INTO meta VALUES('schema_version', 1);
INSERT OR IGNORE INTO meta VALUES('data_version', 0);
)sql";

constexpr unsigned kS = 1, kP = 2, kO = 4, kG = 8, kNamed = 16, kRange = 32;

unsigned maskOf(const QuadPattern& q) {
  return (q.s ? kS : 0) | (q.p ? kP : 0) | (q.o ? kO : 0) | (q.g ? kG : 0) |
         (!q.g && q.namedGraphsOnly ? kNamed : 0) | (q.objectRange && !q.o ? kRange : 0);
}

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

// Which hot array answers a pattern in the order its index gives: 1 (o, s, g) rows, 2 (s, o,
// g) rows, 0 none. One graph's quads of a predicate come from SQLite's GSPO range in (s, o)
// order: the (s, o, g) array filtered by the graph gives that order, and is used when the
// graph holds enough of the array (graphOnly, HotRun::servesGraph).
int hotOrderFor(unsigned m) {
  if (!(m & kP)) return 0;
  if (m & kS) return 2;
  if (m & (kO | kRange)) return 1;
  return (m & kG) ? 2 : 1;
}

// The pattern binds the predicate and one graph only.
bool graphOnly(unsigned m) { return m == (kP | kG); }

// Whether `run` answers the pattern (a graph-only scan needs the graph's share).
bool runServes(const HotRun& run, const QuadPattern& q, unsigned m) {
  return !graphOnly(m) || run.servesGraph(*q.g);
}

using I64 = std::int64_t;

// The first row of [b, e) that is not `below`, searched forward from b in doubling steps:
// cheap when it is near, so probes in ascending key order walk an array about once.
template <class F>
const HotRow* gallop(const HotRow* b, const HotRow* e, F below) {
  const std::size_t n = static_cast<std::size_t>(e - b);
  if (n == 0 || !below(b[0])) return b;
  std::size_t lo = 0, step = 1;
  while (step < n && below(b[step])) {
    lo = step;
    step *= 2;
  }
  return std::partition_point(b + lo + 1, b + std::min(step, n), below);
}

// The key the first search of a pattern is on (the array's first column), if any.
std::optional<I64> hotKey(const HotRun& run, const QuadPattern& q, unsigned m) {
  if (run.bySubject) return q.s ? std::optional<I64>(toSql(*q.s)) : std::nullopt;
  if (m & kO) return toSql(*q.o);
  if (m & kRange) return toSql(q.objectRange->first);
  return std::nullopt;
}

// The rows of `run` matching the bound positions of `q` (graphs are filtered by the cursor).
// `from`: a position no later than the first row of the key (rows before it are below it).
std::pair<const HotRow*, const HotRow*> hotBounds(const HotRun& run, const QuadPattern& q,
                                                  unsigned m, const HotRow* from = nullptr) {
  const HotRow* b = run.rows.data();
  const HotRow* e = b + run.rows.size();
  auto onA = [&](I64 lo, I64 hi) {
    auto below = [&](const HotRow& r) { return static_cast<I64>(r.a) < lo; };
    b = from ? gallop(from, e, below) : std::partition_point(b, e, below);
    e = gallop(b, e, [&](const HotRow& r) { return static_cast<I64>(r.a) <= hi; });
  };
  auto onB = [&](I64 lo, I64 hi) {
    b = gallop(b, e, [&](const HotRow& r) { return static_cast<I64>(r.b) < lo; });
    e = gallop(b, e, [&](const HotRow& r) { return static_cast<I64>(r.b) <= hi; });
  };
  const TermId first = q.objectRange ? q.objectRange->first : 0;
  const TermId second = q.objectRange ? q.objectRange->second : 0;
  if (run.bySubject) {
    if (!q.s) return {b, e};  // one graph's quads: the whole array, filtered by the cursor
    onA(toSql(*q.s), toSql(*q.s));
    if (m & kO)
      onB(toSql(*q.o), toSql(*q.o));
    else if (m & kRange)
      onB(toSql(first), toSql(second));
  } else if (m & kO) {
    onA(toSql(*q.o), toSql(*q.o));
  } else if (m & kRange) {
    onA(toSql(first), toSql(second));
  }
  return {b, e};
}

// Scans cost this much per index probe (a B-tree descent), in quads read.
constexpr std::uint64_t kProbeUnits = 3;
// Scan costs are reported to the shared cache in chunks of this many units (or at the end of
// the transaction), so that a cursor costs no lock.
constexpr std::uint64_t kFlushUnits = 4096;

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

}  // namespace

void appendTermKey(std::string& k, const TermView& t, IdTag tag) {
  k += static_cast<char>('0' + static_cast<int>(tag));
  k += t.value;
  if (t.kind == TermKind::Literal) {
    k += '\x01';
    if (!t.lang.empty())
      k += t.lang;
    else if (tag == IdTag::TypedLiteral)
      k += t.datatype;
  }
}

std::string termKey(const TermView& t, IdTag tag) {
  std::string k;
  k.reserve(t.value.size() + t.datatype.size() + 2);
  appendTermKey(k, t, tag);
  return k;
}

std::int64_t termHash(std::string_view key) {
  return static_cast<std::int64_t>(XXH3_64bits(key.data(), key.size()));
}

Connection::Connection(const std::string& path, const StoreOptions& options, bool writer)
    : db(path, options.readOnly, writer && !options.readOnly ? walBufferVfsName() : nullptr),
      writer_(writer) {
  db.exec("PRAGMA cache_size=-" + std::to_string(options.cacheMiB * 1024));
  // Before the first table is written (and so the log mode): a file that exists keeps its own.
  if (writer && !options.readOnly) db.exec("PRAGMA page_size=" + std::to_string(options.pageSize));
  if (writer && options.unjournaled) {
    db.exec("PRAGMA journal_mode=OFF");
    db.exec("PRAGMA synchronous=OFF");
  } else if (writer) {
    db.exec("PRAGMA journal_mode=WAL");
    db.exec(options.synchronousFull ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
    // A log that grew while readers pinned it shrinks back when it restarts.
    db.exec("PRAGMA journal_size_limit=67108864");
  }
  if (writer) {
    db.exec("PRAGMA threads=2");  // lets CREATE INDEX sort on a second core
    db.exec(kSchema);
  } else {
    db.exec("PRAGMA mmap_size=268435456");
  }
  sqlite3* h = db.get();
  begin = Stmt(h, "BEGIN");
  commit = Stmt(h, "COMMIT");
  rollback = Stmt(h, "ROLLBACK");
  // A read transaction starts at its first read: this one also tells its data version.
  touch = Stmt(h, "SELECT value FROM meta WHERE key='data_version'");
  pstatsQuads = Stmt(h, "SELECT quads FROM pstats WHERE p=?1");
  termByHash = Stmt(h, "SELECT id, lex, dt, lang FROM terms WHERE hash=?1");
  termById = Stmt(h, "SELECT lex, dt, lang FROM terms WHERE id=?1");
  graphExists = Stmt(h, "SELECT 1 FROM graphs WHERE g=?1");
  namedGraphs = Stmt(h, "SELECT g FROM graphs ORDER BY g");
  if (writer) {
    beginImmediate = Stmt(h, "BEGIN IMMEDIATE");
    bumpVersion = Stmt(h, "UPDATE meta SET value=value+1 WHERE key='data_version'");
    insertTerm = Stmt(h, "INSERT INTO terms(id, hash, lex, dt, lang) VALUES(?1, ?2, ?3, ?4, ?5)");
    maxTermId = Stmt(h, "SELECT coalesce(max(id), 0) FROM terms");
    insertGraph = Stmt(h, "INSERT OR IGNORE INTO graphs(g) VALUES(?1)");
    deleteGraph = Stmt(h, "DELETE FROM graphs WHERE g=?1");
    quadExists = Stmt(h, "SELECT 1 FROM quads WHERE s=?1 AND p=?2 AND o=?3 AND g=?4");
    insertQuad = Stmt(h, "INSERT OR IGNORE INTO quads(s, p, o, g) VALUES(?1, ?2, ?3, ?4)");
    deleteQuad = Stmt(h, "DELETE FROM quads WHERE s=?1 AND p=?2 AND o=?3 AND g=?4");
  }
}

StatementSlot& Connection::scanStatement(unsigned mask, IndexOrder order, bool count) {
  auto& slots = scans_[mask | (count ? 64u : 0u)];
  for (auto& s : slots)
    if (!s->busy) return *s;
  slots.push_back(std::make_unique<StatementSlot>());
  slots.back()->stmt = Stmt(db.get(), scanSql(mask, order, count));
  return *slots.back();
}

const Term& Connection::decode(TermId id) {
  if (auto it = decodeCache_.find(id); it != decodeCache_.end()) return it->second;
  if (decodeCache_.size() > 500000) decodeCache_.clear();
  Term t;
  if (isInlineId(id)) {
    t = inlineTerm(id);
  } else {
    termById.bind(1, toSql(id));
    if (!termById.step()) {
      termById.reset();
      throw StorageError("unknown term id " + std::to_string(id));
    }
    t.value.assign(termById.text(0));
    TermId dt = fromSql(termById.int64(1));
    t.lang.assign(termById.text(2));
    termById.reset();
    switch (idTag(id)) {
      case IdTag::Iri:
        t.kind = TermKind::Iri;
        break;
      case IdTag::Blank:
        t.kind = TermKind::Blank;
        break;
      case IdTag::StringLiteral:
        t.kind = TermKind::Literal;
        t.datatype = t.lang.empty() ? vocab::kXsdString : vocab::kRdfLangString;
        break;
      default:
        t.kind = TermKind::Literal;
        t.datatype = decode(dt).value;
        break;
    }
  }
  return decodeCache_.emplace(id, std::move(t)).first->second;
}

std::optional<TermId> Connection::lookup(const TermView& t) {
  if (auto id = inlineId(t)) return id;
  IdTag tag = dictionaryTag(t);
  std::string key = termKey(t, tag);
  if (auto it = lookupCache_.find(key); it != lookupCache_.end()) return it->second;
  termByHash.bind(1, termHash(key));
  std::optional<TermId> found;
  while (termByHash.step()) {
    TermId id = fromSql(termByHash.int64(0));
    if (idTag(id) != tag || termByHash.text(1) != t.value) continue;
    if (tag == IdTag::StringLiteral && termByHash.text(3) != t.lang) continue;
    if (tag == IdTag::TypedLiteral) {
      TermId dt = fromSql(termByHash.int64(2));
      termByHash.reset();  // decode may use another statement; re-run the hash probe after
      if (decode(dt).value != t.datatype) {
        // Rare: a hash collision between literals of different datatypes; scan all matches.
        termByHash.bind(1, termHash(key));
        while (termByHash.step()) {
          TermId id2 = fromSql(termByHash.int64(0));
          if (idTag(id2) == tag && termByHash.text(1) == t.value &&
              decode(fromSql(termByHash.int64(2))).value == t.datatype) {
            found = id2;
            break;
          }
        }
        break;
      }
      found = id;
      break;
    }
    found = id;
    break;
  }
  termByHash.reset();
  if (found) {
    if (lookupCache_.size() > 100000) lookupCache_.clear();
    lookupCache_.emplace(std::move(key), *found);
  }
  return found;
}

// ---------------------------------------------------------------- hot-range cache

void HotCache::resetTo(std::uint64_t version) {
  if (view_ && !view_->runs.empty()) ++stats_.resets;
  auto v = std::make_shared<HotView>();
  v->version = version;
  view_ = std::move(v);
  demand_.clear();
  epoch_.fetch_add(1, std::memory_order_acq_rel);
}

std::shared_ptr<const HotView> HotCache::view(std::uint64_t version) {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version < version) resetTo(version);
  return view_->version == version ? view_ : nullptr;
}

HotCache::Want HotCache::demand(std::uint64_t version, std::uint64_t key, std::uint64_t units,
                                bool claim) {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version < version) resetTo(version);
  if (view_->version != version || view_->runs.count(key)) return Want::No;
  Demand& d = demand_[key];
  d.units += units;
  if (d.claimed || d.refused) return Want::No;
  if (claim && view_->runs.count(key ^ 1)) {
    // The other order of the predicate is in memory: this one is a copy and a sort away.
    d.claimed = true;
    return Want::Build;
  }
  if (d.units < min_) return Want::No;
  if (d.size == UINT64_MAX) return Want::Size;
  // Half the build's cost spent on scans: queries repeat, so build (at worst ~1.5x the work).
  if (2 * d.units < d.size || !claim) return Want::No;
  d.claimed = true;
  return Want::Build;
}

bool HotCache::derivable(std::uint64_t version, std::uint64_t key) const {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version != version || !view_->runs.count(key ^ 1)) return false;
  auto it = demand_.find(key);
  return it == demand_.end() || !it->second.refused;
}

void HotCache::setSize(std::uint64_t version, std::uint64_t key, std::uint64_t size) {
  std::lock_guard lock(mu_);
  if (view_ && view_->version == version) demand_[key].size = size;
}

std::size_t HotCache::budget(std::uint64_t version) const {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version != version) return 0;
  return view_->bytes < cap_ ? cap_ - view_->bytes : 0;
}

std::shared_ptr<const HotView> HotCache::publish(std::uint64_t version, std::uint64_t key,
                                                 std::shared_ptr<const HotRun> run) {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version != version) return nullptr;
  Demand& d = demand_[key];
  d.claimed = false;
  if (!run || view_->bytes + run->bytes() > cap_) {
    d.refused = true;
    ++stats_.refused;
    return nullptr;
  }
  auto v = std::make_shared<HotView>(*view_);
  v->bytes += run->bytes();
  v->runs[key] = std::move(run);
  view_ = v;
  ++stats_.builds;
  epoch_.fetch_add(1, std::memory_order_acq_rel);
  return v;
}

HotCacheStats HotCache::stats() const {
  std::lock_guard lock(mu_);
  HotCacheStats s = stats_;
  if (view_) {
    s.version = view_->version;
    s.runs = view_->runs.size();
    s.bytes = view_->bytes;
  }
  return s;
}

void Connection::beginRead() {
  version.reset();
  if (touch.step()) version = static_cast<std::uint64_t>(touch.int64(0));
  touch.reset();
  demand_.clear();
  hot_.reset();
  if (hotCache && version) {
    hotEpoch_ = hotCache->epoch();
    hot_ = hotCache->view(*version);
  }
}

void Connection::endRead() {
  if (hotCache && version) {
    for (auto& [key, d] : demand_) {
      if (d.pending == 0) continue;
      // Reported only: the next transaction that scans the array builds it.
      if (hotCache->demand(*version, key, d.pending, false) == HotCache::Want::Size)
        hotCache->setSize(*version, key, predicateSize(key));
      d.pending = 0;
    }
  }
  demand_.clear();
  hot_.reset();
  version.reset();
}

std::uint64_t Connection::predicateSize(std::uint64_t key) {
  // From the statistics of the last analyze() (0 when the predicate is not in them: the
  // minimum demand alone decides).
  pstatsQuads.bind(1, toSql(key >> 1));
  std::uint64_t n = pstatsQuads.step() ? static_cast<std::uint64_t>(pstatsQuads.int64(0)) : 0;
  pstatsQuads.reset();
  return n;
}

void Connection::refreshHot() {
  hotEpoch_ = hotCache->epoch();
  // Views of one version only grow, so arrays seen once stay (cursors point into them); a
  // cache that moved on to newer data keeps the arrays this snapshot has.
  if (auto v = hotCache->view(*version)) hot_ = std::move(v);
}

bool Connection::hasHot(TermId p, bool bySubject, std::optional<TermId> onlyGraph) {
  if (!hotCache || !version) return false;
  if (hotCache->epoch() != hotEpoch_) refreshHot();
  const std::uint64_t key = HotCache::key(p, bySubject);
  if (!hot_) return false;
  // The other order holds the same quads, so it answers for the graph's share too.
  auto serves = [&](const HotRun& run) { return !onlyGraph || run.servesGraph(*onlyGraph); };
  if (auto it = hot_->runs.find(key); it != hot_->runs.end()) return serves(*it->second);
  auto twin = hot_->runs.find(key ^ 1);
  return twin != hot_->runs.end() && serves(*twin->second) && hotCache->derivable(*version, key);
}

const HotRun* Connection::hotRun(TermId p, bool bySubject) {
  if (!hotCache || !version) return nullptr;
  if (hotCache->epoch() != hotEpoch_) refreshHot();
  const std::uint64_t key = HotCache::key(p, bySubject);
  if (hot_) {
    auto it = hot_->runs.find(key);
    if (it != hot_->runs.end()) return it->second.get();
  }
  LocalDemand& d = demand_[key];
  // With the other order in memory the cache builds this one on the first ask.
  const bool derive = !d.noDerive && hot_ && hot_->runs.count(key ^ 1);
  if (!derive && d.checked && d.pending < kFlushUnits) return nullptr;
  d.checked = true;
  HotCache::Want w = hotCache->demand(*version, key, d.pending, true);
  d.pending = 0;
  if (derive && w == HotCache::Want::No) d.noDerive = true;
  if (w == HotCache::Want::Size) {
    hotCache->setSize(*version, key, predicateSize(key));
    w = hotCache->demand(*version, key, 0, true);
  }
  if (w != HotCache::Want::Build) return nullptr;
  std::shared_ptr<const HotRun> run;
  try {
    run = buildHot(p, bySubject, hotCache->budget(*version));
  } catch (...) {
    hotCache->publish(*version, key, nullptr);
    throw;
  }
  std::shared_ptr<const HotView> v = hotCache->publish(*version, key, run);
  if (!v) return nullptr;  // refused, or the cache moved on to newer data
  hot_ = std::move(v);
  return run.get();
}

std::shared_ptr<const HotRun> Connection::buildHot(TermId p, bool bySubject, std::size_t budget) {
  auto run = std::make_shared<HotRun>();
  run->p = p;
  run->bySubject = bySubject;
  auto& rows = run->rows;
  const HotRun* other = nullptr;
  if (hot_) {
    auto it = hot_->runs.find(HotCache::key(p, !bySubject));
    if (it != hot_->runs.end()) other = it->second.get();
  }
  if (other) {
    if (other->rows.size() * sizeof(HotRow) > budget) return nullptr;
    rows.reserve(other->rows.size());
    for (const HotRow& r : other->rows) rows.push_back({r.b, r.a, r.g});
    run->graphRows = other->graphRows;
  } else {
    // One pass over the predicate's POSG range: rows come as (o, s, g) in index order.
    Stmt st(db.get(), "SELECT o, s, g FROM quads INDEXED BY q_posg WHERE p=?1");
    st.bind(1, toSql(p));
    while (st.step()) {
      if ((rows.size() + 1) * sizeof(HotRow) > budget) return nullptr;
      rows.push_back({fromSql(st.int64(0)), fromSql(st.int64(1)), fromSql(st.int64(2))});
    }
    if (bySubject)
      for (HotRow& r : rows) std::swap(r.a, r.b);
    std::unordered_map<TermId, std::uint64_t> perGraph;
    for (const HotRow& r : rows) ++perGraph[r.g];
    run->graphRows.assign(perGraph.begin(), perGraph.end());
    std::sort(run->graphRows.begin(), run->graphRows.end());
  }
  if (bySubject || other)
    std::sort(rows.begin(), rows.end(), [](const HotRow& x, const HotRow& y) {
      if (x.a != y.a) return static_cast<I64>(x.a) < static_cast<I64>(y.a);
      if (x.b != y.b) return static_cast<I64>(x.b) < static_cast<I64>(y.b);
      return static_cast<I64>(x.g) < static_cast<I64>(y.g);
    });
  rows.shrink_to_fit();
  return run;
}

namespace {
/// How long a restarting checkpoint waits for readers inside the old log (the writer waits
/// meanwhile).
constexpr int kRestartWaitMs = 20;

/// A byte threshold in pages of the file (at least one; "none" stays out of reach).
int pagesOf(std::uint64_t bytes, int pageSize) {
  const std::uint64_t pages = bytes / static_cast<std::uint64_t>(pageSize);
  return static_cast<int>(std::clamp<std::uint64_t>(pages, 1, INT32_MAX));
}

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

Checkpointer::Checkpointer(ConnectionPool& pool, const StoreOptions& options, int pageSize)
    : pool_(pool),
      pageSize_(pageSize),
      threshold_(pagesOf(options.backgroundCheckpointBytes, pageSize)),
      restartPages_(std::max(pagesOf(options.checkpointRestartBytes, pageSize), threshold_)),
      hardLimit_(std::max(pagesOf(options.checkpointHardLimitBytes, pageSize), threshold_)),
      synchronousFull_(options.synchronousFull),
      thread_([this] { loop(); }) {}

Checkpointer::~Checkpointer() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Checkpointer::attach(sqlite3* writer) {
  sqlite3_wal_hook(writer, &Checkpointer::onCommit, this);
}

int Checkpointer::onCommit(void* arg, sqlite3* db, const char* schema, int logPages) {
  auto* self = static_cast<Checkpointer*>(arg);
  self->lastLogPages_.store(static_cast<std::uint64_t>(logPages), std::memory_order_relaxed);
  self->commits_.fetch_add(1, std::memory_order_relaxed);
  if (logPages >= self->hardLimit_ && nowMs() - self->lastRunEndMs_.load() > 1000) {
    // The background thread is stuck: copy what we can here. (A log that only readers keep
    // from restarting is the background's to retry; copying here would not help.)
    sqlite3_wal_checkpoint_v2(db, schema, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    self->inlineRuns_.fetch_add(1, std::memory_order_relaxed);
    self->lastRunEndMs_.store(nowMs());
    return SQLITE_OK;
  }
  // One wake-up per request: commits between the request and the run cost an atomic load.
  if (logPages >= self->threshold_ && !self->pending_.exchange(true)) {
    {
      std::lock_guard lock(self->mu_);
      self->requested_ = true;
    }
    self->cv_.notify_one();
  }
  return SQLITE_OK;
}

void Checkpointer::loop() {
  std::unique_ptr<Db> db;
  std::int64_t backoffMs = 0, nextRestartMs = 0;
  for (;;) {
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return stop_ || requested_; });
      if (stop_) return;
      requested_ = false;
    }
    std::uint64_t commitsBefore = commits_.load();
    try {
      if (!db) {
        db = std::make_unique<Db>(pool_.path_, false);
        db->exec(synchronousFull_ ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
        sqlite3_busy_timeout(db->get(), kRestartWaitMs);
      }
      int logPages = 0, copied = 0;
      // The bulk of the copy, concurrent with commits and readers.
      sqlite3_wal_checkpoint_v2(db->get(), nullptr, SQLITE_CHECKPOINT_PASSIVE, &logPages, &copied);
      if (logPages >= restartPages_ && nowMs() >= nextRestartMs) {
        // The tail: with the writer role held no commit lands meanwhile, so the log can be
        // copied to its end; RESTART then waits (briefly) for readers still inside the old
        // log, so that the next commit starts it over instead of growing it. Long queries
        // make it fail: back off, so that the writer pauses at most ~2% of the time.
        pool_.acquireWriterFirst();
        struct Release {
          ConnectionPool& p;
          ~Release() { p.releaseWriter(); }
        } release{pool_};
        int copiedAll = 0;
        int rc = sqlite3_wal_checkpoint_v2(db->get(), nullptr, SQLITE_CHECKPOINT_RESTART, &logPages,
                                           &copiedAll);
        if (copiedAll > copied) copied = copiedAll;
        if (rc == SQLITE_OK) {
          restarts_.fetch_add(1, std::memory_order_relaxed);
          backoffMs = 0;
        } else {
          backoffMs = std::min<std::int64_t>(std::max<std::int64_t>(2 * backoffMs, 50), 2000);
          nextRestartMs = nowMs() + backoffMs;
        }
      }
      runs_.fetch_add(1, std::memory_order_relaxed);
      lastRunEndMs_.store(nowMs());
      if (copied > 0) pagesCopied_.fetch_add(static_cast<std::uint64_t>(copied));
    } catch (const StorageError&) {
      db.reset();  // retried on the next request; the hard limit still bounds the log
    }
    // Readers may pin the log so that a run copies little: do not spin on every commit.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pending_.store(false);
    // Commits that came during the run or the pause asked for nothing: look at them now, or a
    // burst that ended meanwhile would leave its tail in the log until the next commit.
    if (commits_.load() != commitsBefore &&
        lastLogPages_.load() >= static_cast<std::uint64_t>(threshold_) &&
        !pending_.exchange(true)) {
      std::lock_guard lock(mu_);
      requested_ = true;
    }
  }
}

CheckpointStats Checkpointer::stats() const {
  CheckpointStats s;
  s.runs = runs_.load();
  s.restarts = restarts_.load();
  s.inlineRuns = inlineRuns_.load();
  s.pagesCopied = pagesCopied_.load();
  s.lastLogPages = lastLogPages_.load();
  s.pageSize = static_cast<std::uint64_t>(pageSize_);
  return s;
}

ConnectionPool::ConnectionPool(std::string path, StoreOptions options)
    : path_(std::move(path)), options_(options) {
  if (options_.hotCacheBytes > 0)
    hot_ = std::make_unique<HotCache>(options_.hotCacheBytes, options_.hotCacheMinDemand);
  if (!options_.readOnly) {
    writer_ = std::make_unique<Connection>(path_, options_, true);
    if (options_.backgroundCheckpointBytes > 0) {
      Stmt size(writer_->db.get(), "PRAGMA page_size");
      const int pageSize = size.step() ? static_cast<int>(size.int64(0)) : 4096;
      checkpointer_ = std::make_unique<Checkpointer>(*this, options_, pageSize);
      checkpointer_->attach(writer_->db.get());
    }
  } else if (!std::filesystem::exists(path_)) {
    throw StorageError("cannot open " + path_ + " read-only: no such file");
  }
}

Connection* ConnectionPool::acquireReader() {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (!idle_.empty()) {
      Connection* c = idle_.back();
      idle_.pop_back();
      return c;
    }
    if (static_cast<int>(all_.size()) < options_.maxReaders) {
      all_.push_back(std::make_unique<Connection>(path_, options_, false));
      all_.back()->hotCache = hot_.get();
      return all_.back().get();
    }
    cv_.wait(lock);
  }
}

void ConnectionPool::releaseReader(Connection* c) {
  {
    std::lock_guard lock(mutex_);
    idle_.push_back(c);
  }
  cv_.notify_one();
}

Connection* ConnectionPool::acquireWriter() {
  if (!writer_) throw StorageError("the store is open read-only");
  std::unique_lock lock(mutex_);
  writerCv_.wait(lock, [&] { return !writerBusy_ && firstWaiters_ == 0; });
  writerBusy_ = true;
  return writer_.get();
}

void ConnectionPool::acquireWriterFirst() {
  std::unique_lock lock(mutex_);
  ++firstWaiters_;
  writerCv_.wait(lock, [&] { return !writerBusy_; });
  --firstWaiters_;
  writerBusy_ = true;
}

void ConnectionPool::releaseWriter() {
  {
    std::lock_guard lock(mutex_);
    writerBusy_ = false;
  }
  writerCv_.notify_all();
}

}  // namespace detail

using detail::Connection;

IndexOrder chooseIndex(const QuadPattern& pattern) {
  return detail::indexFor(detail::maskOf(pattern));
}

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
  return true;
}

bool WriteTxn::erase(const Quad& q) {
  detail::Connection::bindQuad(conn_->deleteQuad, q);
  conn_->deleteQuad.run();
  return sqlite3_changes(conn_->db.get()) > 0;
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
  if (drop && g != kDefaultGraph) {
    conn_->deleteGraph.bind(1, toSql(g));
    conn_->deleteGraph.run();
    conn_->knownGraphs.erase(g);
  }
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

void WriteTxn::commit() {
  if (!open_) throw StorageError("commit without an open write transaction");
  // Inside the transaction, so that a snapshot's version names exactly the data it sees.
  if (sqlite3_total_changes64(conn_->db.get()) != conn_->changesAtBegin) conn_->bumpVersion.run();
  conn_->commit.run();
  open_ = false;
}

void WriteTxn::rollback() {
  if (!open_) return;
  open_ = false;
  conn_->clearCaches();  // ids handed out in this transaction may be reused later
  conn_->rollback.run();
}

// ---------------------------------------------------------------- store

QuadStore::QuadStore(const std::string& path, StoreOptions options)
    : pool_(std::make_shared<detail::ConnectionPool>(path, options)) {}

QuadStore::~QuadStore() = default;

ReadTxn QuadStore::read() const { return ReadTxn(pool_, pool_->acquireReader()); }

WriteTxn QuadStore::write() { return WriteTxn(pool_); }

const std::string& QuadStore::path() const { return pool_->path_; }

CheckpointStats QuadStore::checkpointStats() const { return pool_->checkpointStats(); }

HotCacheStats QuadStore::hotCacheStats() const { return pool_->hotCacheStats(); }

void QuadStore::makeDurable() {
  Connection* c = pool_->acquireWriter();
  struct Release {
    detail::ConnectionPool* p;
    ~Release() { p->releaseWriter(); }
  } release{pool_.get()};
  // FULL for the switch itself, so the file is on disk before anyone renames it into place.
  c->db.exec("PRAGMA synchronous=FULL");
  c->db.exec("PRAGMA journal_mode=WAL");
  c->db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  c->db.exec(pool_->options_.synchronousFull ? "PRAGMA synchronous=FULL"
                                             : "PRAGMA synchronous=NORMAL");
}

}  // namespace rkg::storage
