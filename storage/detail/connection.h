// SPDX-License-Identifier: MIT
// One SQLite connection with its prepared statements and term caches, and the pool of them.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "storage/detail/sqlite.h"
#include "storage/quad_store.h"

namespace rkg::storage::detail {

/// A prepared scan statement that a cursor borrows from its connection.
struct StatementSlot {
  Stmt stmt;
  bool busy = false;
};

/// The quads of one predicate in memory, sorted by (a, b, g) in signed id order (SQLite's).
struct HotRun {
  TermId p = 0;
  bool bySubject = false;  ///< rows are (s, o, g); else (o, s, g)
  std::vector<HotRow> rows;
  /// (graph, rows of it), sorted by graph.
  std::vector<std::pair<TermId, std::uint64_t>> graphRows;
  std::size_t bytes() const {
    return rows.capacity() * sizeof(HotRow) + graphRows.capacity() * sizeof(graphRows[0]) +
           sizeof(HotRun);
  }
  /// Whether a scan of graph `g` alone (nothing else bound) reads this array rather than
  /// SQLite's GSPO range of the graph: an array row filtered out costs a few instructions, a
  /// quad from SQLite ~1,000, so the graph must hold at least 1/16 of the array.
  bool servesGraph(TermId g) const {
    auto it = std::lower_bound(graphRows.begin(), graphRows.end(), g,
                               [](const auto& e, TermId x) { return e.first < x; });
    const std::uint64_t n = it != graphRows.end() && it->first == g ? it->second : 0;
    return n > 0 && n * 16 >= rows.size();
  }
};

/// The arrays of one data version (immutable once published; a build publishes a copy).
struct HotView {
  std::uint64_t version = 0;
  std::unordered_map<std::uint64_t, std::shared_ptr<const HotRun>> runs;
  std::size_t bytes = 0;
};

/// The cross-transaction cache of hot arrays, shared by the pool's read connections. Holds
/// arrays of the newest data version it has seen only; older snapshots fall back to SQLite.
class HotCache {
 public:
  HotCache(std::size_t capBytes, std::uint64_t minDemand) : cap_(capBytes), min_(minDemand) {}
  static std::uint64_t key(TermId p, bool bySubject) { return (p << 1) | (bySubject ? 1 : 0); }
  /// Changes whenever the published arrays change.
  std::uint64_t epoch() const { return epoch_.load(std::memory_order_acquire); }
  /// The arrays for `version` (null when it is older than the cache's). A newer version
  /// drops the arrays and the demand of the old one.
  std::shared_ptr<const HotView> view(std::uint64_t version);
  enum class Want { No, Size, Build };
  /// Adds scan cost for `key`. Build: the caller should build the array now (it is claimed:
  /// call publish() with it, or with null to give up; only with `claim`). Size: enough
  /// demand to matter, but the predicate's size is not known yet: call setSize().
  Want demand(std::uint64_t version, std::uint64_t key, std::uint64_t units, bool claim);
  void setSize(std::uint64_t version, std::uint64_t key, std::uint64_t size);
  /// Whether `key` is not held but its predicate's other order is (so that a scan needing it
  /// builds it at once from that one).
  bool derivable(std::uint64_t version, std::uint64_t key) const;
  /// Bytes still free for `version`.
  std::size_t budget(std::uint64_t version) const;
  /// Publishes a built array (null: the build was refused). Returns the new view, or null
  /// when the cache moved on to a newer version meanwhile.
  std::shared_ptr<const HotView> publish(std::uint64_t version, std::uint64_t key,
                                         std::shared_ptr<const HotRun> run);
  HotCacheStats stats() const;

 private:
  void resetTo(std::uint64_t version);  // mutex held
  struct Demand {
    std::uint64_t units = 0;          // scan cost so far at this version
    std::uint64_t size = UINT64_MAX;  // the cost of building (about its quads), once known
    bool claimed = false, refused = false;
  };
  const std::size_t cap_;
  const std::uint64_t min_;
  mutable std::mutex mu_;
  std::shared_ptr<const HotView> view_;
  std::unordered_map<std::uint64_t, Demand> demand_;
  std::atomic<std::uint64_t> epoch_{0};
  HotCacheStats stats_;
};

/// The dictionary key of a term: tag byte, value, separator, datatype or language.
std::string termKey(const TermView& t, IdTag tag);
/// Appends the same key to `out` (reusing its buffer on hot paths).
void appendTermKey(std::string& out, const TermView& t, IdTag tag);
std::int64_t termHash(std::string_view key);

class Connection {
 public:
  Connection(const std::string& path, const StoreOptions& options, bool writer);

  Db db;
  Stmt begin, beginImmediate, commit, rollback, touch, bumpVersion, pstatsQuads;
  Stmt termByHash, termById;
  // Writer only.
  Stmt insertTerm, maxTermId, insertGraph, deleteGraph, graphExists, namedGraphs;
  Stmt insertQuad, deleteQuad, quadExists;

  StatementSlot& scanStatement(unsigned mask, IndexOrder order, bool count);
  /// Writer: adds one dictionary row (the caller assigned `id`).
  void insertTermRow(TermId id, std::int64_t hash, std::string_view lex, TermId dt,
                     std::string_view lang) {
    insertTerm.bind(1, toSql(id));
    insertTerm.bind(2, hash);
    insertTerm.bind(3, lex);
    insertTerm.bind(4, toSql(dt));
    insertTerm.bind(5, lang);
    insertTerm.run();
  }
  /// Binds a quad to parameters ?1..?4 (s, p, o, g) of `st`.
  static void bindQuad(Stmt& st, const Quad& q) {
    st.bind(1, toSql(q.s));
    st.bind(2, toSql(q.p));
    st.bind(3, toSql(q.o));
    st.bind(4, toSql(q.g));
  }
  const Term& decode(TermId id);
  std::optional<TermId> lookup(const TermView& t);
  void clearCaches() {
    decodeCache_.clear();
    lookupCache_.clear();
    knownGraphs.clear();
  }
  /// Named graphs known to exist (writer): saves an INSERT OR IGNORE per inserted quad.
  std::unordered_set<TermId> knownGraphs;
  bool writer() const { return writer_; }
  /// Next dictionary sequence number (writer, valid inside a write transaction).
  std::int64_t nextSeq = 1;
  /// Writer: sqlite3_total_changes64 when the transaction began (a commit that changed
  /// nothing keeps the data version).
  std::int64_t changesAtBegin = 0;

  // ---- read transactions: the data version seen and the hot arrays usable for it.
  /// Starts the snapshot: reads the data version and the cache's arrays for it.
  void beginRead();
  /// Reports pending scan costs to the cache and forgets the version.
  void endRead();
  /// The hot array of `p` in the given order if there is one for this snapshot (building
  /// it when the cache asks for it); else null and the caller scans SQLite.
  const HotRun* hotRun(TermId p, bool bySubject);
  /// Whether that array is there (never builds); with `onlyGraph`, whether it also serves a
  /// scan of that graph alone (HotRun::servesGraph).
  bool hasHot(TermId p, bool bySubject, std::optional<TermId> onlyGraph = std::nullopt);
  /// Scan cost of a SQLite cursor for the hot array `key`.
  void addDemand(std::uint64_t key, std::uint64_t units) { demand_[key].pending += units; }
  HotCache* hotCache = nullptr;
  std::optional<std::uint64_t> version;

 private:
  bool writer_;
  std::shared_ptr<const HotRun> buildHot(TermId p, bool bySubject, std::size_t budget);
  std::uint64_t predicateSize(std::uint64_t key);
  void refreshHot();
  struct LocalDemand {
    std::uint64_t pending = 0;  // not yet reported to the cache
    bool checked = false;       // reported at least once in this transaction
    bool noDerive = false;      // the cache would not build it from the other order
  };
  std::unordered_map<std::uint64_t, LocalDemand> demand_;
  std::shared_ptr<const HotView> hot_;
  std::uint64_t hotEpoch_ = 0;
  std::unordered_map<unsigned, std::vector<std::unique_ptr<StatementSlot>>> scans_;
  std::unordered_map<TermId, Term> decodeCache_;
  std::unordered_map<std::string, TermId> lookupCache_;
};

class ConnectionPool;

/// Runs WAL checkpoints on its own thread and connection when the writer's commit hook asks
/// for one, so that commits only append to the log. A pass copies the log without blocking
/// anyone, then holds the writer role just long enough to copy what was committed meanwhile:
/// a log copied to its end restarts from its beginning at the next commit instead of growing.
class Checkpointer {
 public:
  /// `pageSize`: the file's, which turns the options' byte thresholds into log pages.
  Checkpointer(ConnectionPool& pool, const StoreOptions& options, int pageSize);
  ~Checkpointer();
  Checkpointer(const Checkpointer&) = delete;
  Checkpointer& operator=(const Checkpointer&) = delete;
  /// Installs the commit hook on the writer's connection (replaces SQLite's autocheckpoint).
  void attach(sqlite3* writer);
  CheckpointStats stats() const;

 private:
  static int onCommit(void* self, sqlite3* db, const char* schema, int logPages);
  void loop();

  ConnectionPool& pool_;
  const int pageSize_, threshold_, restartPages_, hardLimit_;
  const bool synchronousFull_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool requested_ = false;
  bool stop_ = false;
  std::atomic<bool> pending_{false};
  std::atomic<std::uint64_t> runs_{0}, restarts_{0}, inlineRuns_{0}, pagesCopied_{0},
      lastLogPages_{0}, commits_{0};
  std::atomic<std::int64_t> lastRunEndMs_{0};  ///< steady clock, ms: the last run's end
  std::thread thread_;
};

/// Read connections are pooled; the one writer connection is handed out under a lock.
class ConnectionPool {
 public:
  ConnectionPool(std::string path, StoreOptions options);
  Connection* acquireReader();
  void releaseReader(Connection* c);
  Connection* acquireWriter();
  /// acquireWriter() ahead of every caller of acquireWriter() that has not got it yet (the
  /// checkpointer's short turn must not starve behind a writer that commits back to back).
  void acquireWriterFirst();
  void releaseWriter();
  CheckpointStats checkpointStats() const {
    return checkpointer_ ? checkpointer_->stats() : CheckpointStats{};
  }
  HotCacheStats hotCacheStats() const { return hot_ ? hot_->stats() : HotCacheStats{}; }

  const std::string path_;
  const StoreOptions options_;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<Connection>> all_;
  std::vector<Connection*> idle_;
  std::unique_ptr<Connection> writer_;
  bool writerBusy_ = false;
  int firstWaiters_ = 0;
  std::condition_variable writerCv_;
  std::unique_ptr<Checkpointer> checkpointer_;
  std::unique_ptr<HotCache> hot_;
};

}  // namespace rkg::storage::detail
