// SPDX-License-Identifier: MIT
// The outbox and the shipper (issue 16) against an upstream that is a second rkg store running
// the shipped SPARQL updates: commit order, failures and retries, replays of batches that were
// applied but not acknowledged (a crash between send and delete), restarts, the cap and its
// resyncs, 413s. Every test ends comparing the two stores as sets of quads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

#include "query/parse/parser.h"
#include "query/update/update.h"
#include "server/upstream/shipper.h"
#include "server/upstream/update_text.h"
#include "storage/outbox.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"
#include "tests/unit/storage/test_util.h"

namespace {

using namespace rkg;
using storage::Quad;
using storage::Term;
using storage::TermId;
using storage::WriteTxn;

using storage::testing::TempDb;

/// Every quad of a store as N-Quads text, blank nodes and graphs mapped as the shipper maps
/// them (so that a robot's store and the upstream compare as sets).
std::set<std::string> quadSet(storage::QuadStore& store, const server::upstream::TermMapping* map) {
  std::set<std::string> out;
  auto txn = store.read();
  auto cur = txn.scan(storage::QuadPattern{});
  Quad q;
  while (cur.next(q)) {
    std::string line;
    for (TermId id : {q.s, q.p, q.o}) {
      if (map)
        server::upstream::appendTerm(line, txn.decode(id), id, *map);
      else
        storage::appendNTriples(line, txn.decode(id).view());
      line += ' ';
    }
    if (map) {
      std::string g =
          server::upstream::graphName(q.g == storage::kDefaultGraph ? Term{} : txn.decode(q.g),
                                      q.g == storage::kDefaultGraph, *map);
      line += g;
    } else if (q.g != storage::kDefaultGraph) {
      storage::appendNTriples(line, txn.decode(q.g).view());
    }
    out.insert(line);
  }
  return out;
}

/// The upstream: a store that runs each update; failures on demand.
struct FakeUpstream {
  TempDb db;
  storage::QuadStore store{db.path()};
  std::mutex mu;
  int refuse = 0;            // the next N requests: no answer, nothing applied
  int applyThenFail = 0;     // the next N requests: applied, then answered 500
  std::size_t maxQuads = 0;  // more quads than this in one request: 413
  std::atomic<int> requests{0}, applied{0};
  std::string lastText;

  server::upstream::Post post() {
    return [this](const std::string& text) {
      std::lock_guard lock(mu);
      ++requests;
      lastText = text;
      server::upstream::PostResult r;
      if (refuse > 0) {
        --refuse;
        r.message = "connection refused";
        return r;
      }
      if (maxQuads > 0) {
        std::size_t n = 0;
        for (std::size_t i = text.find(" ."); i != std::string::npos; i = text.find(" .", i + 2))
          ++n;
        if (n > maxQuads) return server::upstream::PostResult{413, "too large"};
      }
      try {
        auto txn = store.write();
        query::update::execute(txn, query::parse::parseUpdate(text), {});
        txn.commit();
      } catch (const std::exception& e) {
        return server::upstream::PostResult{400, e.what()};
      }
      ++applied;
      if (applyThenFail > 0) {
        --applyThenFail;
        return server::upstream::PostResult{500, "applied, answer lost"};
      }
      return server::upstream::PostResult{204, ""};
    };
  }
};

/// A robot: its store with the outbox, the writer queue and a shipper to `up`.
struct Robot {
  Robot(const std::string& path, FakeUpstream& up, std::uint64_t maxBytes = 1 << 20,
        std::size_t batch = 1000)
      : store(path),
        writer(store, 64),
        outbox(std::make_shared<storage::Outbox>(storage::Outbox::Options{.maxBytes = maxBytes})) {
    store.addCommitObserver(outbox);
    server::upstream::ShipperOptions so;
    so.map.graphPrefix = "http://fleet.test/robot1/";
    so.maxRequestQuads = batch;
    so.poll = std::chrono::milliseconds(2);
    so.backoffMin = std::chrono::milliseconds(2);
    so.backoffMax = std::chrono::milliseconds(20);
    map = so.map;
    shipper = std::make_unique<server::upstream::Shipper>(store, writer, outbox, up.post(), so);
  }
  ~Robot() {
    shipper->stop();
    writer.stop();
  }
  void write(std::function<void(WriteTxn&)> f) { writer.submit(std::move(f)).get(); }
  storage::QuadStore store;
  storage::WriterQueue writer;
  std::shared_ptr<storage::Outbox> outbox;
  server::upstream::TermMapping map;
  std::unique_ptr<server::upstream::Shipper> shipper;
};

Quad quad(WriteTxn& t, const std::string& s, const std::string& p, const Term& o,
          const std::string& g) {
  return Quad{t.intern(Term::iri(s)), t.intern(Term::iri(p)), t.intern(o),
              g.empty() ? storage::kDefaultGraph : t.intern(Term::iri(g))};
}

/// A tick-like commit: `n` quads about event `i` in graph `g`.
void tick(Robot& r, int i, const std::string& g, int n = 5) {
  r.write([&](WriteTxn& t) {
    for (int k = 0; k < n; ++k)
      t.insert(quad(
          t, "http://ex/e" + std::to_string(i), "http://ex/p" + std::to_string(k),
          Term::literal(std::to_string(i * 100 + k), "http://www.w3.org/2001/XMLSchema#integer"),
          g));
  });
}

void expectSame(Robot& r, FakeUpstream& up) {
  ASSERT_TRUE(r.shipper->drain(std::chrono::seconds(20)));
  EXPECT_EQ(quadSet(r.store, &r.map), quadSet(up.store, nullptr));
}

TEST(Outbox, RecordsEachCommitInOrder) {
  TempDb db;
  storage::QuadStore store(db.path());
  auto outbox = std::make_shared<storage::Outbox>(storage::Outbox::Options{});
  store.addCommitObserver(outbox);
  Quad a, b;
  {
    auto t = store.write();
    a = quad(t, "http://ex/a", "http://ex/p", Term::literal("1"), "http://ex/g");
    b = quad(t, "http://ex/b", "http://ex/p", Term::literal("2"), "");
    t.insert(a);
    t.insert(b);
    t.commit();
  }
  {
    auto t = store.write();
    t.erase(a);
    t.commit();
  }
  {
    auto t = store.write();
    t.insert(a);
    t.clearGraph(storage::kDefaultGraph, false);
    t.commit();
  }
  {
    auto t = store.write();  // rolled back: nothing recorded
    t.insert(quad(t, "http://ex/c", "http://ex/p", Term::literal("3"), ""));
  }
  auto txn = store.read();
  auto rows = storage::Outbox::fetch(txn, 0, 100);
  ASSERT_EQ(rows.size(), 5u);
  using storage::OutboxOp;
  // Inside one commit the quads are a set (any order); commits keep theirs.
  EXPECT_EQ(rows[0].op, OutboxOp::Insert);
  EXPECT_EQ(rows[1].op, OutboxOp::Insert);
  EXPECT_TRUE((rows[0].quad == a && rows[1].quad == b) || (rows[0].quad == b && rows[1].quad == a));
  EXPECT_EQ(rows[2].op, OutboxOp::Delete);
  EXPECT_EQ(rows[2].quad, a);
  // The delta's order: the cleared graph first, then what was added.
  EXPECT_EQ(rows[3].op, OutboxOp::Clear);
  EXPECT_EQ(rows[3].quad.g, storage::kDefaultGraph);
  EXPECT_EQ(rows[4].op, OutboxOp::Insert);
  EXPECT_EQ(rows[4].quad, a);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GT(rows[i].seq, rows[i - 1].seq);
  const storage::OutboxCounts c = storage::Outbox::count(txn);
  EXPECT_EQ(c.rows, 5u);
  EXPECT_EQ(c.quads, 4u);
  EXPECT_EQ(c.graphOps, 1u);
}

TEST(Outbox, SequenceNumbersAreNeverReused) {
  TempDb db;
  storage::QuadStore store(db.path());
  auto outbox = std::make_shared<storage::Outbox>(storage::Outbox::Options{});
  store.addCommitObserver(outbox);
  auto insert = [&](const std::string& s) {
    auto t = store.write();
    t.insert(quad(t, s, "http://ex/p", Term::literal("x"), ""));
    t.commit();
  };
  insert("http://ex/a");
  std::int64_t first = 0;
  {
    auto t = store.read();
    first = storage::Outbox::fetch(t, 0, 10).at(0).seq;
  }
  {
    auto t = store.write();
    EXPECT_EQ(storage::Outbox::acknowledge(t, first), 1u);
    t.commit();
  }
  insert("http://ex/b");
  auto t = store.read();
  auto rows = storage::Outbox::fetch(t, 0, 10);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_GT(rows[0].seq, first);
}

TEST(UpdateText, GroupsRunsAndKeepsTheirOrder) {
  TempDb db;
  storage::QuadStore store(db.path());
  Quad a, b, c;
  TermId g;
  {
    auto t = store.write();
    a = quad(t, "http://ex/a", "http://ex/p", Term::literal("1"), "http://ex/g");
    b = quad(t, "http://ex/b", "http://ex/p", Term::blank("x"), "http://ex/g");
    c = quad(t, "http://ex/c", "http://ex/p", Term::langLiteral("hi", "en"), "");
    g = a.g;
    t.commit();
  }
  auto txn = store.read();
  server::upstream::TermMapping map;
  map.graphPrefix = "http://up/r1/";
  server::upstream::UpdateText text(map, [&](TermId id) { return txn.decode(id); });
  using storage::OutboxOp;
  text.add({1, 0, OutboxOp::Insert, a});
  text.add({2, 0, OutboxOp::Insert, b});
  text.add({3, 0, OutboxOp::Insert, c});
  text.add({4, 0, OutboxOp::Delete, a});
  text.add({5, 0, OutboxOp::Clear, Quad{0, 0, 0, g}});
  text.add({6, 0, OutboxOp::Insert, a});
  EXPECT_EQ(text.quads(), 5u);
  const std::string s = text.finish();
  EXPECT_EQ(
      s,
      "INSERT DATA { GRAPH <http://up/r1/http://ex/g> { <http://ex/a> <http://ex/p> \"1\" . "
      "<http://ex/b> <http://ex/p> <http://up/r1/.well-known/genid/" +
          [&] {
            char hex[24];
            std::snprintf(hex, sizeof hex, "%llx", static_cast<unsigned long long>(b.o));
            return std::string(hex);
          }() +
          "> . } GRAPH <http://up/r1/default> { <http://ex/c> <http://ex/p> \"hi\"@en . } } "
          ";\nDELETE DATA { GRAPH <http://up/r1/http://ex/g> { <http://ex/a> <http://ex/p> "
          "\"1\" . } } ;\nCLEAR SILENT GRAPH <http://up/r1/http://ex/g> ;\nINSERT DATA { "
          "GRAPH <http://up/r1/http://ex/g> { <http://ex/a> <http://ex/p> \"1\" . } }");
  // rkg's own parser takes it (the fake upstream below runs it).
  EXPECT_NO_THROW(query::parse::parseUpdate(s));
}

TEST(Shipper, ShipsEveryCommitAndEmptiesTheOutbox) {
  TempDb db;
  FakeUpstream up;
  Robot r(db.path(), up);
  r.shipper->start();
  for (int i = 0; i < 200; ++i) tick(r, i, "http://ex/history/task_1");
  r.write([&](WriteTxn& t) {
    t.erase(quad(t, "http://ex/e3", "http://ex/p1",
                 Term::literal("301", "http://www.w3.org/2001/XMLSchema#integer"),
                 "http://ex/history/task_1"));
    t.insert(quad(t, "http://ex/s", "http://ex/p", Term::blank("b1"), ""));
  });
  expectSame(r, up);
  EXPECT_EQ(quadSet(up.store, nullptr).size(), 200u * 5 - 1 + 1);
  const auto s = r.shipper->stats();
  EXPECT_EQ(s.sentQuads, 200u * 5 + 2);
  EXPECT_EQ(s.failedRequests, 0u);
  EXPECT_EQ(r.shipper->lagSeconds(), 0);
  auto txn = r.store.read();
  EXPECT_EQ(storage::Outbox::count(txn).rows, 0u);
}

TEST(Shipper, RetriesWhileTheUpstreamIsDownAndKeepsOrder) {
  TempDb db;
  FakeUpstream up;
  up.refuse = 8;
  Robot r(db.path(), up);
  r.shipper->start();
  const std::string g = "http://ex/history/task_2";
  // The same quad inserted, deleted and inserted again in three commits, then deleted: the
  // order of INSERT and DELETE decides what the upstream ends with.
  for (int round = 0; round < 3; ++round) {
    tick(r, 7, g, 3);
    r.write([&](WriteTxn& t) {
      t.erase(quad(t, "http://ex/e7", "http://ex/p0",
                   Term::literal("700", "http://www.w3.org/2001/XMLSchema#integer"), g));
    });
  }
  expectSame(r, up);
  EXPECT_GE(r.shipper->stats().failedRequests, 8u);
  EXPECT_EQ(quadSet(up.store, nullptr).size(), 2u);
}

TEST(Shipper, ReplaysOfAppliedButUnacknowledgedBatchesChangeNothing) {
  TempDb db;
  FakeUpstream up;
  up.applyThenFail = 5;  // each of the first five requests reaches the store, its answer fails
  Robot r(db.path(), up, 1 << 20, 7);
  r.shipper->start();
  const std::string g = "http://ex/history/task_3";
  for (int i = 0; i < 20; ++i) {
    tick(r, i, g, 3);
    if (i % 2 == 1)
      r.write([&](WriteTxn& t) {
        t.erase(quad(t, "http://ex/e" + std::to_string(i - 1), "http://ex/p2",
                     Term::literal(std::to_string((i - 1) * 100 + 2),
                                   "http://www.w3.org/2001/XMLSchema#integer"),
                     g));
      });
  }
  expectSame(r, up);
  EXPECT_GT(up.applied.load(), up.requests.load() - 5 - 1);
  EXPECT_EQ(quadSet(up.store, nullptr).size(), 20u * 3 - 10);
}

TEST(Shipper, RowsSentBeforeACrashAreSentAgainAfterTheRestart) {
  TempDb db;
  FakeUpstream up;
  {
    // Every request is applied but never acknowledged: the "crash" leaves all rows.
    up.applyThenFail = 1000000;
    Robot r(db.path(), up);
    r.shipper->start();
    for (int i = 0; i < 30; ++i) tick(r, i, "http://ex/history/task_4");
    r.write(
        [&](WriteTxn& t) { t.clearGraph(t.intern(Term::iri("http://ex/history/task_4")), true); });
    for (int i = 30; i < 40; ++i) tick(r, i, "http://ex/history/task_4");
    for (int k = 0; k < 500 && up.applied.load() < 3; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_GE(up.applied.load(), 3);
    auto txn = r.store.read();
    EXPECT_GT(storage::Outbox::count(txn).rows, 0u);
  }
  up.applyThenFail = 0;
  Robot r(db.path(), up);  // the restart: a new outbox observer and shipper on the same file
  r.shipper->start();
  expectSame(r, up);
  EXPECT_EQ(quadSet(up.store, nullptr).size(), 10u * 5);
}

TEST(Shipper, AFullOutboxResyncsTheGraphsThatChanged) {
  TempDb db;
  FakeUpstream up;
  up.refuse = 1000000;  // down while the outbox fills
  // 4096 bytes: 85 rows.
  Robot r(db.path(), up, 4096, 50);
  r.shipper->start();
  for (int i = 0; i < 40; ++i) tick(r, i, "http://ex/history/a");
  for (int i = 0; i < 40; ++i) tick(r, i, "http://ex/history/b");
  r.write([&](WriteTxn& t) { t.clearGraph(t.intern(Term::iri("http://ex/history/a")), true); });
  for (int i = 40; i < 50; ++i) tick(r, i, "http://ex/history/c");
  {
    auto txn = r.store.read();
    const storage::OutboxCounts c = storage::Outbox::count(txn);
    EXPECT_LE(c.rows, 85u + 3);
    EXPECT_GE(c.resyncs, 2u);
    EXPECT_TRUE(r.outbox->overflowed());
    EXPECT_NE(r.shipper->alarm(), "ok");
  }
  {
    std::lock_guard lock(up.mu);
    up.refuse = 0;
  }
  expectSame(r, up);
  EXPECT_GE(r.shipper->stats().resyncs, 2u);
  // a's quads were dropped while full: the resync removed them upstream too.
  EXPECT_EQ(quadSet(up.store, nullptr).size(), 40u * 5 + 10 * 5);
  for (int i = 50; i < 60; ++i) tick(r, i, "http://ex/history/a");
  expectSame(r, up);
  EXPECT_FALSE(r.outbox->overflowed());
}

TEST(Shipper, A413HalvesTheRequests) {
  TempDb db;
  FakeUpstream up;
  up.maxQuads = 60;
  Robot r(db.path(), up, 1 << 20, 1000);
  for (int i = 0; i < 100; ++i) tick(r, i, "http://ex/history/task_5");
  r.shipper->start();
  expectSame(r, up);
  EXPECT_GE(r.shipper->stats().failedRequests, 1u);
}

}  // namespace
