// SPDX-License-Identifier: MIT
// The query pool's express lane: a bounded number of tasks run on their callers' threads,
// whatever the pool threads are doing; and the memo of cheap queries.
#include "server/detail/query_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <thread>

#include "server/detail/cheap_queries.h"

using rkg::server::detail::CheapQueries;
using rkg::server::detail::QueryPool;

namespace {

TEST(QueryPool, RunsHereOnTheCallingThreadWhenASlotIsFree) {
  QueryPool pool(2);
  std::thread::id ranOn;
  EXPECT_TRUE(pool.tryRunHere(1, [&] { ranOn = std::this_thread::get_id(); }));
  EXPECT_EQ(ranOn, std::this_thread::get_id());
}

TEST(QueryPool, RunsHereWhileEveryPoolThreadIsBusyAndTasksWait) {
  // What the pool's tasks use by reference is declared first: the pool (its threads) ends
  // before them (TSan saw ~promise while the task still returned from wait()).
  std::promise<void> started, release;
  std::shared_future<void> go = release.get_future().share();
  std::atomic<bool> queuedRan{false};
  QueryPool pool(1);
  pool.post([&] {
    started.set_value();
    go.wait();
  });
  started.get_future().wait();
  pool.post([&] { queuedRan = true; });  // waits for the only pool thread
  std::thread::id ranOn;
  EXPECT_TRUE(pool.tryRunHere(1, [&] { ranOn = std::this_thread::get_id(); }));
  EXPECT_EQ(ranOn, std::this_thread::get_id());
  EXPECT_FALSE(queuedRan);  // the pool thread is still held: the run passed the queue
  release.set_value();
  while (!queuedRan) std::this_thread::yield();  // then the queued task runs
}

TEST(QueryPool, AtMostMaxHereRunOnCallersThreads) {
  std::promise<void> started, release;
  std::shared_future<void> go = release.get_future().share();
  QueryPool pool(4);
  std::thread caller([&] {
    EXPECT_TRUE(pool.tryRunHere(1, [&] {
      started.set_value();
      go.wait();
    }));
  });
  started.get_future().wait();
  bool ran = false;
  EXPECT_FALSE(pool.tryRunHere(1, [&] { ran = true; }));  // one caller's run at a time
  EXPECT_FALSE(ran);
  EXPECT_TRUE(pool.tryRunHere(2, [&] { ran = true; }));  // two allowed
  EXPECT_TRUE(ran);
  release.set_value();
  caller.join();
  EXPECT_TRUE(pool.tryRunHere(1, [] {}));  // the slot is free again
}

TEST(CheapQueries, RemembersTheShapeUntilRemovedOrEvicted) {
  CheapQueries memo;
  const std::uint64_t a = 0x123456789abcdef0ULL;
  EXPECT_FALSE(memo.find(a));
  memo.add(a, 2);
  ASSERT_TRUE(memo.find(a));
  EXPECT_EQ(*memo.find(a), 2u);
  // A key sharing the slot evicts the first; removing a key that is not there keeps the other.
  const std::uint64_t b = a + CheapQueries::kSlots * 8;
  memo.add(b, 1);
  EXPECT_FALSE(memo.find(a));
  memo.remove(a);
  ASSERT_TRUE(memo.find(b));
  EXPECT_EQ(*memo.find(b), 1u);
  memo.remove(b);
  EXPECT_FALSE(memo.find(b));
  // Keys whose kept bits are all zero are still told apart from an empty slot.
  memo.add(0, 0);
  ASSERT_TRUE(memo.find(0));
  EXPECT_EQ(*memo.find(0), 0u);
  EXPECT_FALSE(memo.find(CheapQueries::kSlots));
}

}  // namespace
