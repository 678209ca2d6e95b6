// SPDX-License-Identifier: MIT
// One SQLite connection with its prepared statements and term caches, and the pool of them.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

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
  Stmt begin, beginImmediate, commit, rollback, touch;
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

 private:
  bool writer_;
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
  Checkpointer(ConnectionPool& pool, const StoreOptions& options);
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
  const int threshold_, restartPages_, hardLimit_;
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
};

}  // namespace rkg::storage::detail
