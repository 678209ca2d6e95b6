// SPDX-License-Identifier: MIT
// The SQLite quad store: dictionary-encoded quads, snapshot readers, one writer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "storage/error.h"
#include "storage/term.h"
#include "storage/term_id.h"

namespace rkg::storage {

/// A quad of term ids; `g == kDefaultGraph` is the default graph.
struct Quad {
  TermId s = 0, p = 0, o = 0, g = kDefaultGraph;
  bool operator==(const Quad&) const = default;
};

/// The on-disk format of a store file (meta 'schema_version'). Opening a file of any other
/// format is a StorageError that names both formats and leaves the file untouched.
inline constexpr int kStoreFormat = 1;

/// The four covering indexes. The graph is always last except in GSPO, so a scan with the
/// graph unbound yields the copies of one triple in different graphs next to each other.
enum class IndexOrder : std::uint8_t { SPOG, POSG, OSPG, GSPO };

/// Which quads a scan returns. Unset positions match anything.
struct QuadPattern {
  std::optional<TermId> s, p, o, g;
  /// With `g` unset: only quads in named graphs (GRAPH ?g), not the default graph.
  bool namedGraphsOnly = false;
  /// Inclusive id range for the object (e.g. from integerIdRange / dateTimeIdRange).
  std::optional<std::pair<TermId, TermId>> objectRange;
};

/// The index a pattern is answered from (and so the order of its results).
IndexOrder chooseIndex(const QuadPattern& pattern);

struct StoreOptions {
  bool readOnly = false;
  /// synchronous=FULL: no committed transaction is lost even on power loss (slower).
  bool synchronousFull = false;
  /// Upper bound on pooled read connections.
  int maxReaders = 16;
  /// Page cache per connection, MiB.
  int cacheMiB = 32;
  /// For building a brand-new file only: no journal and no fsync until `makeDurable()`.
  /// A crash meanwhile can corrupt the file, so callers build under a temporary name.
  bool unjournaled = false;
  /// Page size of a new file, bytes (isValidPageSize); a file that exists keeps its own. A commit
  /// writes every B-tree page it touched to the log whole, and a tick's few events touch ~30 pages
  /// in five indexes: 1 KiB pages write 2.6 times fewer log bytes than SQLite's 4 KiB default
  /// (executor bench: 63 vs 161 MB/s), for the same query times.
  int pageSize = 1024;
  /// WAL checkpoints run on a background thread (its own connection) once the log holds
  /// this many bytes, so commits never copy pages back or fsync the main file. 0: SQLite's
  /// automatic checkpoint inside the committing call (every 1000 pages), as before.
  std::uint64_t backgroundCheckpointBytes = std::uint64_t{8} << 20;
  /// With this much in the log a background run also copies the log's tail while holding the
  /// writer role for a moment (a few ms: the tail and two fsyncs), so that the next commit
  /// can restart the log from its beginning instead of growing it.
  std::uint64_t checkpointRestartBytes = std::uint64_t{32} << 20;
  /// Safety net when the background thread is stuck (no run for 1 s): with this much in the
  /// log the committing call checkpoints itself (passive: it never waits for readers).
  std::uint64_t checkpointHardLimitBytes = std::uint64_t{128} << 20;
  /// Memory for the hot-range cache, bytes (0: off). Read transactions copy the quads of a
  /// predicate that scans keep reading into sorted in-memory arrays, which every read
  /// transaction of the same data version then scans instead of SQLite's B-trees (a quad
  /// costs a few instructions instead of ~1,000). Arrays are built on demand and kept across
  /// commits that do not change their predicate; builds that would exceed the cap are refused.
  std::size_t hotCacheBytes = std::size_t{256} << 20;
  /// A predicate's array is built once SQLite scans of it (3 units per index probe plus one
  /// per quad read, summed over transactions of one data version) reach half its size from
  /// the statistics, and at least this many.
  std::uint64_t hotCacheMinDemand = 16384;
};

/// What the hot-range cache holds and did (for metrics and tests).
struct HotCacheStats {
  std::uint64_t version = 0;  ///< the data version of the arrays held
  std::uint64_t runs = 0;     ///< arrays held (one predicate in one order each)
  std::uint64_t bytes = 0;    ///< their memory
  std::uint64_t builds = 0;   ///< arrays built so far
  std::uint64_t refused = 0;  ///< builds refused by the memory cap
  std::uint64_t resets = 0;   ///< times all arrays were dropped for a newer data version
  /// Arrays kept for a newer data version (their predicate did not change), summed.
  std::uint64_t carried = 0;
  /// Arrays dropped for a newer data version that changed their predicate, summed.
  std::uint64_t dropped = 0;
};

/// The page sizes SQLite accepts: a power of two from 512 to 65536 bytes (it ignores others).
constexpr bool isValidPageSize(long bytes) {
  return bytes >= 512 && bytes <= 65536 && (bytes & (bytes - 1)) == 0;
}

/// Counts of the background checkpointer (for metrics and tests).
struct CheckpointStats {
  std::uint64_t runs = 0;          ///< background checkpoints done
  std::uint64_t inlineRuns = 0;    ///< checkpoints the writer did itself (hard limit)
  std::uint64_t pagesCopied = 0;   ///< sum over runs of the log pages backfilled after each
  std::uint64_t restarts = 0;      ///< runs that copied the whole log and let it restart
  std::uint64_t lastLogPages = 0;  ///< WAL size (pages) the last commit reported
  std::uint64_t pageSize = 0;      ///< the file's page size, bytes (0: no checkpointer)
  /// Runs that failed (a StorageError: logged on stderr, retried at the next request).
  std::uint64_t errors = 0;
  /// The log's size at the last commit, bytes (its pages' contents, without frame headers).
  std::uint64_t lastLogBytes() const { return lastLogPages * pageSize; }
};

/// Counts for `rkg stats` and the optimizer.
struct StoreStats {
  std::uint64_t quads = 0;
  std::uint64_t terms = 0;
  std::uint64_t namedGraphs = 0;
  std::uint64_t fileBytes = 0;
  std::uint64_t pageSize = 0;  ///< the file's page size, bytes
  /// Per predicate: (predicate id, quads, distinct subjects, distinct objects), from analyze().
  struct Predicate {
    TermId p;
    std::uint64_t quads, subjects, objects;
  };
  std::vector<Predicate> predicates;
};

class CommitObserver;
class CommitContext;
class SqlStatement;

namespace detail {
class Connection;
class ConnectionPool;
struct StatementSlot;
/// One quad of a hot array without its predicate: (o, s, g) or (s, o, g), by array order.
struct HotRow {
  TermId a, b, g;
};
struct HotRun;
}  // namespace detail

/// Iterates the quads matching a pattern in the order of its index. Move-only.
class QuadCursor {
 public:
  QuadCursor() = default;
  QuadCursor(QuadCursor&&) noexcept;
  QuadCursor& operator=(QuadCursor&&) noexcept;
  ~QuadCursor();
  /// Fills `q` and returns true, or returns false at the end.
  bool next(Quad& q) {
    if (!hot_) return nextSql(q);
    while (row_ != end_) {
      const detail::HotRow& r = *row_++;
      if ((graphFilter_ && r.g != g_) || (namedOnly_ && r.g == kDefaultGraph)) continue;
      q.s = hot_ == 1 ? r.b : r.a;
      q.o = hot_ == 1 ? r.a : r.b;
      q.p = p_;
      q.g = r.g;
      return true;
    }
    return false;
  }
  IndexOrder order() const { return order_; }
  /// Whether the quads come from the hot-range cache (not from SQLite).
  bool inMemory() const { return hot_ != 0; }

 private:
  friend class Snapshot;
  bool nextSql(Quad& q);
  void release();
  detail::StatementSlot* slot_ = nullptr;
  IndexOrder order_ = IndexOrder::SPOG;
  bool done_ = true;
  // In memory (hot_ != 0): rows [row_, end_) of a hot array; 1: rows are (o, s, g),
  // 2: rows are (s, o, g); the graph filters that binary search cannot apply.
  std::uint8_t hot_ = 0;
  std::uint8_t mask_ = 0;  // the bound positions of the pattern
  bool graphFilter_ = false, namedOnly_ = false;
  const detail::HotRow* row_ = nullptr;
  const detail::HotRow* end_ = nullptr;
  TermId p_ = 0, g_ = 0;
  const detail::HotRun* run_ = nullptr;
  const detail::HotRow* seekPos_ = nullptr;  // where the last search on the first column ended
  std::int64_t seekKey_ = 0;                 // for this key
  // From SQLite: what this scan cost, reported to the hot cache when it ends.
  detail::Connection* conn_ = nullptr;
  std::uint64_t demandKey_ = 0, read_ = 0;
};

/// Read operations over one connection inside a transaction: what the query engine sees.
class Snapshot {
 public:
  /// The id of `t` if the store holds it (inline values always have one).
  std::optional<TermId> lookup(const TermView& t) const;
  std::optional<TermId> lookup(const Term& t) const { return lookup(t.view()); }
  /// The term of an id. Throws StorageError for an unknown id.
  Term decode(TermId id) const;
  QuadCursor scan(const QuadPattern& pattern) const;
  /// `c = scan(pattern)`, reusing `c`: a probe of the same in-memory array at a key no lower
  /// than the cursor's last one searches on from where that one was (nested loops over
  /// ordered outer rows walk the inner array once instead of searching it per row).
  void rescan(QuadCursor& c, const QuadPattern& pattern) const;
  /// Whether scans of this pattern's shape (which positions are bound, and the predicate)
  /// are answered from the hot-range cache: its array is there, or the predicate's array in
  /// the other order is (the first such scan then sorts a copy of it).
  bool inMemory(const QuadPattern& pattern) const;
  /// The number of matching quads, counting at most `cap` (cheap for small caps).
  std::uint64_t count(const QuadPattern& pattern, std::uint64_t cap = UINT64_MAX) const;
  /// Named graphs that exist (hold quads or were created), in id order.
  std::vector<TermId> namedGraphs() const;
  /// The version of the committed data a read transaction sees: a counter that every write
  /// transaction changing the store increments inside itself, so two snapshots with the same
  /// version see the same quads and terms (a key for caches across queries). Empty inside a
  /// write transaction (its own uncommitted writes are no committed version) and for files
  /// written by versions of rkg without the counter.
  std::optional<std::uint64_t> dataVersion() const;
  bool graphExists(TermId g) const;
  StoreStats stats() const;
  /// SQLite's PRAGMA integrity_check: "ok", or the problems found.
  std::string integrityCheck() const;
  /// SQL on this transaction's connection, seeing the data this snapshot sees: for other
  /// modules' tables written by commit observers (commit_observer.h). Prepared once per
  /// connection (cached by its text), reset when the transaction ends; bind, step, reset.
  SqlStatement& statement(std::string_view sql) const;

 protected:
  explicit Snapshot(detail::Connection* c) : conn_(c) {}
  void open(QuadCursor& c, const QuadPattern& pattern) const;
  detail::Connection* conn_ = nullptr;
};

/// A read transaction: a consistent snapshot on a pooled connection. It never waits for the
/// writer and never sees writes committed after it began.
class ReadTxn : public Snapshot {
 public:
  ReadTxn(ReadTxn&&) noexcept;
  ~ReadTxn();

 private:
  friend class QuadStore;
  ReadTxn(std::shared_ptr<detail::ConnectionPool> pool, detail::Connection* c);
  std::shared_ptr<detail::ConnectionPool> pool_;
};

/// The write transaction. Only one exists at a time; it sees its own writes. Rolled back on
/// destruction unless committed.
class WriteTxn : public Snapshot {
 public:
  WriteTxn(WriteTxn&&) noexcept;
  ~WriteTxn();

  /// The id of `t`, adding it to the dictionary if needed.
  TermId intern(const TermView& t);
  TermId intern(const Term& t) { return intern(t.view()); }
  /// True when the quad was new.
  bool insert(const Quad& q);
  /// True when the quad was present.
  bool erase(const Quad& q);
  /// Makes an empty named graph exist (SPARQL CREATE). True when it did not exist.
  bool createGraph(TermId g);
  /// Removes every quad of `g`; `drop` also forgets the named graph. Returns quads removed.
  std::uint64_t clearGraph(TermId g, bool drop);
  /// Recomputes the per-predicate statistics.
  void analyze();
  /// Tells the commit observers (commit_observer.h) what the transaction changed, then
  /// commits. An observer's exception rolls the transaction back and is rethrown.
  void commit();
  void rollback();

 private:
  friend class QuadStore;
  friend class BulkLoader;
  friend class CommitContext;
  WriteTxn(std::shared_ptr<detail::ConnectionPool> pool);
  /// Records a quad the bulk loader inserted (it writes the table itself).
  void noteInserted(const Quad& q);
  /// Reports the delta recorded so far to the observers (a part, or the last one).
  void notifyObservers(bool last);
  std::shared_ptr<detail::ConnectionPool> pool_;
  bool open_ = false;
};

/// A persistent quad store in one SQLite file (WAL mode). Thread-safe: any thread may open
/// read transactions; write transactions are serialised.
class QuadStore {
 public:
  explicit QuadStore(const std::string& path, StoreOptions options = {});
  ~QuadStore();
  QuadStore(const QuadStore&) = delete;
  QuadStore& operator=(const QuadStore&) = delete;

  ReadTxn read() const;
  /// Blocks until no other write transaction is open.
  WriteTxn write();
  /// Ends `unjournaled` mode: switches to WAL with the configured synchronous level and
  /// syncs the file to disk.
  void makeDurable();
  const std::string& path() const;
  /// What the background checkpointer did so far.
  CheckpointStats checkpointStats() const;
  /// What the hot-range cache holds.
  HotCacheStats hotCacheStats() const;
  /// Registers an observer of every write transaction that changes quads (commit_observer.h):
  /// runs its onAttach in a write transaction of its own (waiting for the writer), then calls
  /// its onCommit inside each changing transaction before COMMIT. Without observers the write
  /// path records nothing.
  void addCommitObserver(std::shared_ptr<CommitObserver> observer);
  /// Waits for the writer; no later transaction calls `observer`.
  void removeCommitObserver(const std::shared_ptr<CommitObserver>& observer);

 private:
  std::shared_ptr<detail::ConnectionPool> pool_;
};

}  // namespace rkg::storage
