// SPDX-License-Identifier: MIT
// Commit observers: the SQL handle they get, the delta recorder and their registration.
#include "storage/commit_observer.h"

#include <sqlite3.h>

#include <algorithm>
#include <tuple>

#include "storage/detail/connection.h"
#include "storage/detail/connection_pool.h"
#include "storage/detail/delta.h"
#include "storage/detail/sqlite.h"

namespace rkg::storage {

// ---------------------------------------------------------------- SqlStatement

SqlStatement::SqlStatement(void* db, std::string_view sql) : db_(db) {
  auto* h = static_cast<sqlite3*>(db);
  detail::check(h,
                sqlite3_prepare_v3(h, sql.data(), static_cast<int>(sql.size()),
                                   SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr),
                sql);
}

SqlStatement& SqlStatement::operator=(SqlStatement&& o) noexcept {
  if (this != &o) {
    sqlite3_finalize(stmt_);
    db_ = o.db_;
    stmt_ = o.stmt_;
    o.stmt_ = nullptr;
  }
  return *this;
}

SqlStatement::~SqlStatement() { sqlite3_finalize(stmt_); }

SqlStatement& SqlStatement::bind(int i, std::int64_t v) {
  detail::check(static_cast<sqlite3*>(db_), sqlite3_bind_int64(stmt_, i, v), "bind");
  return *this;
}

SqlStatement& SqlStatement::bind(int i, std::string_view v) {
  detail::check(static_cast<sqlite3*>(db_),
                sqlite3_bind_text(stmt_, i, v.data() ? v.data() : "", static_cast<int>(v.size()),
                                  SQLITE_TRANSIENT),
                "bind");
  return *this;
}

SqlStatement& SqlStatement::bindNull(int i) {
  detail::check(static_cast<sqlite3*>(db_), sqlite3_bind_null(stmt_, i), "bind");
  return *this;
}

bool SqlStatement::step() {
  int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  sqlite3_reset(stmt_);
  throw detail::failure(static_cast<sqlite3*>(db_), rc, sqlite3_sql(stmt_));
}

void SqlStatement::run() {
  while (step()) {
  }
  reset();
}

void SqlStatement::reset() { sqlite3_reset(stmt_); }

std::int64_t SqlStatement::int64(int col) const { return sqlite3_column_int64(stmt_, col); }

double SqlStatement::real(int col) const { return sqlite3_column_double(stmt_, col); }

std::string_view SqlStatement::text(int col) const {
  auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  return p ? std::string_view(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string_view();
}

bool SqlStatement::isNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

int SqlStatement::columns() const { return sqlite3_column_count(stmt_); }

// ---------------------------------------------------------------- CommitContext

void CommitContext::exec(std::string_view sql) { txn_.conn_->db.exec(sql); }

SqlStatement& CommitContext::statement(std::string_view sql) { return txn_.statement(sql); }

// ---------------------------------------------------------------- the connection's statements

namespace detail {

SqlStatement& Connection::userStatement(std::string_view sql) {
  auto it = userStatements_.find(std::string(sql));
  if (it == userStatements_.end())
    it = userStatements_
             .emplace(std::string(sql), std::make_unique<SqlStatement>(
                                            SqlStatement(static_cast<void*>(db.get()), sql)))
             .first;
  return *it->second;
}

void Connection::resetUserStatements() {
  for (auto& [sql, st] : userStatements_) st->reset();
}

// ---------------------------------------------------------------- DeltaRecorder

void DeltaRecorder::cleared(TermId g, bool drop) {
  std::erase_if(added_, [g](const Quad& q) { return q.g == g; });
  std::erase_if(removed_, [g](const Quad& q) { return q.g == g; });
  if (std::find(cleared_.begin(), cleared_.end(), g) == cleared_.end()) cleared_.push_back(g);
  if (drop && std::find(dropped_.begin(), dropped_.end(), g) == dropped_.end())
    dropped_.push_back(g);
}

namespace {

// unordered_set::clear() zeroes every bucket: after a bulk load's part a tick would pay for
// 64k of them.
void release(std::unordered_set<Quad, QuadHash>& set) {
  if (set.bucket_count() > 256)
    set = std::unordered_set<Quad, QuadHash>();
  else if (!set.empty())
    set.clear();
}

}  // namespace

Delta DeltaRecorder::take(bool last) {
  Delta d;
  auto sorted = [](std::unordered_set<Quad, QuadHash>& set) {
    std::vector<Quad> v(set.begin(), set.end());
    std::sort(v.begin(), v.end(), [](const Quad& a, const Quad& b) {
      return std::tie(a.g, a.s, a.p, a.o) < std::tie(b.g, b.s, b.p, b.o);
    });
    release(set);
    return v;
  };
  d.added = sorted(added_);
  d.removed = sorted(removed_);
  d.clearedGraphs = std::move(cleared_);
  d.droppedGraphs = std::move(dropped_);
  cleared_.clear();
  dropped_.clear();
  d.last = last;
  return d;
}

void DeltaRecorder::clear() {
  release(added_);
  release(removed_);
  cleared_.clear();
  dropped_.clear();
  reported = false;
}

}  // namespace detail

// ---------------------------------------------------------------- registration

void QuadStore::addCommitObserver(std::shared_ptr<CommitObserver> observer) {
  if (!observer) throw StorageError("addCommitObserver: no observer");
  WriteTxn txn = write();
  CommitContext ctx(txn);
  observer->onAttach(ctx);
  // Under the writer lock: only write transactions read the list.
  auto& list = pool_->observers;
  list.push_back(observer);
  try {
    txn.commit();
  } catch (...) {
    list.pop_back();
    throw;
  }
}

void QuadStore::removeCommitObserver(const std::shared_ptr<CommitObserver>& observer) {
  WriteTxn txn = write();  // the writer lock
  auto& list = pool_->observers;
  list.erase(std::remove(list.begin(), list.end(), observer), list.end());
}

}  // namespace rkg::storage
