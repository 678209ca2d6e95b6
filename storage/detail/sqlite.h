// SPDX-License-Identifier: MIT
// Thin RAII wrappers over the SQLite C API; every return code is checked in one place.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "storage/error.h"

namespace rkg::storage::detail {

/// Throws StorageError with sqlite3_errmsg when `rc` is not one of the accepted codes
/// (SQLITE_OK, SQLITE_ROW, SQLITE_DONE). Every SQLite return code is checked through it.
void check(sqlite3* db, int rc, std::string_view what);
/// The StorageError check() throws: "what: " and sqlite3_errmsg (sqlite3_errstr without `db`).
StorageError failure(sqlite3* db, int rc, std::string_view what);

/// The process-wide SQLite settings, applied once before SQLite initializes (every connection
/// and the VFS shim call it first): no memory statistics, whose one global mutex every
/// sqlite3_malloc takes — a query thread at SCHED_IDLE preempted while holding it stalls the
/// writer for milliseconds.
void configureLibrary();

class Stmt {
 public:
  Stmt() = default;
  Stmt(sqlite3* db, std::string_view sql);
  ~Stmt();
  Stmt(Stmt&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }
  Stmt& operator=(Stmt&& o) noexcept;
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  void bind(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void bind(int i, std::string_view v) {
    sqlite3_bind_text(stmt_, i, v.data() ? v.data() : "", static_cast<int>(v.size()),
                      SQLITE_STATIC);
  }
  /// Steps once: true while a row is available, false when done. Throws on error.
  bool step();
  /// Runs to completion (for statements without rows).
  void run() {
    while (step()) {
    }
    reset();
  }
  void reset() { sqlite3_reset(stmt_); }
  std::int64_t int64(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::string_view text(int col) const {
    auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string_view(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
             : std::string_view();
  }
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

/// An open connection; closes on destruction.
class Db {
 public:
  /// `vfs`: a registered VFS name, or null for the default.
  Db(const std::string& path, bool readOnly, const char* vfs = nullptr);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  void exec(std::string_view sql);
  sqlite3* get() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace rkg::storage::detail
