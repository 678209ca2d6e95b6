// SPDX-License-Identifier: MIT
// BulkLoader: cached term encoding, buffered quads inserted in per-index sorted runs.
#include "storage/bulk_loader.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "storage/detail/connection.h"

namespace rkg::storage {

namespace {

struct StringHash {
  using is_transparent = void;
  size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

constexpr size_t kFlushQuads = size_t{4} << 20;

std::string uniqueBlankPrefix() {
  std::random_device rd;
  std::uint64_t r = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  static const char* digits = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::string p = "b";
  for (int i = 0; i < 10; ++i) p += digits[(r >> (i * 5)) % 36];
  return p + "_";
}

}  // namespace

struct BulkLoader::Impl {
  WriteTxn& txn;
  detail::Connection* conn;
  bool storeHadTerms = false;
  std::unordered_map<std::string, TermId, StringHash, std::equal_to<>> cache;
  std::vector<Quad> quads;
  std::vector<TermId> graphs;
  std::string key;
  LoadResult result;

  Impl(WriteTxn& t, detail::Connection* c) : txn(t), conn(c) {
    detail::Stmt st(conn->db.get(), "SELECT EXISTS(SELECT 1 FROM terms)");
    storeHadTerms = st.step() && st.int64(0) != 0;
    cache.reserve(1 << 16);
  }

  TermId encode(const TermView& t) {
    if (auto id = inlineId(t)) return *id;
    IdTag tag = dictionaryTag(t);
    key.clear();
    key += static_cast<char>('0' + static_cast<int>(tag));
    key += t.value;
    if (t.kind == TermKind::Literal) {
      key += '\x01';
      if (!t.lang.empty())
        key += t.lang;
      else if (tag == IdTag::TypedLiteral)
        key += t.datatype;
    }
    if (auto it = cache.find(std::string_view(key)); it != cache.end()) return it->second;
    std::string k = key;  // intern may reuse `key` recursively for the datatype
    TermId id = storeHadTerms ? txn.intern(t) : fresh(t, tag, k);
    cache.emplace(std::move(k), id);
    return id;
  }

  TermId fresh(const TermView& t, IdTag tag, const std::string& k) {
    TermId dt = 0;
    if (tag == IdTag::TypedLiteral) dt = encode(TermView{TermKind::Iri, t.datatype, {}, {}});
    TermId id = (static_cast<TermId>(conn->nextSeq++) << 3) | static_cast<TermId>(tag);
    auto& st = conn->insertTerm;
    st.bind(1, toSql(id));
    st.bind(2, detail::termHash(k));
    st.bind(3, t.value);
    st.bind(4, toSql(dt));
    st.bind(5, t.lang);
    st.run();
    return id;
  }

  // Secondary indexes of an empty store are dropped for the load and rebuilt at the end:
  // SQLite builds an index from sorted keys much faster than it maintains it row by row.
  bool indexesDropped = false;

  void dropIndexesIfEmpty() {
    if (indexesDropped) return;
    {
      detail::Stmt st(conn->db.get(), "SELECT EXISTS(SELECT 1 FROM quads)");
      if (st.step() && st.int64(0) != 0) return;
    }
    for (const char* ix : {"q_posg", "q_ospg", "q_gspo"})
      conn->db.exec(std::string("DROP INDEX IF EXISTS ") + ix);
    indexesDropped = true;
  }

  void createIndexes() {
    if (!indexesDropped) return;
    for (const char* sql :
         {"CREATE INDEX q_posg ON quads(p, o, s, g)", "CREATE INDEX q_ospg ON quads(o, s, p, g)",
          "CREATE INDEX q_gspo ON quads(g, s, p, o)"}) {
      auto t0 = std::chrono::steady_clock::now();
      conn->db.exec(sql);
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      if (std::getenv("RKG_LOAD_TRACE"))
        std::fprintf(stderr, "%s: maxrss %ld MiB %.2f s\n", sql, ru.ru_maxrss / 1024,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    indexesDropped = false;
  }

  void flush() {
    if (quads.empty()) return;
    dropIndexesIfEmpty();
    std::sort(quads.begin(), quads.end(), [](const Quad& a, const Quad& b) {
      return std::tie(a.s, a.p, a.o, a.g) < std::tie(b.s, b.p, b.o, b.g);
    });
    auto& st = conn->insertQuad;
    sqlite3_stmt* h = st.get();
    sqlite3* db = conn->db.get();
    const Quad* prev = nullptr;
    for (const Quad& q : quads) {
      if (prev && *prev == q) continue;
      prev = &q;
      sqlite3_bind_int64(h, 1, toSql(q.s));
      sqlite3_bind_int64(h, 2, toSql(q.p));
      sqlite3_bind_int64(h, 3, toSql(q.o));
      sqlite3_bind_int64(h, 4, toSql(q.g));
      int rc = sqlite3_step(h);
      sqlite3_reset(h);
      if (rc != SQLITE_DONE) detail::check(db, rc, "bulk insert");
      result.added += static_cast<std::uint64_t>(sqlite3_changes(db));
    }
    quads.clear();
    std::sort(graphs.begin(), graphs.end());
    graphs.erase(std::unique(graphs.begin(), graphs.end()), graphs.end());
    for (TermId g : graphs) txn.createGraph(g);
    graphs.clear();
  }

  template <typename ParseFn>
  void run(const LoadOptions& options, ParseFn&& parse) {
    std::optional<TermId> forced;
    if (options.graph)
      forced = options.graph->value.empty() ? kDefaultGraph : encode(options.graph->view());
    if (forced && *forced != kDefaultGraph) graphs.push_back(*forced);
    TermId lastGraph = kDefaultGraph;
    std::uint64_t n = 0;
    auto sink = [&](const TermView& s, const TermView& p, const TermView& o, const TermView& g) {
      Quad q{encode(s), encode(p), encode(o), kDefaultGraph};
      if (forced) {
        q.g = *forced;
      } else if (!g.value.empty()) {
        q.g = encode(g);
        if (q.g != lastGraph) graphs.push_back(q.g), lastGraph = q.g;
      }
      quads.push_back(q);
      if (quads.size() >= kFlushQuads) flush();
      if (++n % 100000 == 0 && options.progress) options.progress(result.statements + n);
    };
    parse(sink);
    result.statements += n;
  }
};

BulkLoader::BulkLoader(WriteTxn& txn) : impl_(std::make_unique<Impl>(txn, txn.conn_)) {}
BulkLoader::~BulkLoader() = default;

void BulkLoader::load(const std::string& path, const LoadOptions& options) {
  auto syntax = options.syntax ? options.syntax : syntaxFromExtension(path);
  if (!syntax) throw SyntaxError("cannot tell the syntax of " + path + " (use --format)", 0, 0);
  std::string base = options.baseIri;
  if (base.empty() && path != "-")
    base = "file://" + std::filesystem::absolute(path).lexically_normal().string();
  ParseOptions po{*syntax, base, uniqueBlankPrefix()};
  impl_->run(options, [&](auto& sink) { parseFile(path, po, sink); });
}

void BulkLoader::loadString(std::string_view text, const LoadOptions& options) {
  ParseOptions po{options.syntax.value_or(RdfSyntax::Turtle), options.baseIri, uniqueBlankPrefix()};
  impl_->run(options, [&](auto& sink) { parseString(text, po, sink); });
}

LoadResult BulkLoader::finish() {
  auto t0 = std::chrono::steady_clock::now();
  {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    if (std::getenv("RKG_LOAD_TRACE"))
      std::fprintf(stderr, "parsed: maxrss %ld MiB\n", ru.ru_maxrss / 1024);
  }
  impl_->flush();
  impl_->createIndexes();
  auto t1 = std::chrono::steady_clock::now();
  impl_->txn.analyze();
  auto t2 = std::chrono::steady_clock::now();
  if (std::getenv("RKG_LOAD_TRACE"))
    std::fprintf(stderr, "flush %.2f s, analyze %.2f s\n",
                 std::chrono::duration<double>(t1 - t0).count(),
                 std::chrono::duration<double>(t2 - t1).count());
  return impl_->result;
}

}  // namespace rkg::storage
