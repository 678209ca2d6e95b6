// SPDX-License-Identifier: MIT
// One SQLite connection: the schema, prepared statements and the dictionary.
#include "storage/detail/connection.h"

#include <xxhash.h>

#include "storage/detail/scan.h"
#include "storage/detail/wal_vfs.h"

namespace rkg::storage::detail {

namespace {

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
INSERT OR IGNORE INTO meta VALUES('schema_version', 1);  -- kStoreFormat
INSERT OR IGNORE INTO meta VALUES('data_version', 0);
)sql";

/// Refuses a file written in a format this build does not know, before anything touches it.
void checkFormat(sqlite3* h, const std::string& path) {
  sqlite3_stmt* st = nullptr;
  // No meta table: a new file (the schema is created next), or a reader racing its writer.
  if (sqlite3_prepare_v2(h, "SELECT value FROM meta WHERE key='schema_version'", -1, &st,
                         nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    return;
  }
  const int rc = sqlite3_step(st);
  const std::int64_t format = rc == SQLITE_ROW ? sqlite3_column_int64(st, 0) : kStoreFormat;
  sqlite3_finalize(st);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) check(h, rc, "reading the store format of " + path);
  if (format != kStoreFormat)
    throw StorageError(path + ": store format " + std::to_string(format) +
                       (format > kStoreFormat ? " is newer than" : " is not") +
                       " the one this rkg reads (format " + std::to_string(kStoreFormat) +
                       "); the file was left as it is: open it with the rkg that wrote it (rkg "
                       "backup there, or a dump to N-Quads loaded here)");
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
  checkFormat(db.get(), path);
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
    bumpVersion = Stmt(h, "UPDATE meta SET value=value+1 WHERE key='data_version' RETURNING value");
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

}  // namespace rkg::storage::detail
