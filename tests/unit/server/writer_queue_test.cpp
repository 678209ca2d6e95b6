// SPDX-License-Identifier: MIT
// The writer queue: group commit, each write all-or-nothing, readers never waiting.
#include "storage/writer_queue.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sqlite3.h>

#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

using namespace rkg::storage;

namespace {
struct TempStore {
  std::filesystem::path dir;
  std::unique_ptr<QuadStore> store;
  explicit TempStore(StoreOptions options = {}) {
    dir = std::filesystem::temp_directory_path() /
          ("rkg_wq_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::create_directories(dir);
    store = std::make_unique<QuadStore>((dir / "s.db").string(), options);
  }
  ~TempStore() {
    store.reset();
    std::filesystem::remove_all(dir);
  }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

WriterQueue::Write insertOne(int i) {
  return [i](WriteTxn& t) {
    t.insert(Quad{t.intern(Term::iri("http://s/" + std::to_string(i))),
                  t.intern(Term::iri("http://p")),
                  t.intern(Term::literal(std::to_string(i), vocab::kXsdInteger)), kDefaultGraph});
  };
}
}  // namespace

TEST(WriterQueue, ConcurrentWritesShareCommitsAndAllLand) {
  TempStore ts;
  WriterQueue q(*ts.store, 64);
  std::vector<std::future<void>> fs;
  for (int i = 0; i < 500; ++i) fs.push_back(q.submit(insertOne(i)));
  for (auto& f : fs) f.get();
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 500u);
  auto st = q.stats();
  EXPECT_EQ(st.writes, 500u);
  EXPECT_LE(st.commits, 500u);
  EXPECT_GE(st.commits, 1u);
}

TEST(WriterQueue, AFailingWriteHasNoEffectAndOthersInItsBatchCommit) {
  TempStore ts;
  WriterQueue q(*ts.store, 64);
  // Hold the writer busy so that the next three writes queue up and share one batch.
  std::promise<void> release;
  auto gate = release.get_future().share();
  auto blocker = q.submit([gate](WriteTxn&) { gate.wait(); });
  auto a = q.submit(insertOne(1));
  auto bad = q.submit([](WriteTxn& t) {
    insertOne(2)(t);  // a partial effect that must be undone
    throw std::runtime_error("boom");
  });
  auto c = q.submit(insertOne(3));
  release.set_value();
  blocker.get();
  a.get();
  c.get();
  EXPECT_THROW(bad.get(), std::runtime_error);
  auto r = ts.store->read();
  EXPECT_EQ(r.count(QuadPattern{}), 2u);
  EXPECT_FALSE(r.lookup(Term::iri("http://s/2")).has_value() &&
               r.count(QuadPattern{r.lookup(Term::iri("http://s/2")), {}, {}, {}}) > 0);
  EXPECT_GE(q.stats().replays, 1u);
  EXPECT_EQ(q.stats().failed, 1u);
}

TEST(WriterQueue, ReadersDoNotWaitForALongWrite) {
  TempStore ts;
  WriterQueue q(*ts.store, 8);
  q.run(insertOne(0));
  std::promise<void> inside, release;
  auto gate = release.get_future().share();
  auto longWrite = q.submit([&, gate](WriteTxn& t) {
    insertOne(1)(t);
    inside.set_value();
    gate.wait();
  });
  inside.get_future().wait();
  // The write transaction is open and uncommitted: a reader sees the old snapshot at once.
  auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 1u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  release.set_value();
  longWrite.get();
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 2u);
}

TEST(WriterQueue, StopCommitsQueuedWritesThenRefuses) {
  TempStore ts;
  auto q = std::make_unique<WriterQueue>(*ts.store, 4);
  std::vector<std::future<void>> fs;
  for (int i = 0; i < 20; ++i) fs.push_back(q->submit(insertOne(i)));
  q->stop();
  for (auto& f : fs) f.get();
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 20u);
  EXPECT_THROW(q->submit(insertOne(99)).get(), WriterStopped);
}

TEST(WriterQueue, RunOnAnIdleWriterCommitsOnTheCallingThread) {
  TempStore ts;
  WriterQueue q(*ts.store, 8);
  std::thread::id ranOn;
  q.run([&](WriteTxn& t) {
    ranOn = std::this_thread::get_id();
    insertOne(1)(t);
  });
  EXPECT_EQ(ranOn, std::this_thread::get_id());
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 1u);
  EXPECT_EQ(q.stats().commits, 1u);
  // A failing write on the calling thread rethrows there and has no effect.
  EXPECT_THROW(q.run([](WriteTxn& t) {
    insertOne(2)(t);
    throw std::runtime_error("boom");
  }),
               std::runtime_error);
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 1u);
  EXPECT_EQ(q.stats().failed, 1u);
}

TEST(WriterQueue, RunWhileAWriteIsInFlightQueuesBehindIt) {
  TempStore ts;
  WriterQueue q(*ts.store, 8);
  std::promise<void> inside, release;
  auto gate = release.get_future().share();
  std::thread first([&] {
    q.run([&, gate](WriteTxn& t) {
      insertOne(1)(t);
      inside.set_value();
      gate.wait();
    });
  });
  inside.get_future().wait();
  std::atomic<bool> secondDone{false};
  std::thread second([&] {
    q.run(insertOne(2));
    secondDone = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(secondDone.load());  // it waits for the write in flight, not alongside it
  release.set_value();
  first.join();
  second.join();
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 2u);
  EXPECT_EQ(q.stats().writes, 2u);
}

TEST(WriterQueue, ManyThreadsRunningWritesAllLand) {
  TempStore ts;
  WriterQueue q(*ts.store, 64);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) q.run(insertOne(t * 1000 + i));
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 400u);
  EXPECT_EQ(q.stats().writes, 400u);
  q.stop();
  EXPECT_THROW(q.run(insertOne(9999)), WriterStopped);
}

namespace {
/// Writes `n` small transactions while two readers keep overlapping snapshots open through
/// the queue's read(); returns the log's size in pages after the last commit.
std::uint64_t logPagesAfterWritesUnderReaders(QuadStore& store, WriterQueue& q, int n) {
  std::atomic<bool> done{false};
  std::vector<std::thread> readers;
  for (int r = 0; r < 2; ++r)
    readers.emplace_back([&, r] {
      std::this_thread::sleep_for(std::chrono::milliseconds(r));
      while (!done) {
        auto snap = q.read();
        (void)snap->count(QuadPattern{});
        std::this_thread::sleep_for(std::chrono::milliseconds(2));  // overlaps the other
      }
    });
  for (int i = 0; i < n; ++i) q.run(insertOne(i));
  done = true;
  for (auto& t : readers) t.join();
  return store.checkpointStats().lastLogPages;
}
}  // namespace

TEST(WriterQueue, TheLogGateLetsTheLogRestartWhileReadersOverlap) {
  StoreOptions so;
  // The store's own restarts off: the gate's alone.
  so.checkpointRestartBytes = std::uint64_t{1} << 40;
  // Without the gate the overlapping readers keep the log from ever starting over.
  std::uint64_t ungated = 0;
  {
    TempStore ts(so);
    WriterQueue q(*ts.store);
    ungated = logPagesAfterWritesUnderReaders(*ts.store, q, 3000);
    EXPECT_EQ(q.gateStats().closes, 0u);
  }
  TempStore ts(so);
  WriterQueue::Options o;
  o.logCapBytes = 300 << 10;
  o.retryAfter = std::chrono::milliseconds(1);
  WriterQueue q(*ts.store, o);
  const std::uint64_t gated = logPagesAfterWritesUnderReaders(*ts.store, q, 3000);
  const WriterQueue::GateStats g = q.gateStats();
  EXPECT_GT(g.restarts, 0u);
  EXPECT_GE(g.closes, g.restarts);
  // The log started over: it holds a fraction of what 3000 commits wrote.
  EXPECT_LT(gated, ungated / 2) << "ungated " << ungated;
  EXPECT_EQ(ts.store->read().count(QuadPattern{}), 3000u);
}

TEST(WriterQueue, TheWriterThreadRunsInTheClassItReports) {
  TempStore ts;
  for (int priority : {0, 3}) {
    WriterQueue::Options options;
    options.realtimePriority = priority;
    WriterQueue q(*ts.store, options);
    std::atomic<int> policy{-1}, seen{-1};
    q.submit([&](WriteTxn&) {
       policy = sched_getscheduler(0);
       sched_param p{};
       sched_getparam(0, &p);
       seen = p.sched_priority;
     }).get();
    if (priority == 0) {
      EXPECT_FALSE(q.realtime());
    }
    // Permitted or not depends on the machine (CAP_SYS_NICE, RLIMIT_RTPRIO); what the queue
    // reports must be what the thread runs at.
    EXPECT_EQ(policy, q.realtime() ? SCHED_FIFO : SCHED_OTHER) << priority;
    EXPECT_EQ(seen, q.realtime() ? priority : 0) << priority;
  }
}

TEST(WriterQueue, SqliteKeepsNoMemoryStatistics) {
  // Their global mutex, taken by every SQLite allocation, would let a preempted query thread
  // stall the writer (storage/detail/sqlite.h).
  TempStore ts;
  WriterQueue q(*ts.store);
  for (int i = 0; i < 100; ++i) q.submit(insertOne(i)).get();
  EXPECT_EQ(ts.store->read().count({}), 100u);
  EXPECT_EQ(sqlite3_memory_used(), 0);
}

TEST(WriterQueue, GatherWaitsForMoreWritesUntilABatchIsFull) {
  TempStore ts;
  WriterQueue::Options options;
  options.maxBatch = 3;
  options.gather = std::chrono::seconds(20);  // a full batch ends the wait long before
  WriterQueue q(*ts.store, options);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::future<void>> done;
  for (int i = 0; i < 3; ++i) done.push_back(q.submit(insertOne(i)));
  for (auto& f : done) f.get();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_EQ(q.stats().commits, 1u);  // the first write waited for the other two
  EXPECT_EQ(ts.store->read().count({}), 3u);
  // Stopping does not wait out the window: a lone write commits at once.
  auto lone = q.submit(insertOne(3));
  q.stop();
  lone.get();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_EQ(ts.store->read().count({}), 4u);
}
