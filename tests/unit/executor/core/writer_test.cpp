// SPDX-License-Identifier: MIT
// StoreEventWriter: a free writer commits each tick on its own; ticks that wait while it is
// busy share one commit; a full backlog blocks submit() until the writer catches up.
#include <gtest/gtest.h>

#include <future>
#include <thread>

#include "core_test_support.h"

namespace rkg::executor::testing {
namespace {

/// A batch of `n` distinct triples of tick `tick` in graph urn:test:g.
EventBatch batch(const std::shared_ptr<SharedTerms>& shared, std::uint64_t tick, int n) {
  EventBatch b;
  b.shared = shared;
  b.tick = tick;
  const EventBatch::Ref s = b.addLocal(storage::Term::iri("urn:test:e" + std::to_string(tick)));
  for (int i = 0; i < n; ++i) {
    const EventBatch::Ref o = b.addLocal(
        storage::Term::literal(std::to_string(i), "http://www.w3.org/2001/XMLSchema#integer"));
    b.triples.push_back({s, 1, o});
  }
  b.created = std::chrono::steady_clock::now();
  return b;
}

std::shared_ptr<SharedTerms> terms() {
  auto t = std::make_shared<SharedTerms>();
  t->terms = {storage::Term::iri("urn:test:g"), storage::Term::iri("urn:test:p")};
  return t;
}

std::uint64_t quadsIn(storage::QuadStore& store) {
  auto snap = store.read();
  auto g = snap.lookup(storage::Term::iri("urn:test:g"));
  return g ? snap.count({.g = *g}) : 0;
}

TEST(Writer, AFreeWriterCommitsEachTickAlone) {
  TempStore store;
  StoreEventWriter writer(*store);
  auto shared = terms();
  for (std::uint64_t t = 0; t < 5; ++t) {
    writer.submit(batch(shared, t, 3));
    writer.flush();  // the writer is free again before the next tick
  }
  const WriterStats s = writer.stats();
  EXPECT_EQ(s.commits, 5u);
  EXPECT_EQ(s.batches, 5u);
  EXPECT_EQ(s.quads, 15u);
  EXPECT_EQ(s.commit.count(), 5u);
  EXPECT_EQ(s.latency.count(), 5u);
  EXPECT_EQ(quadsIn(*store), 15u);
}

TEST(Writer, TicksThatWaitForABusyWriterShareOneCommit) {
  TempStore store;
  StoreEventWriter writer(*store);
  auto shared = terms();
  {
    auto blocker = store->write();  // the writer's first commit waits for this
    writer.submit(batch(shared, 0, 2));
    // Let the writer take tick 0 and block on the store, then queue four more.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (std::uint64_t t = 1; t < 5; ++t) writer.submit(batch(shared, t, 2));
    blocker.rollback();
  }
  writer.flush();
  const WriterStats s = writer.stats();
  EXPECT_EQ(s.batches, 5u);
  EXPECT_EQ(quadsIn(*store), 10u);
  // Tick 0 alone or with the others, then the rest together: never one commit per tick.
  EXPECT_LE(s.commits, 2u);
  EXPECT_GE(s.commits, 1u);
}

TEST(Writer, AFullBacklogBlocksSubmitUntilTheWriterCatchesUp) {
  TempStore store;
  StoreEventWriter writer(*store, StoreEventWriter::Mode::GroupCommit, 4);
  auto shared = terms();
  auto blocker = std::make_unique<storage::WriteTxn>(store->write());
  writer.submit(batch(shared, 0, 3));  // an empty backlog always takes a batch
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // The writer holds tick 0 and waits for the store; tick 1 fills the backlog (3 of 4
  // quads), so tick 2 must wait. (Had the writer not taken tick 0 yet, tick 1 waits.)
  auto ticks = std::async(std::launch::async, [&] {
    writer.submit(batch(shared, 1, 3));
    writer.submit(batch(shared, 2, 3));
  });
  EXPECT_EQ(ticks.wait_for(std::chrono::milliseconds(300)), std::future_status::timeout);
  EXPECT_EQ(writer.stats().batches, 0u);
  blocker->rollback();
  blocker.reset();
  EXPECT_EQ(ticks.wait_for(std::chrono::seconds(20)), std::future_status::ready);
  ticks.get();
  writer.flush();
  EXPECT_EQ(writer.stats().batches, 3u);
  EXPECT_EQ(quadsIn(*store), 9u);
}

}  // namespace
}  // namespace rkg::executor::testing
