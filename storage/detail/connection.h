// SPDX-License-Identifier: MIT
// One SQLite connection: the schema, its prepared statements, the dictionary (term <-> id with
// its caches) and its view of the hot-range cache.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "storage/commit_observer.h"
#include "storage/detail/delta.h"
#include "storage/detail/hot_cache.h"
#include "storage/detail/sqlite.h"
#include "storage/quad_store.h"

namespace rkg::storage::detail {

/// A prepared scan statement that a cursor borrows from its connection.
struct StatementSlot {
  Stmt stmt;
  bool busy = false;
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

  // ---- commit observers (writer; commit_observer.cpp)
  /// The transaction's delta while someone observes commits; null (nothing recorded) else.
  DeltaRecorder* delta = nullptr;
  DeltaRecorder recorder;
  /// Predicates whose quads this write transaction changed (for the hot cache), or all.
  std::vector<TermId> changedPredicates;
  bool changedAll = false;
  void noteChanged(TermId p) {
    if (changedAll) return;
    for (TermId x : changedPredicates)
      if (x == p) return;
    if (changedPredicates.size() >= 64) {
      changedAll = true;
      changedPredicates.clear();
    } else {
      changedPredicates.push_back(p);
    }
  }
  /// Other modules' SQL on this connection (Snapshot::statement), prepared once.
  SqlStatement& userStatement(std::string_view sql);
  /// Resets them at the end of a transaction (none may keep it open).
  void resetUserStatements();
  bool hasUserStatements() const { return !userStatements_.empty(); }

  // ---- read transactions: the data version seen and the hot arrays usable for it
  // (hot_cache.cpp).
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
  std::vector<std::shared_ptr<const HotView>> heldViews_;  // replaced ones, until endRead
  /// hot_'s array for `key` if it holds this snapshot's data.
  const HotRun* usable(std::uint64_t key) const;
  std::uint64_t hotEpoch_ = 0;
  std::unordered_map<unsigned, std::vector<std::unique_ptr<StatementSlot>>> scans_;
  std::unordered_map<TermId, Term> decodeCache_;
  std::unordered_map<std::string, TermId> lookupCache_;
  std::unordered_map<std::string, std::unique_ptr<SqlStatement>> userStatements_;
};

}  // namespace rkg::storage::detail
