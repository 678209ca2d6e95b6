// SPDX-License-Identifier: MIT
// BulkLoader: cached term encoding, buffered quads inserted in per-index sorted runs.
#include "storage/bulk_loader.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <random>
#include <string_view>
#include <thread>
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
constexpr size_t kChunkQuads = size_t{1} << 16;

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
    detail::appendTermKey(key, t, tag);
    if (auto it = cache.find(std::string_view(key)); it != cache.end()) return it->second;
    std::string k = key;  // intern may reuse `key` recursively for the datatype
    TermId id = storeHadTerms ? txn.intern(t) : fresh(t, tag, k);
    cache.emplace(std::move(k), id);
    return id;
  }

  /// A term first seen in this load of an empty store, inserted by the database thread.
  struct NewTerm {
    TermId id, dt;
    std::int64_t hash;
    std::string lex, lang;
  };
  struct Chunk {
    std::vector<NewTerm> terms;
    std::vector<Quad> quads;
    std::vector<TermId> graphs;
  };
  Chunk pending;  // filled by the parsing thread in the pipelined path

  TermId fresh(const TermView& t, IdTag tag, const std::string& k) {
    TermId dt = 0;
    if (tag == IdTag::TypedLiteral) dt = encode(TermView{TermKind::Iri, t.datatype, {}, {}});
    TermId id = (static_cast<TermId>(conn->nextSeq++) << 3) | static_cast<TermId>(tag);
    pending.terms.push_back(
        {id, dt, detail::termHash(k), std::string(t.value), std::string(t.lang)});
    return id;
  }

  void insertTerms(std::vector<NewTerm>& terms) {
    for (const NewTerm& t : terms) conn->insertTermRow(t.id, t.hash, t.lex, t.dt, t.lang);
    terms.clear();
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

  void insertQuads(std::vector<Quad>& batch) {
    std::sort(batch.begin(), batch.end(), [](const Quad& a, const Quad& b) {
      return std::tie(a.s, a.p, a.o, a.g) < std::tie(b.s, b.p, b.o, b.g);
    });
    auto& st = conn->insertQuad;
    sqlite3* db = conn->db.get();
    conn->changedAll = true;  // for the hot cache: too many predicates to list
    const Quad* prev = nullptr;
    for (const Quad& q : batch) {
      if (prev && *prev == q) continue;
      prev = &q;
      detail::Connection::bindQuad(st, q);
      st.run();
      if (sqlite3_changes(db) == 0) continue;
      ++result.added;
      if (conn->delta) txn.noteInserted(q);
    }
    batch.clear();
  }

  void insertGraphs(std::vector<TermId>& gs) {
    std::sort(gs.begin(), gs.end());
    gs.erase(std::unique(gs.begin(), gs.end()), gs.end());
    for (TermId g : gs) txn.createGraph(g);
    gs.clear();
  }

  /// Writes one chunk of the pipelined path (database thread).
  void consume(Chunk& c) {
    dropIndexesIfEmpty();
    insertTerms(c.terms);
    insertQuads(c.quads);
    insertGraphs(c.graphs);
  }

  /// Writes what the single-threaded path buffered.
  void flush() {
    if (quads.empty() && graphs.empty()) return;
    insertQuads(quads);
    insertGraphs(graphs);
  }

  template <typename ParseFn>
  void run(const LoadOptions& options, ParseFn&& parse) {
    const bool pipelined = !storeHadTerms;
    std::vector<Quad>& out = pipelined ? pending.quads : quads;
    std::vector<TermId>& outGraphs = pipelined ? pending.graphs : graphs;
    std::optional<TermId> forced;
    if (options.graph)
      forced = options.graph->value.empty() ? kDefaultGraph : encode(options.graph->view());
    if (forced && *forced != kDefaultGraph) outGraphs.push_back(*forced);

    // Pipelined path (empty store): this thread parses and encodes without touching SQLite,
    // the database thread inserts chunk by chunk. Otherwise encoding needs dictionary
    // look-ups on the writer connection, so everything runs here.
    std::mutex m;
    std::condition_variable cv;
    std::deque<Chunk> queue;
    bool parsingDone = false, dbFailed = false;
    std::exception_ptr dbError;
    std::thread dbThread;
    if (pipelined) {
      dbThread = std::thread([&] {
        for (;;) {
          Chunk c;
          {
            std::unique_lock lock(m);
            cv.wait(lock, [&] { return !queue.empty() || parsingDone; });
            if (queue.empty()) return;
            c = std::move(queue.front());
            queue.pop_front();
          }
          cv.notify_all();
          try {
            consume(c);
          } catch (...) {
            std::lock_guard lock(m);
            dbError = std::current_exception();
            dbFailed = true;
            queue.clear();
            return;
          }
        }
      });
    }
    auto handOver = [&] {
      std::unique_lock lock(m);
      cv.wait(lock, [&] { return queue.size() < 4 || dbFailed; });
      if (dbFailed) throw StorageError("the database thread failed");
      queue.push_back(std::move(pending));
      pending = Chunk{};
      lock.unlock();
      cv.notify_all();
    };

    TermId lastGraph = kDefaultGraph;
    std::uint64_t n = 0;
    auto sink = [&](const TermView& s, const TermView& p, const TermView& o, const TermView& g) {
      Quad q{encode(s), encode(p), encode(o), kDefaultGraph};
      if (forced) {
        q.g = *forced;
      } else if (!g.value.empty()) {
        q.g = encode(g);
        if (q.g != lastGraph) outGraphs.push_back(q.g), lastGraph = q.g;
      }
      out.push_back(q);
      if (pipelined ? out.size() >= kChunkQuads : out.size() >= kFlushQuads) {
        if (pipelined)
          handOver();
        else
          flush();
      }
      if (++n % 100000 == 0 && options.progress) options.progress(result.statements + n);
    };
    std::exception_ptr parseError;
    try {
      parse(sink);
      if (pipelined) handOver();
    } catch (...) {
      parseError = std::current_exception();
    }
    if (pipelined) {
      {
        std::lock_guard lock(m);
        parsingDone = true;
      }
      cv.notify_all();
      dbThread.join();
      if (dbError) std::rethrow_exception(dbError);
    }
    if (parseError) std::rethrow_exception(parseError);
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
