// SPDX-License-Identifier: MIT
// Data versions and the hot-range cache: snapshots name the data they see; scans served from
// in-memory arrays return exactly what SQLite returns, in the same order, for their version
// only.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>
#include <thread>

#include "storage/bulk_loader.h"
#include "storage/commit_observer.h"
#include "storage/quad_store.h"
#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::shapePattern;
using rkg::storage::testing::TempDb;

namespace {

Term ex(const std::string& local) { return Term::iri("http://example.org/" + local); }

std::vector<Quad> scanAll(const Snapshot& s, const QuadPattern& p) {
  std::vector<Quad> out;
  QuadCursor c = s.scan(p);
  Quad q;
  while (c.next(q)) out.push_back(q);
  return out;
}

// Options that build an array as soon as a predicate is scanned once.
StoreOptions eager() {
  StoreOptions o;
  o.hotCacheMinDemand = 1;
  return o;
}

StoreOptions noCache() {
  StoreOptions o;
  o.hotCacheBytes = 0;
  return o;
}

// Every pattern shape over the same random data.
struct RandomData {
  std::vector<Quad> all;
  std::vector<TermId> preds;
};

RandomData fill(QuadStore& store) {
  RandomData d;
  std::mt19937 rng(11);
  std::vector<TermId> subjects, objects, graphs{kDefaultGraph};
  WriteTxn w = store.write();
  for (int i = 0; i < 10; ++i) subjects.push_back(w.intern(ex("s" + std::to_string(i))));
  for (int i = 0; i < 3; ++i) d.preds.push_back(w.intern(ex("p" + std::to_string(i))));
  for (int i = 0; i < 5; ++i) objects.push_back(w.intern(Term::literal("o" + std::to_string(i))));
  for (int i = 0; i < 5; ++i)
    objects.push_back(
        *inlineId(Term::literal(std::to_string(i * 10 - 20), vocab::kXsdInteger).view()));
  for (int i = 0; i < 3; ++i) graphs.push_back(w.intern(ex("g" + std::to_string(i))));
  for (int i = 0; i < 500; ++i) {
    Quad q{subjects[rng() % subjects.size()], d.preds[rng() % d.preds.size()],
           objects[rng() % objects.size()], graphs[rng() % graphs.size()]};
    if (w.insert(q)) d.all.push_back(q);
  }
  w.commit();
  return d;
}

}  // namespace

TEST(DataVersion, ChangesWithEveryCommitThatWritesAndOnlyThen) {
  TempDb db;
  QuadStore store(db.path());
  auto v0 = store.read().dataVersion();
  ASSERT_TRUE(v0);
  TermId s;
  {
    WriteTxn w = store.write();
    EXPECT_FALSE(w.dataVersion());  // uncommitted writes are no version
    s = w.intern(ex("s"));
    w.insert({s, s, s, kDefaultGraph});
    w.commit();
  }
  auto v1 = store.read().dataVersion();
  ASSERT_TRUE(v1);
  EXPECT_NE(*v1, *v0);
  {
    WriteTxn w = store.write();
    EXPECT_FALSE(w.insert({s, s, s, kDefaultGraph}));  // already there: nothing changes
    w.commit();
  }
  EXPECT_EQ(store.read().dataVersion(), v1);
  {
    WriteTxn w = store.write();
    w.insert({s, s, w.intern(ex("rolled-back")), kDefaultGraph});
  }
  EXPECT_EQ(store.read().dataVersion(), v1);
  ReadTxn before = store.read();
  {
    WriteTxn w = store.write();
    EXPECT_TRUE(w.erase({s, s, s, kDefaultGraph}));
    w.commit();
  }
  EXPECT_EQ(before.dataVersion(), v1);  // the snapshot keeps the version it sees
  auto v2 = store.read().dataVersion();
  EXPECT_NE(v2, v1);
  {
    WriteTxn w = store.write();
    BulkLoader loader(w);
    LoadOptions lo;
    lo.syntax = RdfSyntax::NTriples;
    loader.loadString("<http://example.org/a> <http://example.org/b> \"c\" .\n", lo);
    loader.finish();
    w.commit();
  }
  EXPECT_NE(store.read().dataVersion(), v2);
}

TEST(DataVersion, SurvivesReopen) {
  TempDb db;
  std::optional<std::uint64_t> v;
  {
    QuadStore store(db.path());
    WriteTxn w = store.write();
    TermId s = w.intern(ex("s"));
    w.insert({s, s, s, kDefaultGraph});
    w.commit();
    v = store.read().dataVersion();
  }
  QuadStore store(db.path());
  EXPECT_EQ(store.read().dataVersion(), v);
}

TEST(HotCache, ScansFromMemoryEqualSqliteScansForEveryPattern) {
  TempDb a, b;
  QuadStore hot(a.path(), eager()), cold(b.path(), noCache());
  RandomData d = fill(hot);
  fill(cold);  // same seed, same ids
  auto range = integerIdRange(-10, 10);
  // Two rounds: the first builds the arrays (its scans may still come from SQLite).
  for (int round = 0; round < 2; ++round) {
    ReadTxn rh = hot.read(), rc = cold.read();
    for (unsigned mask = 0; mask < 64; ++mask) {
      for (std::size_t k = 0; k < 3; ++k) {
        const Quad& probe = d.all[(mask * 7 + k * 13) % d.all.size()];
        const QuadPattern pat = shapePattern(mask, probe, range);
        QuadCursor ch = rh.scan(pat), cc = rc.scan(pat);
        EXPECT_EQ(ch.order(), cc.order());
        EXPECT_EQ(scanAll(rh, pat), scanAll(rc, pat)) << "mask " << mask << " round " << round;
        EXPECT_EQ(rh.count(pat), rc.count(pat)) << "mask " << mask;
        EXPECT_EQ(rh.count(pat, 2), rc.count(pat, 2)) << "mask " << mask;
      }
    }
  }
  HotCacheStats st = hot.hotCacheStats();
  EXPECT_EQ(st.runs, 6u);  // three predicates in both orders
  EXPECT_EQ(st.builds, 6u);
  EXPECT_GT(st.bytes, d.all.size() * 2 * 3 * sizeof(TermId) - 1);
  EXPECT_EQ(cold.hotCacheStats().runs, 0u);
}

TEST(HotCache, BuiltOnceScansCostHalfOfWhatThePredicateHolds) {
  TempDb db;
  StoreOptions o;
  o.hotCacheMinDemand = 1;
  QuadStore store(db.path(), o);
  TermId p;
  std::vector<TermId> objects;
  {
    WriteTxn w = store.write();
    p = w.intern(ex("p"));
    for (int i = 0; i < 10; ++i) objects.push_back(w.intern(ex("o" + std::to_string(i))));
    for (int i = 0; i < 100; ++i)
      w.insert({w.intern(ex("s" + std::to_string(i))), p, objects[i % 10], kDefaultGraph});
    w.analyze();  // the statistics say: 100 quads
    w.commit();
  }
  EXPECT_EQ(store.hotCacheStats().runs, 0u);  // nothing at start-up
  QuadPattern pat;
  pat.p = p;
  pat.o = objects[0];
  // Each transaction reads 10 quads through one probe: 13 units, reported when it ends. The
  // array is due at 50 units (half the predicate), so the fifth transaction builds it.
  for (int i = 0; i < 4; ++i) {
    ReadTxn r = store.read();
    EXPECT_EQ(scanAll(r, pat).size(), 10u);
    EXPECT_EQ(store.hotCacheStats().runs, 0u) << i;
  }
  ReadTxn r = store.read();
  QuadCursor c = r.scan(pat);
  EXPECT_TRUE(c.inMemory());
  EXPECT_EQ(store.hotCacheStats().runs, 1u);
  EXPECT_EQ(scanAll(r, pat).size(), 10u);
}

// A store written by small transactions only (SPARQL updates into the default graph) has no
// per-predicate statistics, and a query without the union default graph scans (p, g=0):
// that shape reads the (s, o, g) array once its demand is met (4,803 units a scan, the
// 16,384-unit minimum passed during the fourth).
TEST(HotCache, DefaultGraphScansOfAPredicateGetAnArrayWithoutStatistics) {
  TempDb db;
  QuadStore store(db.path());
  TermId p = 0;
  for (int batch = 0; batch < 48; ++batch) {
    WriteTxn w = store.write();
    p = w.intern(ex("p"));
    for (int i = 0; i < 100; ++i)
      w.insert({w.intern(ex("s" + std::to_string(batch * 100 + i))), p,
                w.intern(Term::literal(std::to_string(i))), kDefaultGraph});
    w.commit();
  }
  QuadPattern pat;
  pat.p = p;
  pat.g = kDefaultGraph;
  std::vector<Quad> first;
  for (int i = 0; i < 8; ++i) {
    ReadTxn r = store.read();
    std::vector<Quad> got = scanAll(r, pat);
    EXPECT_EQ(got.size(), 4800u) << i;
    if (i == 0) first = got;
    EXPECT_EQ(got, first) << i;  // memory and SQLite give the same quads in the same order
  }
  EXPECT_EQ(store.hotCacheStats().builds, 1u);
  ReadTxn r = store.read();
  EXPECT_TRUE(r.inMemory(pat));
  EXPECT_TRUE(r.scan(pat).inMemory());
}

// One graph's quads of a predicate come from the array only when that graph holds at least
// 1/16 of it; a small graph keeps SQLite's seek. Both agree with a store without arrays.
TEST(HotCache, OneGraphScansUseTheArrayOnlyForALargeShareOfIt) {
  TempDb a, b;
  QuadStore hot(a.path(), eager()), cold(b.path(), noCache());
  TermId p = 0, big = 0, small = 0;
  for (QuadStore* store : {&hot, &cold}) {
    WriteTxn w = store->write();
    p = w.intern(ex("p"));
    big = w.intern(ex("big"));
    small = w.intern(ex("small"));
    for (int i = 0; i < 1600; ++i)
      w.insert({w.intern(ex("s" + std::to_string(i % 400))), p,
                w.intern(ex("o" + std::to_string(i))), big});
    for (int i = 0; i < 50; ++i)
      w.insert(
          {w.intern(ex("s" + std::to_string(i))), p, w.intern(ex("x" + std::to_string(i))), small});
    w.commit();
  }
  QuadPattern all, inBig, inSmall;
  all.p = inBig.p = inSmall.p = p;
  inBig.g = big;
  inSmall.g = small;
  {
    ReadTxn r = hot.read();
    scanAll(r, all);
    scanAll(r, inBig);  // demand for the (s, o, g) array
  }
  ReadTxn rh = hot.read(), rc = cold.read();
  EXPECT_TRUE(rh.scan(inBig).inMemory());  // built by this first scan (the demand was met)
  EXPECT_FALSE(rh.scan(inSmall).inMemory());
  EXPECT_TRUE(rh.inMemory(inBig));
  EXPECT_FALSE(rh.inMemory(inSmall));
  for (const QuadPattern& pat : {inBig, inSmall}) {
    EXPECT_EQ(scanAll(rh, pat), scanAll(rc, pat));
    EXPECT_EQ(rh.count(pat), rc.count(pat));
    EXPECT_EQ(rh.count(pat, 7), rc.count(pat, 7));
  }
  EXPECT_EQ(scanAll(rh, inBig).size(), 1600u);
  EXPECT_EQ(scanAll(rh, inSmall).size(), 50u);
  // A cursor reused from the large graph to the small one leaves memory, and comes back.
  QuadCursor c = rh.scan(inBig);
  rh.rescan(c, inSmall);
  EXPECT_FALSE(c.inMemory());
  rh.rescan(c, inBig);
  EXPECT_TRUE(c.inMemory());
}

TEST(HotCache, WritesMoveSnapshotsOffTheOldArraysButOldSnapshotsKeepTheirData) {
  TempDb db;
  QuadStore store(db.path(), eager());
  TermId p, s1, s2, o;
  {
    WriteTxn w = store.write();
    p = w.intern(ex("p"));
    s1 = w.intern(ex("s1"));
    s2 = w.intern(ex("s2"));
    o = w.intern(ex("o"));
    w.insert({s1, p, o, kDefaultGraph});
    w.commit();
  }
  QuadPattern pat;
  pat.p = p;
  {
    ReadTxn r = store.read();
    scanAll(r, pat);  // demand, reported at the end
  }
  ReadTxn before = store.read();
  EXPECT_EQ(scanAll(before, pat).size(), 1u);  // built and served from memory
  ASSERT_EQ(store.hotCacheStats().runs, 1u);
  const auto oldVersion = store.hotCacheStats().version;
  {
    WriteTxn w = store.write();
    w.insert({s2, p, o, kDefaultGraph});
    w.commit();
  }
  {
    ReadTxn r = store.read();
    EXPECT_EQ(scanAll(r, pat).size(), 2u);  // a write between two queries changes the answer
    EXPECT_EQ(r.count(pat), 2u);
  }
  {
    ReadTxn r = store.read();
    EXPECT_EQ(scanAll(r, pat).size(), 2u);  // now from the new version's array
    HotCacheStats st = store.hotCacheStats();
    EXPECT_NE(st.version, oldVersion);
    EXPECT_EQ(st.runs, 1u);
    EXPECT_EQ(st.dropped, 1u);  // its predicate changed: that array went, not all of them
    EXPECT_EQ(st.resets, 0u);
  }
  // The snapshot opened before the write still sees one quad, from memory or from SQLite.
  EXPECT_EQ(scanAll(before, pat).size(), 1u);
  EXPECT_EQ(before.count(pat), 1u);
  pat.s = s2;
  EXPECT_TRUE(scanAll(before, pat).empty());
}

namespace {

struct TwoPredicates {
  TermId p, q, s1, s2, o;
};

TwoPredicates twoPredicates(QuadStore& store) {
  TwoPredicates t;
  WriteTxn w = store.write();
  t.p = w.intern(ex("p"));
  t.q = w.intern(ex("q"));
  t.s1 = w.intern(ex("s1"));
  t.s2 = w.intern(ex("s2"));
  t.o = w.intern(ex("o"));
  for (int i = 0; i < 20; ++i) {
    TermId s = w.intern(ex("s" + std::to_string(i)));
    w.insert({s, t.p, t.o, kDefaultGraph});
    w.insert({s, t.q, t.o, kDefaultGraph});
  }
  w.commit();
  return t;
}

QuadPattern byPredicate(TermId p) {
  QuadPattern pat;
  pat.p = p;
  return pat;
}

void buildArray(QuadStore& store, TermId p) {
  {
    ReadTxn r = store.read();
    scanAll(r, byPredicate(p));  // demand
  }
  ReadTxn r = store.read();
  scanAll(r, byPredicate(p));  // built
  ASSERT_TRUE(r.inMemory(byPredicate(p)));
}

}  // namespace

TEST(HotCache, ArraysOfUnchangedPredicatesSurviveCommits) {
  TempDb db;
  QuadStore store(db.path(), eager());
  TwoPredicates t = twoPredicates(store);
  buildArray(store, t.p);
  const std::uint64_t builds = store.hotCacheStats().builds;
  for (int i = 0; i < 5; ++i) {  // commits that change q only
    WriteTxn w = store.write();
    w.insert({w.intern(ex("n" + std::to_string(i))), t.q, t.o, kDefaultGraph});
    w.commit();
  }
  {
    ReadTxn r = store.read();
    EXPECT_TRUE(r.inMemory(byPredicate(t.p)));  // before any scan: kept, not rebuilt
    EXPECT_EQ(scanAll(r, byPredicate(t.p)).size(), 20u);
    EXPECT_EQ(scanAll(r, byPredicate(t.q)).size(), 25u);
    HotCacheStats st = store.hotCacheStats();
    EXPECT_EQ(st.version, *r.dataVersion());
    EXPECT_GE(st.carried, 1u);
    EXPECT_EQ(st.resets, 0u);
    EXPECT_GE(st.builds, builds);
  }
  // A commit that changes p: new snapshots do not get the old array, and see the new quad.
  {
    WriteTxn w = store.write();
    EXPECT_TRUE(w.erase({t.s1, t.p, t.o, kDefaultGraph}));
    w.commit();
  }
  ReadTxn r = store.read();
  EXPECT_FALSE(r.inMemory(byPredicate(t.p)));
  EXPECT_EQ(scanAll(r, byPredicate(t.p)).size(), 19u);
  EXPECT_EQ(r.count(byPredicate(t.p)), 19u);
}

TEST(HotCache, OlderSnapshotsUseArraysOfPredicatesUnchangedSinceTheirVersion) {
  TempDb db;
  QuadStore store(db.path(), eager());
  TwoPredicates t = twoPredicates(store);
  ReadTxn old = store.read();  // version V1, no arrays yet
  {
    WriteTxn w = store.write();
    w.insert({t.s2, t.q, w.intern(ex("o2")), kDefaultGraph});  // changes q only
    w.commit();
  }
  buildArray(store, t.p);  // at V2
  buildArray(store, t.q);
  // p did not change since V1: the array built at V2 holds V1's quads of p too.
  EXPECT_TRUE(old.inMemory(byPredicate(t.p)));
  EXPECT_EQ(scanAll(old, byPredicate(t.p)).size(), 20u);
  // q did: the old snapshot reads it from SQLite, as it was.
  EXPECT_FALSE(old.inMemory(byPredicate(t.q)));
  EXPECT_EQ(scanAll(old, byPredicate(t.q)).size(), 20u);
  EXPECT_EQ(old.count(byPredicate(t.q)), 20u);
}

TEST(HotCache, ClearsAndBulkLoadsAndOtherProcessesDropEveryArray) {
  TempDb db;
  QuadStore store(db.path(), eager());
  TwoPredicates t = twoPredicates(store);
  TermId g = 0;
  {
    WriteTxn w = store.write();
    g = w.intern(ex("g"));
    w.insert({t.s1, w.intern(ex("r")), t.o, g});
    w.commit();
  }
  buildArray(store, t.p);
  {
    WriteTxn w = store.write();
    w.clearGraph(g, true);
    w.commit();
  }
  EXPECT_FALSE(store.read().inMemory(byPredicate(t.p)));
  EXPECT_EQ(store.hotCacheStats().dropped, 1u);

  buildArray(store, t.p);
  {
    // Another QuadStore on the file (another process): its commits are not announced.
    QuadStore other(db.path(), eager());
    WriteTxn w = other.write();
    w.insert({w.intern(ex("new")), t.p, t.o, kDefaultGraph});
    w.commit();
  }
  {
    ReadTxn r = store.read();
    EXPECT_FALSE(r.inMemory(byPredicate(t.p)));
    EXPECT_EQ(scanAll(r, byPredicate(t.p)).size(), 21u);
    EXPECT_EQ(r.count(byPredicate(t.p)), 21u);
  }
  EXPECT_EQ(store.hotCacheStats().resets, 1u);
  // And after it, this store's own commits keep arrays again only from a version it saw.
  buildArray(store, t.p);
  {
    WriteTxn w = store.write();
    w.insert({t.s2, t.q, w.intern(ex("o9")), kDefaultGraph});
    w.commit();
  }
  EXPECT_TRUE(store.read().inMemory(byPredicate(t.p)));
}

TEST(HotCache, RefusesArraysBeyondItsMemoryCap) {
  TempDb db;
  StoreOptions o = eager();
  o.hotCacheBytes = 100 * 3 * sizeof(TermId);  // room for one 100-quad array, not two
  QuadStore store(db.path(), o);
  TermId p, q;
  {
    WriteTxn w = store.write();
    p = w.intern(ex("p"));
    q = w.intern(ex("q"));
    for (int i = 0; i < 90; ++i) {
      TermId s = w.intern(ex("s" + std::to_string(i)));
      w.insert({s, p, s, 0});
      w.insert({s, q, s, 0});
    }
    w.commit();
  }
  QuadPattern pp, pq;
  pp.p = p;
  pq.p = q;
  for (int i = 0; i < 3; ++i) {
    ReadTxn r = store.read();
    EXPECT_EQ(scanAll(r, pp).size(), 90u);
    EXPECT_EQ(scanAll(r, pq).size(), 90u);
  }
  HotCacheStats st = store.hotCacheStats();
  EXPECT_EQ(st.runs, 1u);
  EXPECT_EQ(st.refused, 1u);
  EXPECT_LE(st.bytes, o.hotCacheBytes);
}

TEST(HotCache, WriteTransactionsNeverUseTheArrays) {
  TempDb db;
  QuadStore store(db.path(), eager());
  TermId p, s, o2;
  {
    WriteTxn w = store.write();
    p = w.intern(ex("p"));
    s = w.intern(ex("s"));
    w.insert({s, p, s, kDefaultGraph});
    w.commit();
  }
  QuadPattern pat;
  pat.p = p;
  for (int i = 0; i < 2; ++i) {
    ReadTxn r = store.read();
    scanAll(r, pat);
  }
  ASSERT_EQ(store.hotCacheStats().runs, 1u);
  WriteTxn w = store.write();
  o2 = w.intern(ex("o2"));
  w.insert({s, p, o2, kDefaultGraph});
  EXPECT_EQ(scanAll(w, pat).size(), 2u);  // sees its own write
  EXPECT_EQ(w.count(pat), 2u);
  w.rollback();
}

TEST(HotCache, RescanFindsWhatAFreshScanFindsInAnyKeyOrder) {
  TempDb db;
  QuadStore store(db.path(), eager());
  RandomData d = fill(store);
  for (int i = 0; i < 2; ++i) {  // the first transaction reports demand, the second builds
    ReadTxn r = store.read();
    for (TermId p : d.preds) {
      QuadPattern pat;
      pat.p = p;
      pat.s = d.all[0].s;
      scanAll(r, pat);
      pat.s.reset();
      scanAll(r, pat);
    }
  }
  ReadTxn r = store.read();
  std::vector<Quad> probes = d.all;
  std::sort(probes.begin(), probes.end(),
            [](const Quad& a, const Quad& b) { return toSql(a.s) < toSql(b.s); });
  std::vector<Quad> shuffled = probes;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
  for (const auto* order : {&probes, &shuffled}) {
    QuadCursor bySubject, byObject;
    for (const Quad& x : *order) {
      QuadPattern ps;
      ps.p = x.p;
      ps.s = x.s;
      r.rescan(bySubject, ps);
      EXPECT_TRUE(bySubject.inMemory());
      std::vector<Quad> got;
      Quad q;
      while (bySubject.next(q)) got.push_back(q);
      EXPECT_EQ(got, scanAll(r, ps));
      QuadPattern po;
      po.p = x.p;
      po.o = x.o;
      po.namedGraphsOnly = true;
      r.rescan(byObject, po);
      got.clear();
      while (byObject.next(q)) got.push_back(q);
      EXPECT_EQ(got, scanAll(r, po));
    }
  }
  QuadPattern shape;
  shape.p = d.preds[0];
  shape.s = 1;
  EXPECT_TRUE(r.inMemory(shape));
  shape.s.reset();
  shape.g = 1;
  EXPECT_FALSE(r.inMemory(shape));  // one graph of a predicate: SQLite's GSPO seek
}

TEST(HotCache, ConcurrentReadersAndAWriterSeeConsistentSnapshots) {
  TempDb db;
  QuadStore store(db.path(), eager());
  TermId p;
  {
    WriteTxn w = store.write();
    p = w.intern(ex("p"));
    for (int i = 0; i < 50; ++i) w.insert({w.intern(ex("s" + std::to_string(i))), p, p, 0});
    w.commit();
  }
  std::atomic<bool> stop{false};
  std::atomic<int> bad{0}, scans{0};
  std::vector<std::thread> readers;
  for (int t = 0; t < 3; ++t)
    readers.emplace_back([&] {
      std::size_t last = 0;
      while (!stop) {
        ReadTxn r = store.read();
        QuadPattern all;
        all.p = p;
        const std::size_t n = scanAll(r, all).size();
        // Within a snapshot memory and SQLite agree; across snapshots the data only grows.
        QuadPattern one = all;
        one.o = p;
        if (n != r.count(all) || n != scanAll(r, one).size() || n < last) ++bad;
        last = n;
        ++scans;
      }
    });
  for (int i = 0; i < 40; ++i) {
    WriteTxn w = store.write();
    w.insert({w.intern(ex("new" + std::to_string(i))), p, p, 0});
    w.commit();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  stop = true;
  for (auto& t : readers) t.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(scans.load(), 40);
  ReadTxn r = store.read();
  QuadPattern all;
  all.p = p;
  EXPECT_EQ(scanAll(r, all).size(), 90u);
  EXPECT_GE(store.hotCacheStats().builds, 1u);
}

TEST(HotCache, ArraysKeptAcrossConcurrentCommitsAgreeWithSqlite) {
  TempDb db;
  QuadStore store(db.path(), eager());
  TwoPredicates t = twoPredicates(store);
  std::atomic<bool> stop{false};
  std::atomic<int> bad{0}, scans{0}, fromMemory{0};
  std::vector<std::thread> readers;
  for (int k = 0; k < 3; ++k)
    readers.emplace_back([&] {
      while (!stop) {
        ReadTxn r = store.read();
        for (TermId p : {t.p, t.q}) {
          const bool mem = r.inMemory(byPredicate(p));
          const std::size_t n = scanAll(r, byPredicate(p)).size();
          auto& st = r.statement("SELECT count(*) FROM quads WHERE p=?1");
          st.bind(1, static_cast<std::int64_t>(p));
          const std::int64_t sql = st.step() ? st.int64(0) : -1;
          st.reset();
          if (static_cast<std::int64_t>(n) != sql) ++bad;
          if (mem) ++fromMemory;
        }
        ++scans;
      }
    });
  for (int i = 0; i < 60; ++i) {  // q changes every commit, p every fourth
    WriteTxn w = store.write();
    TermId s = w.intern(ex("c" + std::to_string(i)));
    w.insert({s, t.q, t.o, kDefaultGraph});
    if (i % 4 == 0) w.insert({s, t.p, t.o, kDefaultGraph});
    w.commit();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  stop = true;
  for (auto& r : readers) r.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(scans.load(), 20);
  EXPECT_GT(fromMemory.load(), 0);
  EXPECT_GT(store.hotCacheStats().carried, 0u);
}
