// SPDX-License-Identifier: MIT
// Abstraction and union (repeated identical ticks collapse, status changes stay, only successes
// enter the knowledge base), raw-tick retention, cancellation (halts written as events), and
// whole ticks for readers.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core_test_support.h"

namespace rkg::executor::testing {
namespace {

using P = std::set<std::pair<std::string, std::string>>;
using task::Vocabulary;

std::string longTask(const std::string& id, int running, double rate = 1000) {
  return R"({"id": ")" + id + R"(", "actor": "robot_1", "tickRate": )" + std::to_string(rate) +
         R"(, "objects": [{"name": "Apple_2", "dbpedia": "Apple"}],
         "tree": {"type": "Sequence", "name": "root", "children": [
           {"type": "Sim", "name": "a", "params": {"running": )" +
         std::to_string(running) + "}}]}}";
}

TEST(Abstraction, CollapsesIdenticalTicksAndKeepsStatusChanges) {
  Rig rig;
  rig.service->submitJson(longTask("ab", 100));
  ASSERT_TRUE(rig.executor->runNext());
  auto s = rig.service->get("ab");
  EXPECT_EQ(s.state, task::TaskState::Succeeded);
  EXPECT_EQ(s.ticks, 101u);
  ASSERT_EQ(s.knowledgeGraph, kVocab.knowledgeGraph("ab"));
  const std::string kb = s.knowledgeGraph;
  // Raw history: every tick.
  EXPECT_EQ(pairs(*rig.store, rig.history("ab"), Vocabulary::sem("hasSubEvent")).size(), 202u);
  // Abstract view: ticks 0..99 are identical (root R, a R) -> one instance each; tick 100
  // (both S) is a status change.
  EXPECT_EQ(pairs(*rig.store, kb, Vocabulary::sem("hasSubEvent")),
            (P{{node("ab", "root"), inst("ab", "root", 0)},
               {node("ab", "root"), inst("ab", "root", 100)},
               {node("ab", "a"), inst("ab", "a", 0)},
               {node("ab", "a"), inst("ab", "a", 100)}}));
  EXPECT_EQ(pairs(*rig.store, kb, kVocab.kgs("hasStatus")),
            (P{{inst("ab", "root", 0), kVocab.revt("Running")},
               {inst("ab", "a", 0), kVocab.revt("Running")},
               {inst("ab", "root", 100), kVocab.revt("Success")},
               {inst("ab", "a", 100), kVocab.revt("Success")}}));
  auto counts = pairs(*rig.store, kb, kVocab.kgs("repeatCount"));
  EXPECT_TRUE(counts.count({inst("ab", "a", 0), "100"}));
  EXPECT_TRUE(counts.count({inst("ab", "a", 100), "1"}));
  EXPECT_EQ(pairs(*rig.store, kb, Vocabulary::sem("hasEndTimeStamp")),
            (P{{inst("ab", "root", 0), "2023-11-14T22:13:20.099Z"},
               {inst("ab", "a", 0), "2023-11-14T22:13:20.099Z"}}));
  // The experience carries the task: its objects with their DBpedia links, state Succeeded.
  EXPECT_TRUE(pairs(*rig.store, kb, Vocabulary::owl("sameAs"))
                  .count({kVocab.kgr("Apple_2"), "http://dbpedia.org/resource/Apple"}));
  EXPECT_TRUE(pairs(*rig.store, kb, kVocab.kgs("hasTaskState"))
                  .count({kVocab.taskIri("ab"), kVocab.state(task::TaskState::Succeeded)}));
  EXPECT_TRUE(
      pairs(*rig.store, kb, kVocab.kgs("hasChild")).count({node("ab", "root"), node("ab", "a")}));
}

TEST(Abstraction, KeepsTheRoutingOfEachRun) {
  Rig rig;
  rig.service->submitJson(R"({"id": "pa", "tree": {"type": "Parallel", "name": "root", "children": [
      {"type": "Sim", "name": "a", "params": {"running": 50}},
      {"type": "Sim", "name": "b", "params": {"running": 50}}]}})");
  ASSERT_TRUE(rig.executor->runNext());
  const std::string kb = kVocab.knowledgeGraph("pa");
  EXPECT_EQ(pairs(*rig.store, kb, kVocab.kgs("hasConcurrentEvent")),
            (P{{inst("pa", "root", 0), inst("pa", "a", 0)},
               {inst("pa", "root", 0), inst("pa", "b", 0)},
               {inst("pa", "root", 50), inst("pa", "a", 50)},
               {inst("pa", "root", 50), inst("pa", "b", 50)}}));
  EXPECT_EQ(pairs(*rig.store, rig.history("pa"), kVocab.kgs("hasConcurrentEvent")).size(), 102u);
  EXPECT_TRUE(pairs(*rig.store, kb, kVocab.kgs("repeatCount")).count({inst("pa", "b", 0), "50"}));
}

TEST(Abstraction, RawTicksCanBeDroppedAfterSuccess) {
  ExecutorOptions options;
  options.retainRawTicks = false;
  Rig rig(options);
  rig.service->submitJson(longTask("drop", 5));
  rig.service->submitJson(R"({"id": "fail", "tree": {"type": "Sim", "name": "x",
                              "params": {"result": "F"}}})");
  ASSERT_TRUE(rig.executor->runNext());
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_FALSE(graphExists(*rig.store, rig.history("drop")));
  EXPECT_EQ(pairs(*rig.store, kVocab.knowledgeGraph("drop"), Vocabulary::sem("hasSubEvent")).size(),
            4u);
  // A failed task keeps its history whatever the option says.
  EXPECT_EQ(rig.service->get("fail").state, task::TaskState::Failed);
  EXPECT_TRUE(graphExists(*rig.store, rig.history("fail")));
  EXPECT_FALSE(graphExists(*rig.store, kVocab.knowledgeGraph("fail")));
}

TEST(Executor, CancelsARunningTaskAndAQueuedOne) {
  Rig rig;
  std::vector<std::string> states;
  std::mutex m;
  rig.service->submitJson(longTask("run", 100000000));
  auto sub = rig.service->subscribe("run", [&](const TaskEvent& e) {
    if (e.kind != TaskEvent::Kind::State) return;
    std::lock_guard lock(m);
    states.push_back(std::string(task::toString(e.state)));
  });
  rig.service->submitJson(longTask("waiting", 1));
  rig.executor->start();
  for (int i = 0; i < 2000 && rig.service->get("run").ticks < 20; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_GE(rig.service->get("run").ticks, 20u);
  EXPECT_EQ(rig.service->get("run").state, task::TaskState::Executing);
  EXPECT_EQ(rig.service->get("run").currentNode, "a");
  // The queued one is cancelled at once, and never runs.
  EXPECT_EQ(rig.service->cancel("waiting").state, task::TaskState::Cancelled);
  rig.service->cancel("run");
  for (int i = 0; i < 2000 && rig.service->get("run").state == task::TaskState::Executing; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  auto s = rig.service->get("run");
  EXPECT_EQ(s.state, task::TaskState::Cancelled);
  EXPECT_EQ(s.message, "cancelled");
  EXPECT_FALSE(graphExists(*rig.store, kVocab.knowledgeGraph("run")));
  // The cancellation halted the running root and leaf: both halts are events in the history,
  // and the root's halt is a sub-event that is not counted as a tick.
  std::size_t halts = 0;
  for (const auto& [event, status] : pairs(*rig.store, rig.history("run"), kVocab.kgs("hasStatus")))
    halts += status == kVocab.revt("Halted");
  EXPECT_EQ(halts, 2u);
  std::size_t rootSubEvents = 0;
  for (const auto& [parent, event] :
       pairs(*rig.store, rig.history("run"), Vocabulary::sem("hasSubEvent")))
    rootSubEvents += parent == node("run", "root");
  EXPECT_EQ(s.ticks + 1, rootSubEvents);
  EXPECT_EQ(rig.service->get("waiting").ticks, 0u);
  EXPECT_EQ(rig.service->get("waiting").state, task::TaskState::Cancelled);
  EXPECT_THROW(rig.service->cancel("run"), TaskError);
  std::lock_guard lock(m);
  EXPECT_EQ(states, (std::vector<std::string>{"Executing", "Cancelled"}));
}

TEST(Executor, ReadersSeeWholeTicksWhileTheTaskRuns) {
  Rig rig;
  rig.service->submitJson(longTask("live", 3000));
  std::atomic<bool> done{false};
  std::atomic<int> partial{0}, snapshots{0}, midway{0};
  std::thread reader([&] {
    while (!done) {
      auto snap = rig.store->read();
      auto g = snap.lookup(storage::Term::iri(rig.history("live")));
      auto sub = snap.lookup(storage::Term::iri(Vocabulary::sem("hasSubEvent")));
      auto status = snap.lookup(storage::Term::iri(kVocab.kgs("hasStatus")));
      auto root = snap.lookup(storage::Term::iri(node("live", "root")));
      if (!g || !sub || !status || !root) continue;
      storage::QuadPattern ticks{.s = *root, .p = *sub, .g = *g};
      storage::QuadPattern events{.p = *status, .g = *g};
      storage::QuadPattern subs{.p = *sub, .g = *g};
      const auto t = snap.count(ticks), e = snap.count(events), s = snap.count(subs);
      // Every tick of this tree ticks exactly two nodes: a partial tick breaks the equalities.
      if (e != 2 * t || s != 2 * t) ++partial;
      if (t > 0 && t < 3001) ++midway;
      ++snapshots;
    }
  });
  ASSERT_TRUE(rig.executor->runNext());
  done = true;
  reader.join();
  EXPECT_EQ(partial, 0);
  EXPECT_GT(snapshots, 0);
  EXPECT_GT(midway, 0) << "the history should be visible while the task runs";
  EXPECT_EQ(rig.service->get("live").ticks, 3001u);
  WriterStats stats = rig.writer->stats();
  EXPECT_EQ(stats.batches, 3001u);
  EXPECT_LE(stats.commits, stats.batches);
}

TEST(Executor, PerTickWriterCommitsOncePerTick) {
  TempStore store;
  bt::VirtualClock clock;
  StoreEventWriter writer(*store, StoreEventWriter::Mode::PerTick);
  ExecutorOptions options;
  options.virtualClock = &clock;
  Executor executor(*store, simRegistry(), writer, options);
  TaskService service(*store, executor);
  service.submitJson(longTask("pt", 9));
  ASSERT_TRUE(executor.runNext());
  EXPECT_EQ(writer.stats().commits, 10u);
  EXPECT_EQ(writer.stats().batches, 10u);
  EXPECT_EQ(writer.stats().quads, 10u * 2 * 6);  // type, status, index, stamp, actor, subEvent
  EXPECT_EQ(service.get("pt").state, task::TaskState::Succeeded);
}

}  // namespace
}  // namespace rkg::executor::testing

namespace rkg::executor::testing {
namespace {

TEST(Executor, RealTimeTicksAtTheTaskRateAndCancelInterruptsTheWait) {
  TempStore store;
  StoreEventWriter writer(*store);
  Executor executor(*store, simRegistry(), writer);  // steady clock, real sleeps
  TaskService service(*store, executor);
  service.submitJson(R"({"id": "rt", "tickRate": 200, "tree": {"type": "Sim", "name": "a",
                         "params": {"running": 9}}})");
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(executor.runNext());
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(elapsed, std::chrono::milliseconds(45));  // ticks 0..9, 5 ms apart
  EXPECT_EQ(service.get("rt").ticks, 10u);
  EXPECT_EQ(service.get("rt").state, task::TaskState::Succeeded);

  // At 0.1 Hz the executor waits 10 s between ticks; a cancel ends the wait.
  service.submitJson(R"({"id": "slow", "tickRate": 0.1, "tree": {"type": "Sim", "name": "a",
                         "params": {"running": 5}}})");
  executor.start();
  for (int i = 0; i < 1000 && service.get("slow").ticks < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(service.get("slow").ticks, 1u);
  t0 = std::chrono::steady_clock::now();
  service.cancel("slow");
  for (int i = 0; i < 2500 && service.get("slow").state == task::TaskState::Executing; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(service.get("slow").state, task::TaskState::Cancelled);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  executor.stop();
}

}  // namespace
}  // namespace rkg::executor::testing
