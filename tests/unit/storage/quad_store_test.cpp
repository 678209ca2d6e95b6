// SPDX-License-Identifier: MIT
// The quad store: dictionary, scans by every combination of bound positions, graphs,
// transactions and snapshot isolation.
#include "storage/quad_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <random>
#include <thread>

#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::shapePattern;
using rkg::storage::testing::TempDb;

namespace {

Term ex(const std::string& local) { return Term::iri("http://example.org/" + local); }

}  // namespace

TEST(QuadStore, InternLookupDecodeRoundTrip) {
  TempDb db;
  QuadStore store(db.path());
  std::vector<Term> terms = {ex("a"),
                             Term::blank("b1"),
                             Term::literal("plain"),
                             Term::langLiteral("chat", "fr"),
                             Term::literal("chat", "http://example.org/dt"),
                             Term::literal("01", vocab::kXsdInteger),
                             Term::literal("1", vocab::kXsdInteger),
                             Term::literal("2024-03-01T08:00:00.5Z", vocab::kXsdDateTime),
                             Term::literal("1.50", vocab::kXsdDecimal),
                             Term::literal(""),
                             Term::literal("\xC3\xA9t\xC3\xA9")};
  std::vector<TermId> ids;
  {
    WriteTxn w = store.write();
    for (const auto& t : terms) ids.push_back(w.intern(t));
    for (size_t i = 0; i < terms.size(); ++i) EXPECT_EQ(w.intern(terms[i]), ids[i]);
    w.commit();
  }
  // All ids distinct: "01" and "1" are different terms, "chat"@fr and "chat"^^dt too.
  auto sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
  ReadTxn r = store.read();
  for (size_t i = 0; i < terms.size(); ++i) {
    EXPECT_EQ(r.decode(ids[i]), terms[i]) << toNTriples(terms[i]);
    EXPECT_EQ(r.lookup(terms[i]), ids[i]) << toNTriples(terms[i]);
  }
  EXPECT_FALSE(r.lookup(ex("never-stored")));
  EXPECT_FALSE(r.lookup(Term::langLiteral("chat", "de")));
  EXPECT_TRUE(isInlineId(*r.lookup(Term::literal("1", vocab::kXsdInteger))));
  EXPECT_FALSE(isInlineId(*r.lookup(Term::literal("01", vocab::kXsdInteger))));
  EXPECT_THROW(r.decode(TermId{999999} << 3), StorageError);
}

TEST(QuadStore, ScansMatchABruteForceFilterForEveryPattern) {
  TempDb db;
  QuadStore store(db.path());
  std::mt19937 rng(7);
  std::vector<Quad> all;
  std::vector<TermId> subjects, preds, objects, graphs{kDefaultGraph};
  {
    WriteTxn w = store.write();
    for (int i = 0; i < 12; ++i) subjects.push_back(w.intern(ex("s" + std::to_string(i))));
    for (int i = 0; i < 4; ++i) preds.push_back(w.intern(ex("p" + std::to_string(i))));
    for (int i = 0; i < 6; ++i) objects.push_back(w.intern(Term::literal("o" + std::to_string(i))));
    for (int i = 0; i < 6; ++i)
      objects.push_back(
          *inlineId(Term::literal(std::to_string(i * 10 - 20), vocab::kXsdInteger).view()));
    for (int i = 0; i < 3; ++i) graphs.push_back(w.intern(ex("g" + std::to_string(i))));
    for (int i = 0; i < 600; ++i) {
      Quad q{subjects[rng() % subjects.size()], preds[rng() % preds.size()],
             objects[rng() % objects.size()], graphs[rng() % graphs.size()]};
      bool added = w.insert(q);
      bool known = std::find(all.begin(), all.end(), q) != all.end();
      EXPECT_EQ(added, !known);
      if (added) all.push_back(q);
    }
    w.commit();
  }
  ReadTxn r = store.read();
  auto range = integerIdRange(-10, 10);
  for (unsigned mask = 0; mask < 64; ++mask) {
    const Quad& probe = all[mask % all.size()];
    const QuadPattern pat = shapePattern(mask, probe, range);
    std::vector<Quad> want;
    for (const Quad& q : all) {
      if ((pat.s && q.s != *pat.s) || (pat.p && q.p != *pat.p) || (pat.o && q.o != *pat.o) ||
          (pat.g && q.g != *pat.g))
        continue;
      if (!pat.g && pat.namedGraphsOnly && q.g == kDefaultGraph) continue;
      if (pat.objectRange && !pat.o &&
          (toSql(q.o) < toSql(range.first) || toSql(q.o) > toSql(range.second)))
        continue;
      want.push_back(q);
    }
    std::vector<Quad> got;
    QuadCursor c = r.scan(pat);
    Quad q;
    while (c.next(q)) got.push_back(q);
    // Results come in the order of the chosen index.
    auto key = [&](const Quad& x) {
      switch (c.order()) {
        case IndexOrder::SPOG:
          return std::array<std::int64_t, 4>{toSql(x.s), toSql(x.p), toSql(x.o), toSql(x.g)};
        case IndexOrder::POSG:
          return std::array<std::int64_t, 4>{toSql(x.p), toSql(x.o), toSql(x.s), toSql(x.g)};
        case IndexOrder::OSPG:
          return std::array<std::int64_t, 4>{toSql(x.o), toSql(x.s), toSql(x.p), toSql(x.g)};
        default:
          return std::array<std::int64_t, 4>{toSql(x.g), toSql(x.s), toSql(x.p), toSql(x.o)};
      }
    };
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end(),
                               [&](const Quad& a, const Quad& b) { return key(a) < key(b); }))
        << "mask " << mask;
    auto byKey = [&](const Quad& a, const Quad& b) { return key(a) < key(b); };
    std::sort(want.begin(), want.end(), byKey);
    EXPECT_EQ(got, want) << "mask " << mask;
    EXPECT_EQ(r.count(pat), want.size()) << "mask " << mask;
    EXPECT_EQ(r.count(pat, 3), std::min<std::uint64_t>(3, want.size())) << "mask " << mask;
  }
}

TEST(QuadStore, NestedScansOfTheSameShape) {
  TempDb db;
  QuadStore store(db.path());
  TermId p;
  {
    WriteTxn w = store.write();
    p = w.intern(ex("p"));
    for (int i = 0; i < 5; ++i)
      w.insert({w.intern(ex("s" + std::to_string(i))), p, p, kDefaultGraph});
    w.commit();
  }
  ReadTxn r = store.read();
  QuadPattern pat;
  pat.p = p;
  int pairs = 0;
  QuadCursor outer = r.scan(pat);
  Quad a, b;
  while (outer.next(a)) {
    QuadCursor inner = r.scan(pat);
    while (inner.next(b)) ++pairs;
  }
  EXPECT_EQ(pairs, 25);
}

TEST(QuadStore, GraphsCreateClearDrop) {
  TempDb db;
  QuadStore store(db.path());
  WriteTxn w = store.write();
  TermId g1 = w.intern(ex("g1")), g2 = w.intern(ex("g2")), s = w.intern(ex("s"));
  EXPECT_TRUE(w.createGraph(g1));
  EXPECT_FALSE(w.createGraph(g1));
  EXPECT_EQ(w.namedGraphs(), std::vector<TermId>{g1});
  w.insert({s, s, s, g2});
  w.insert({s, s, g1, g2});
  w.insert({s, s, s, kDefaultGraph});
  EXPECT_TRUE(w.graphExists(g2));
  EXPECT_EQ(w.namedGraphs().size(), 2u);
  EXPECT_EQ(w.clearGraph(g2, false), 2u);
  EXPECT_TRUE(w.graphExists(g2));  // CLEAR keeps the (now empty) graph
  EXPECT_EQ(w.clearGraph(g2, true), 0u);
  EXPECT_FALSE(w.graphExists(g2));
  EXPECT_EQ(w.count({}), 1u);
  EXPECT_TRUE(w.erase({s, s, s, kDefaultGraph}));
  EXPECT_FALSE(w.erase({s, s, s, kDefaultGraph}));
  w.commit();
}

TEST(QuadStore, ReaderSnapshotIgnoresUncommittedAndLaterCommits) {
  TempDb db;
  QuadStore store(db.path());
  TermId s;
  {
    WriteTxn w = store.write();
    s = w.intern(ex("s"));
    w.insert({s, s, s, kDefaultGraph});
    w.commit();
  }
  ReadTxn before = store.read();
  EXPECT_EQ(before.count({}), 1u);
  std::thread writer([&] {
    WriteTxn w = store.write();
    TermId o = w.intern(ex("o"));
    w.insert({s, s, o, kDefaultGraph});
    // Uncommitted: a reader opened now must not see it, and must not wait.
    {
      ReadTxn during = store.read();
      EXPECT_EQ(during.count({}), 1u);
      EXPECT_FALSE(during.lookup(ex("o")));
    }
    w.commit();
  });
  writer.join();
  EXPECT_EQ(before.count({}), 1u);  // committed after `before` began: still invisible
  EXPECT_FALSE(before.lookup(ex("o")));
  ReadTxn after = store.read();
  EXPECT_EQ(after.count({}), 2u);
  EXPECT_TRUE(after.lookup(ex("o")));
}

TEST(QuadStore, RollbackDiscardsQuadsAndTerms) {
  TempDb db;
  QuadStore store(db.path());
  TermId rolledBack;
  {
    WriteTxn w = store.write();
    rolledBack = w.intern(ex("temp"));
    w.insert({rolledBack, rolledBack, rolledBack, kDefaultGraph});
    // destroyed without commit
  }
  {
    WriteTxn w = store.write();
    EXPECT_EQ(w.count({}), 0u);
    EXPECT_FALSE(w.lookup(ex("temp")));
    TermId other = w.intern(ex("other"));
    EXPECT_EQ(w.decode(other), ex("other"));  // an id reused after rollback decodes right
    w.commit();
  }
  EXPECT_EQ(store.read().count({}), 0u);
}

TEST(QuadStore, DataSurvivesReopen) {
  TempDb db;
  {
    QuadStore store(db.path());
    WriteTxn w = store.write();
    TermId s = w.intern(ex("s")), g = w.intern(ex("g"));
    w.insert({s, s, w.intern(Term::literal("v")), g});
    w.commit();
  }
  StoreOptions ro;
  ro.readOnly = true;
  QuadStore store(db.path(), ro);
  ReadTxn r = store.read();
  EXPECT_EQ(r.count({}), 1u);
  EXPECT_EQ(r.namedGraphs().size(), 1u);
  EXPECT_TRUE(r.lookup(Term::literal("v")));
  EXPECT_THROW(store.write(), StorageError);
}

TEST(QuadStore, AFileOfAnotherFormatIsRefusedAndLeftAsItIs) {
  TempDb db;
  {
    QuadStore store(db.path());
    WriteTxn w = store.write();
    w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o")), kDefaultGraph});
    w.commit();
  }
  auto setFormat = [&](int format) {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(db.path().c_str(), &h), SQLITE_OK);
    const std::string sql =
        "UPDATE meta SET value=" + std::to_string(format) + " WHERE key='schema_version'";
    EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(h);
  };
  setFormat(kStoreFormat + 1);
  for (bool readOnly : {false, true}) {
    StoreOptions o;
    o.readOnly = readOnly;
    try {
      QuadStore store(db.path(), o);
      if (readOnly) store.read();
      FAIL() << "opened a format-" << kStoreFormat + 1 << " file";
    } catch (const StorageError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("store format " + std::to_string(kStoreFormat + 1) + " is newer"),
                std::string::npos)
          << m;
      EXPECT_NE(m.find("left as it is"), std::string::npos) << m;
    }
  }
  setFormat(kStoreFormat);  // the file was not changed: it opens as before
  QuadStore store(db.path());
  ReadTxn r = store.read();
  EXPECT_EQ(r.count(QuadPattern{}), 1u);
  EXPECT_EQ(r.integrityCheck(), "ok");
}
