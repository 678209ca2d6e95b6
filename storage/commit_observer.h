// SPDX-License-Identifier: MIT
// Commit observers: other modules' own SQLite tables written in the same transaction as a
// change to the quads (an outbox of deltas, a full-text index), seeing exactly that change.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "storage/quad_store.h"

struct sqlite3_stmt;

namespace rkg::storage {

namespace detail {
class Connection;
}

/// A prepared SQL statement on one of the store's connections. Move-only. Parameters count
/// from 1, columns from 0 (as in SQLite).
class SqlStatement {
 public:
  SqlStatement() = default;
  SqlStatement(SqlStatement&& o) noexcept : stmt_(o.stmt_) { o.stmt_ = nullptr; }
  SqlStatement& operator=(SqlStatement&& o) noexcept;
  SqlStatement(const SqlStatement&) = delete;
  SqlStatement& operator=(const SqlStatement&) = delete;
  ~SqlStatement();

  SqlStatement& bind(int i, std::int64_t v);
  /// The text is copied (it may die before step()).
  SqlStatement& bind(int i, std::string_view v);
  SqlStatement& bindNull(int i);
  /// Steps once: true while a row is available, false when done. Throws StorageError.
  bool step();
  /// Steps to the end (statements without rows), then reset().
  void run();
  /// Ready to run again (bindings stay until rebound).
  void reset();
  std::int64_t int64(int col) const;
  double real(int col) const;
  std::string_view text(int col) const;
  bool isNull(int col) const;
  int columns() const;

 private:
  friend class detail::Connection;
  SqlStatement(void* db, std::string_view sql);
  void* db_ = nullptr;  // sqlite3*
  sqlite3_stmt* stmt_ = nullptr;
};

/// What a write transaction changed, as term ids (resolve them with CommitContext::decode).
/// Net changes: a quad inserted and erased again inside the transaction is in neither list.
/// Applying a delta to the store as it was before it gives the store after it: first every
/// quad of `clearedGraphs` goes, then `removed`, then `added` comes in.
struct Delta {
  /// Quads that were not in the store and are now (in the order first inserted).
  std::vector<Quad> added;
  /// Quads that were in the store and are not now (not those of a cleared graph).
  std::vector<Quad> removed;
  /// Graphs every quad of which was removed (SPARQL CLEAR, DROP, MOVE's and COPY's target,
  /// Graph Store PUT/DELETE; kDefaultGraph for the default graph) without listing them.
  std::vector<TermId> clearedGraphs;
  /// Named graphs forgotten (DROP): a subset of clearedGraphs.
  std::vector<TermId> droppedGraphs;
  /// A large transaction (a bulk load) is reported in parts of at most ~64k quads, each on
  /// top of the ones before; false on every part but the last, which comes right before
  /// COMMIT (and may be empty when an earlier part was reported).
  bool last = true;
  bool empty() const {
    return added.empty() && removed.empty() && clearedGraphs.empty() && droppedGraphs.empty();
  }
};

/// An observer's view of the committing transaction on the writer connection: the quads and
/// terms as this transaction leaves them, and SQL on the same connection and transaction.
class CommitContext {
 public:
  /// The term of an id (terms added by this transaction included).
  Term decode(TermId id) const { return txn_.decode(id); }
  std::optional<TermId> lookup(const TermView& t) const { return txn_.lookup(t); }
  /// Reads of the data as this transaction leaves it.
  const Snapshot& snapshot() const { return txn_; }
  /// Runs SQL without results (one or more statements: DDL, INSERT, ...).
  void exec(std::string_view sql);
  /// A statement prepared once per connection (cached by its text): bind, step, reset.
  /// It is reset when the transaction ends.
  SqlStatement& statement(std::string_view sql);

 private:
  friend class WriteTxn;
  friend class QuadStore;
  explicit CommitContext(WriteTxn& txn) : txn_(txn) {}
  WriteTxn& txn_;
};

/// Told about every write transaction that changes quads, inside it, before COMMIT. An
/// exception thrown by either function rolls the whole transaction back and reaches the
/// committer (for WriterQueue: every write of that batch fails with it).
class CommitObserver {
 public:
  virtual ~CommitObserver() = default;
  /// Once, in its own write transaction, when registered: create the observer's tables here
  /// (CREATE ... IF NOT EXISTS). Throwing refuses the registration.
  virtual void onAttach(CommitContext&) {}
  /// With each part of each changing transaction's delta (never with an empty one, except a
  /// last part after earlier ones). Runs on the committing thread under the writer lock:
  /// keep it short, no other write transaction may be opened from it.
  virtual void onCommit(CommitContext& txn, const Delta& delta) = 0;
};

}  // namespace rkg::storage
