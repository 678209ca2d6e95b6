// SPDX-License-Identifier: MIT
// Tick events and other writes through one storage::WriterQueue: they share commits, run one
// after another inside a transaction (never interleaved), in submission order, and each
// write stays all-or-nothing; the executor's task-state writes go through the queue too.
#include <gtest/gtest.h>

#include <future>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core_test_support.h"
#include "storage/writer_queue.h"

namespace rkg::executor::testing {
namespace {

constexpr int kTickQuads = 4;

std::shared_ptr<SharedTerms> terms() {
  auto t = std::make_shared<SharedTerms>();
  t->terms = {storage::Term::iri("urn:test:history"), storage::Term::iri("urn:test:p")};
  return t;
}

/// Tick `tick`: kTickQuads triples of one instance in urn:test:history.
EventBatch tickBatch(const std::shared_ptr<SharedTerms>& shared, std::uint64_t tick) {
  EventBatch b;
  b.shared = shared;
  b.tick = tick;
  const EventBatch::Ref s = b.addLocal(storage::Term::iri("urn:test:e" + std::to_string(tick)));
  for (int i = 0; i < kTickQuads; ++i) {
    const EventBatch::Ref o = b.addLocal(
        storage::Term::literal(std::to_string(i), "http://www.w3.org/2001/XMLSchema#integer"));
    b.triples.push_back({s, 1, o});
  }
  b.created = std::chrono::steady_clock::now();
  return b;
}

/// Quads of graph `g` as this transaction (or snapshot) sees them.
std::uint64_t quadsIn(const storage::Snapshot& snap, const std::string& g) {
  auto id = snap.lookup(storage::Term::iri(g));
  return id ? snap.count({.g = *id}) : 0;
}

/// An update-like write: records how many event quads it sees, then adds one quad to
/// urn:test:updates (and throws afterwards when `fail`).
storage::WriterQueue::Write update(int i, std::uint64_t* seen, bool fail = false) {
  return [i, seen, fail](storage::WriteTxn& txn) {
    *seen = quadsIn(txn, "urn:test:history");
    txn.insert({txn.intern(storage::Term::iri("urn:test:u" + std::to_string(i))),
                txn.intern(storage::Term::iri("urn:test:p")),
                txn.intern(storage::Term::iri("urn:test:o")),
                txn.intern(storage::Term::iri("urn:test:updates"))});
    if (fail) throw std::runtime_error("update " + std::to_string(i) + " fails");
  };
}

TEST(SharedQueue, UpdatesAndTickEventsShareCommitsInOrderNeverInterleaved) {
  TempStore store;
  storage::WriterQueue queue(*store, 64);
  StoreEventWriter events(queue);
  auto shared = terms();
  constexpr int kRounds = 6;
  std::vector<std::uint64_t> seen(kRounds, 999);
  std::vector<std::future<void>> updates;
  {
    auto blocker = store->write();  // the queue's first transaction waits for this
    events.submit(tickBatch(shared, 0));
    // Let the writer thread take tick 0 and block on the store, then queue the rest.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (int i = 0; i < kRounds; ++i) {
      updates.push_back(queue.submit(update(i, &seen[static_cast<std::size_t>(i)])));
      events.submit(tickBatch(shared, static_cast<std::uint64_t>(i) + 1));
    }
    blocker.rollback();
  }
  events.flush();
  for (auto& f : updates) f.get();

  // Tick 0 alone (or with the rest), then every update and tick together: two commits.
  const storage::WriterQueue::Stats q = queue.stats();
  EXPECT_EQ(q.writes, 2u * kRounds + 1);
  EXPECT_LE(q.commits, 2u);
  const WriterStats e = events.stats();
  EXPECT_EQ(e.batches, kRounds + 1u);
  EXPECT_LE(e.commits, 2u);
  // Update i ran after ticks 0..i and before tick i+1: whole ticks, in submission order.
  for (int i = 0; i < kRounds; ++i)
    EXPECT_EQ(seen[static_cast<std::size_t>(i)], static_cast<std::uint64_t>(i + 1) * kTickQuads)
        << "update " << i;
  auto snap = store->read();
  EXPECT_EQ(quadsIn(snap, "urn:test:history"), (kRounds + 1u) * kTickQuads);
  EXPECT_EQ(quadsIn(snap, "urn:test:updates"), static_cast<std::uint64_t>(kRounds));
}

TEST(SharedQueue, AFailingUpdateAmongTicksHasNoEffectAndTheTicksCommit) {
  TempStore store;
  storage::WriterQueue queue(*store, 64);
  StoreEventWriter events(queue);
  auto shared = terms();
  std::uint64_t seen[3] = {};
  std::future<void> good1, bad, good2;
  {
    auto blocker = store->write();
    events.submit(tickBatch(shared, 0));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    good1 = queue.submit(update(1, &seen[0]));
    events.submit(tickBatch(shared, 1));
    bad = queue.submit(update(2, &seen[1], /*fail=*/true));
    events.submit(tickBatch(shared, 2));
    good2 = queue.submit(update(3, &seen[2]));
    blocker.rollback();
  }
  events.flush();  // no tick failed: nothing to rethrow
  EXPECT_NO_THROW(good1.get());
  EXPECT_THROW(bad.get(), std::runtime_error);
  EXPECT_NO_THROW(good2.get());
  EXPECT_GE(queue.stats().replays, 1u);
  EXPECT_EQ(queue.stats().failed, 1u);
  EXPECT_EQ(events.stats().batches, 3u);
  // The replay ran the others again, in order, without the failed one's quad.
  EXPECT_EQ(seen[2], 3u * kTickQuads);
  auto snap = store->read();
  EXPECT_EQ(quadsIn(snap, "urn:test:history"), 3u * kTickQuads);
  EXPECT_EQ(quadsIn(snap, "urn:test:updates"), 2u);
  EXPECT_FALSE(snap.lookup(storage::Term::iri("urn:test:u2")).has_value());
}

TEST(SharedQueue, PerTickSubmitCommitsBeforeItReturns) {
  TempStore store;
  storage::WriterQueue queue(*store, 64);
  StoreEventWriter events(queue, StoreEventWriter::Mode::PerTick);
  auto shared = terms();
  for (std::uint64_t t = 0; t < 3; ++t) {
    events.submit(tickBatch(shared, t));
    EXPECT_EQ(quadsIn(store->read(), "urn:test:history"), (t + 1) * kTickQuads);
  }
  EXPECT_EQ(events.stats().commits, 3u);
  EXPECT_EQ(queue.stats().commits, 3u);
}

TEST(SharedQueue, TheExecutorsTaskWritesGoThroughTheQueue) {
  TempStore store;
  storage::WriterQueue queue(*store, 64);
  StoreEventWriter events(queue);
  bt::VirtualClock clock;
  ExecutorOptions options;
  options.virtualClock = &clock;
  options.wallMillis = [] { return kWallStart; };
  options.writerQueue = &queue;
  Executor executor(*store, simRegistry(), events, options);
  TaskService service(*store, executor);
  service.submitJson(R"({"id": "q", "tree": {"type": "Sim", "name": "a",
                         "params": {"running": 4}}})");
  EXPECT_EQ(queue.stats().writes, 1u);  // the submission
  ASSERT_TRUE(executor.runNext());
  EXPECT_FALSE(executor.runNext());  // nothing queued: a poll writes nothing
  EXPECT_EQ(service.get("q").state, task::TaskState::Succeeded);
  const std::uint64_t ticks = events.stats().batches;
  EXPECT_EQ(ticks, 5u);
  // submit + pull (Executing) + ticks + finish (Succeeded, experience): all queue writes.
  EXPECT_EQ(queue.stats().writes, 1u + 1u + ticks + 1u);
  EXPECT_EQ(queue.stats().failed, 0u);
}

}  // namespace
}  // namespace rkg::executor::testing
