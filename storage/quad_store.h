// SPDX-License-Identifier: MIT
// The SQLite quad store: dictionary-encoded quads, snapshot readers, one writer.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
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
  /// WAL checkpoints run on a background thread (its own connection) once the log holds
  /// this many pages, so commits never copy pages back or fsync the main file. 0: SQLite's
  /// automatic checkpoint inside the committing call (every 1000 pages), as before.
  int backgroundCheckpointPages = 2000;
  /// At this many log pages a background run also copies the log's tail while holding the
  /// writer role for a moment (a few ms: the tail and two fsyncs), so that the next commit
  /// can restart the log from its beginning instead of growing it.
  int checkpointRestartPages = 8000;
  /// Safety net when the background thread is stuck (no run for 1 s): at this many log pages
  /// the committing call checkpoints itself (passive: it never waits for readers).
  int checkpointHardLimitPages = 32000;
};

/// Counts of the background checkpointer (for metrics and tests).
struct CheckpointStats {
  std::uint64_t runs = 0;          ///< background checkpoints done
  std::uint64_t inlineRuns = 0;    ///< checkpoints the writer did itself (hard limit)
  std::uint64_t pagesCopied = 0;   ///< sum over runs of the log pages backfilled after each
  std::uint64_t restarts = 0;      ///< runs that copied the whole log and let it restart
  std::uint64_t lastLogPages = 0;  ///< WAL size (pages) the last commit reported
};

/// Counts for `rkg stats` and the optimizer.
struct StoreStats {
  std::uint64_t quads = 0;
  std::uint64_t terms = 0;
  std::uint64_t namedGraphs = 0;
  std::uint64_t fileBytes = 0;
  /// Per predicate: (predicate id, quads, distinct subjects, distinct objects), from analyze().
  struct Predicate {
    TermId p;
    std::uint64_t quads, subjects, objects;
  };
  std::vector<Predicate> predicates;
};

namespace detail {
class Connection;
class ConnectionPool;
struct StatementSlot;
}  // namespace detail

/// Iterates the quads matching a pattern in the order of its index. Move-only.
class QuadCursor {
 public:
  QuadCursor() = default;
  QuadCursor(QuadCursor&&) noexcept;
  QuadCursor& operator=(QuadCursor&&) noexcept;
  ~QuadCursor();
  /// Fills `q` and returns true, or returns false at the end.
  bool next(Quad& q);
  IndexOrder order() const { return order_; }

 private:
  friend class Snapshot;
  detail::StatementSlot* slot_ = nullptr;
  IndexOrder order_ = IndexOrder::SPOG;
  bool done_ = true;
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
  /// The number of matching quads, counting at most `cap` (cheap for small caps).
  std::uint64_t count(const QuadPattern& pattern, std::uint64_t cap = UINT64_MAX) const;
  /// Named graphs that exist (hold quads or were created), in id order.
  std::vector<TermId> namedGraphs() const;
  bool graphExists(TermId g) const;
  StoreStats stats() const;
  /// SQLite's PRAGMA integrity_check: "ok", or the problems found.
  std::string integrityCheck() const;

 protected:
  explicit Snapshot(detail::Connection* c) : conn_(c) {}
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
  void commit();
  void rollback();

 private:
  friend class QuadStore;
  friend class BulkLoader;
  WriteTxn(std::shared_ptr<detail::ConnectionPool> pool);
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

 private:
  std::shared_ptr<detail::ConnectionPool> pool_;
};

}  // namespace rkg::storage
