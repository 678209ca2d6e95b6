// SPDX-License-Identifier: MIT
// Commit observers: they see exactly the committed delta, write their own tables in the same
// transaction, and a throwing one rolls the transaction back.
#include "storage/commit_observer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>

#include "storage/bulk_loader.h"
#include "storage/detail/delta.h"
#include "storage/writer_queue.h"
#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::TempDb;

namespace {

Term ex(const std::string& local) { return Term::iri("http://example.org/" + local); }

/// Keeps every part it is told and writes one outbox row per added/removed quad.
struct Recorder : CommitObserver {
  std::vector<Delta> parts;
  std::vector<std::string> addedText;  // decoded on the writer connection
  bool throwNext = false;
  int attached = 0;
  void onAttach(CommitContext& txn) override {
    ++attached;
    txn.exec(
        "CREATE TABLE IF NOT EXISTS outbox(op TEXT, s INTEGER, p INTEGER, o INTEGER, g INTEGER)");
  }
  void onCommit(CommitContext& txn, const Delta& d) override {
    parts.push_back(d);
    auto& ins = txn.statement("INSERT INTO outbox VALUES(?1, ?2, ?3, ?4, ?5)");
    auto row = [&](const char* op, const Quad& q) {
      ins.bind(1, std::string_view(op))
          .bind(2, static_cast<std::int64_t>(q.s))
          .bind(3, static_cast<std::int64_t>(q.p))
          .bind(4, static_cast<std::int64_t>(q.o))
          .bind(5, static_cast<std::int64_t>(q.g));
      ins.run();
    };
    for (const Quad& q : d.added) {
      row("+", q);
      addedText.push_back(toNTriples(txn.decode(q.o)));
    }
    for (const Quad& q : d.removed) row("-", q);
    for (TermId g : d.clearedGraphs) row("clear", Quad{0, 0, 0, g});
    if (throwNext) {
      throwNext = false;
      throw std::runtime_error("observer refuses");
    }
  }
};

std::int64_t outboxRows(const Snapshot& s) {
  auto& st = s.statement("SELECT count(*) FROM outbox");
  std::int64_t n = st.step() ? st.int64(0) : -1;
  st.reset();
  return n;
}

std::vector<Quad> sortedByGraph(std::vector<Quad> v) {
  std::sort(v.begin(), v.end(), [](const Quad& a, const Quad& b) {
    return std::tie(a.g, a.s, a.p, a.o) < std::tie(b.g, b.s, b.p, b.o);
  });
  return v;
}

}  // namespace

TEST(CommitObserver, SeesExactlyTheNetDeltaAndWritesInTheSameTransaction) {
  TempDb db;
  QuadStore store(db.path());
  Quad keep, gone;
  TermId g1 = 0;
  {
    WriteTxn w = store.write();
    keep = {w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o1")), kDefaultGraph};
    gone = {keep.s, keep.p, w.intern(ex("o2")), kDefaultGraph};
    g1 = w.intern(ex("g1"));
    w.insert(keep);
    w.insert(gone);
    w.commit();
  }
  auto rec = std::make_shared<Recorder>();
  store.addCommitObserver(rec);
  EXPECT_EQ(rec->attached, 1);
  EXPECT_TRUE(rec->parts.empty());  // nothing before it was registered
  Quad a, b, transient;
  {
    WriteTxn w = store.write();
    a = {keep.s, keep.p, w.intern(Term::literal("new")), g1};
    b = {keep.s, keep.p, w.intern(ex("o3")), kDefaultGraph};
    transient = {keep.s, keep.p, w.intern(ex("o4")), kDefaultGraph};
    EXPECT_TRUE(w.insert(b));
    EXPECT_TRUE(w.insert(a));
    EXPECT_FALSE(w.insert(keep));  // already there: no change
    EXPECT_TRUE(w.erase(gone));
    EXPECT_TRUE(w.insert(transient));
    EXPECT_TRUE(w.erase(transient));  // inserted and erased: no net change
    EXPECT_FALSE(w.erase(transient));
    EXPECT_TRUE(w.insert(gone));  // erased and inserted again: no net change
    EXPECT_TRUE(w.erase(gone));
    w.commit();
  }
  ASSERT_EQ(rec->parts.size(), 1u);
  const Delta& d = rec->parts[0];
  EXPECT_TRUE(d.last);
  EXPECT_EQ(d.added, sortedByGraph({a, b}));
  EXPECT_EQ(d.removed, std::vector<Quad>{gone});
  EXPECT_TRUE(d.clearedGraphs.empty());
  EXPECT_EQ(rec->addedText, (std::vector<std::string>{"<http://example.org/o3>", "\"new\""}));
  // The outbox rows committed with the quads: a reader sees both.
  ReadTxn r = store.read();
  EXPECT_EQ(outboxRows(r), 3);
  EXPECT_EQ(r.count(QuadPattern{}), 3u);  // keep, a, b
}

TEST(CommitObserver, ThrowingObserverRollsTheTransactionBack) {
  TempDb db;
  QuadStore store(db.path());
  auto rec = std::make_shared<Recorder>();
  store.addCommitObserver(rec);
  rec->throwNext = true;
  {
    WriteTxn w = store.write();
    w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o")), kDefaultGraph});
    EXPECT_THROW(w.commit(), std::runtime_error);
  }
  {
    ReadTxn r = store.read();
    EXPECT_EQ(r.count(QuadPattern{}), 0u);
    EXPECT_FALSE(r.lookup(ex("s")));  // the terms went too
    EXPECT_EQ(outboxRows(r), 0);      // and the observer's own rows
    EXPECT_EQ(r.dataVersion(), std::optional<std::uint64_t>(0));
  }
  // The store goes on: the next transaction commits and is seen alone.
  {
    WriteTxn w = store.write();
    w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o2")), kDefaultGraph});
    w.commit();
  }
  ASSERT_EQ(rec->parts.size(), 2u);
  EXPECT_EQ(rec->parts[1].added.size(), 1u);
  ReadTxn r = store.read();
  EXPECT_EQ(outboxRows(r), 1);
  EXPECT_EQ(r.count(QuadPattern{}), 1u);
}

TEST(CommitObserver, RolledBackAndUnchangedTransactionsAreNotReported) {
  TempDb db;
  QuadStore store(db.path());
  auto rec = std::make_shared<Recorder>();
  store.addCommitObserver(rec);
  {
    WriteTxn w = store.write();
    w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o")), kDefaultGraph});
    w.rollback();
  }
  {
    WriteTxn w = store.write();
    w.intern(ex("only-a-term"));
    w.commit();
  }
  EXPECT_TRUE(rec->parts.empty());
  store.removeCommitObserver(rec);
  {
    WriteTxn w = store.write();
    w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o")), kDefaultGraph});
    w.commit();
  }
  EXPECT_TRUE(rec->parts.empty());
}

TEST(CommitObserver, ClearAndDropAreGraphLevel) {
  TempDb db;
  QuadStore store(db.path());
  TermId g = 0, s = 0, p = 0;
  {
    WriteTxn w = store.write();
    g = w.intern(ex("g"));
    s = w.intern(ex("s"));
    p = w.intern(ex("p"));
    for (int i = 0; i < 100; ++i) w.insert({s, p, w.intern(ex("o" + std::to_string(i))), g});
    w.commit();
  }
  auto rec = std::make_shared<Recorder>();
  store.addCommitObserver(rec);
  Quad after;
  {
    WriteTxn w = store.write();
    w.insert({s, p, w.intern(ex("x")), g});  // subsumed by the clear below
    EXPECT_EQ(w.clearGraph(g, false), 101u);
    after = {s, p, w.intern(ex("y")), g};
    w.insert(after);  // after the clear: added
    w.commit();
  }
  ASSERT_EQ(rec->parts.size(), 1u);
  EXPECT_EQ(rec->parts[0].clearedGraphs, std::vector<TermId>{g});
  EXPECT_TRUE(rec->parts[0].droppedGraphs.empty());
  EXPECT_TRUE(rec->parts[0].removed.empty());
  EXPECT_EQ(rec->parts[0].added, std::vector<Quad>{after});
  {
    WriteTxn w = store.write();
    w.clearGraph(g, true);
    w.commit();
  }
  ASSERT_EQ(rec->parts.size(), 2u);
  EXPECT_EQ(rec->parts[1].clearedGraphs, std::vector<TermId>{g});
  EXPECT_EQ(rec->parts[1].droppedGraphs, std::vector<TermId>{g});
  EXPECT_TRUE(rec->parts[1].added.empty());
  // Clearing an empty default graph changes nothing: not reported.
  {
    WriteTxn w = store.write();
    EXPECT_EQ(w.clearGraph(kDefaultGraph, false), 0u);
    w.commit();
  }
  EXPECT_EQ(rec->parts.size(), 2u);
}

TEST(CommitObserver, BulkLoadIsReportedInParts) {
  for (bool emptyStore : {true, false}) {  // the pipelined and the single-threaded path
    TempDb db;
    QuadStore store(db.path());
    if (!emptyStore) {
      WriteTxn w = store.write();
      w.insert({w.intern(ex("a")), w.intern(ex("b")), w.intern(ex("c")), kDefaultGraph});
      w.commit();
    }
    auto rec = std::make_shared<Recorder>();
    store.addCommitObserver(rec);
    constexpr std::size_t kPart = detail::DeltaRecorder::kPartQuads;
    const std::size_t n = kPart + 1000;
    std::string doc;
    for (std::size_t i = 0; i < n; ++i)
      doc += "<http://example.org/s" + std::to_string(i % 977) + "> <http://example.org/p> \"" +
             std::to_string(i) + "\" .\n";
    {
      WriteTxn w = store.write();
      BulkLoader loader(w);
      loader.loadString(doc, LoadOptions{RdfSyntax::NTriples, {}, {}, {}});
      EXPECT_EQ(loader.finish().added, n);
      w.commit();
    }
    ASSERT_GE(rec->parts.size(), 2u) << emptyStore;
    std::size_t added = 0;
    for (std::size_t i = 0; i < rec->parts.size(); ++i) {
      EXPECT_EQ(rec->parts[i].last, i + 1 == rec->parts.size());
      EXPECT_LE(rec->parts[i].added.size(), kPart);
      EXPECT_TRUE(rec->parts[i].removed.empty());
      added += rec->parts[i].added.size();
    }
    EXPECT_EQ(added, n);
    ReadTxn r = store.read();
    EXPECT_EQ(outboxRows(r), static_cast<std::int64_t>(n));
    EXPECT_EQ(r.count(QuadPattern{}), n + (emptyStore ? 0 : 1));
  }
}

TEST(CommitObserver, ThroughTheWriterQueueAFailingCommitFailsItsWrites) {
  TempDb db;
  QuadStore store(db.path());
  auto rec = std::make_shared<Recorder>();
  store.addCommitObserver(rec);
  WriterQueue queue(store);
  auto write = [](const std::string& o) {
    return [o](WriteTxn& w) {
      w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex(o)), kDefaultGraph});
    };
  };
  queue.run(write("o1"));
  rec->throwNext = true;
  EXPECT_THROW(queue.run(write("o2")), std::runtime_error);
  queue.run(write("o3"));
  ReadTxn r = store.read();
  EXPECT_EQ(r.count(QuadPattern{}), 2u);
  EXPECT_FALSE(r.lookup(ex("o2")));
  EXPECT_EQ(outboxRows(r), 2);
}

TEST(CommitObserver, SnapshotStatementsSeeTheSnapshotsData) {
  TempDb db;
  QuadStore store(db.path());
  auto rec = std::make_shared<Recorder>();
  store.addCommitObserver(rec);
  ReadTxn before = store.read();
  {
    WriteTxn w = store.write();
    w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o")), kDefaultGraph});
    w.commit();
  }
  EXPECT_EQ(outboxRows(before), 0);  // its snapshot began before the commit
  EXPECT_EQ(outboxRows(store.read()), 1);
  EXPECT_THROW(before.statement("SELECT nonsense FROM nowhere"), StorageError);
}

TEST(CommitObserver, AThrowingAttachIsNotRegistered) {
  struct Refuses : CommitObserver {
    int commits = 0;
    void onAttach(CommitContext&) override { throw std::runtime_error("no"); }
    void onCommit(CommitContext&, const Delta&) override { ++commits; }
  };
  TempDb db;
  QuadStore store(db.path());
  auto o = std::make_shared<Refuses>();
  EXPECT_THROW(store.addCommitObserver(o), std::runtime_error);
  WriteTxn w = store.write();
  w.insert({w.intern(ex("s")), w.intern(ex("p")), w.intern(ex("o")), kDefaultGraph});
  w.commit();
  EXPECT_EQ(o->commits, 0);
}
