// SPDX-License-Identifier: MIT
// The executor on a virtual clock: tasks to Success/Failure, and the tick events in the store
// match the paper's routing (kgs:nextEvent, kgs:hasConcurrentEvent, kgs:hasStatus) exactly.
#include <gtest/gtest.h>

#include "core_test_support.h"

namespace rkg::executor::testing {
namespace {

using P = std::set<std::pair<std::string, std::string>>;

std::string sim(const std::string& name, int running, const char* result = "S") {
  return R"({"type": "Sim", "name": ")" + name + R"(", "params": {"running": )" +
         std::to_string(running) + R"(, "result": ")" + result + R"("}})";
}

std::string taskJson(const std::string& id, const std::string& tree) {
  return R"({"id": ")" + id +
         R"(", "context": "test", "actor": "robot_1", "place": "table", "tickRate": 1000,
             "objects": [{"name": "Apple_2", "dbpedia": "Apple"}], "tree": )" +
         tree + "}";
}

TEST(Routing, SequenceChainsConsecutiveChildren) {
  Rig rig;
  rig.service->submitJson(taskJson("seq", R"({"type": "Sequence", "name": "root", "children": [)" +
                                              sim("a", 0) + "," + sim("b", 1) + "," + sim("c", 0) +
                                              "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_FALSE(rig.executor->runNext());
  const std::string h = rig.history("seq");
  // Tick 0: root R, a S -> b R.  Tick 1 (memory): b S -> c S, root S.
  EXPECT_EQ(
      pairs(*rig.store, h, kVocab.kgs("nextEvent")),
      (P{{inst("seq", "a", 0), inst("seq", "b", 0)}, {inst("seq", "b", 1), inst("seq", "c", 1)}}));
  const std::string S = kVocab.revt("Success"), R = kVocab.revt("Running");
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("hasStatus")), (P{{inst("seq", "root", 0), R},
                                                              {inst("seq", "a", 0), S},
                                                              {inst("seq", "b", 0), R},
                                                              {inst("seq", "root", 1), S},
                                                              {inst("seq", "b", 1), S},
                                                              {inst("seq", "c", 1), S}}));
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("hasConcurrentEvent")), P{});
  auto sub = pairs(*rig.store, h, task::Vocabulary::sem("hasSubEvent"));
  EXPECT_EQ(sub.size(), 6u);
  EXPECT_TRUE(sub.count({node("seq", "b"), inst("seq", "b", 1)}));
  // Types, actor, place, timestamps (virtual time from a fixed wall start; 1 kHz -> 1 ms).
  EXPECT_TRUE(pairs(*rig.store, h, task::Vocabulary::rdf("type"))
                  .count({inst("seq", "root", 1), kVocab.kgs("SequenceNodeEvent")}));
  EXPECT_TRUE(pairs(*rig.store, h, task::Vocabulary::rdf("type"))
                  .count({inst("seq", "a", 0), kVocab.kgs("ActionNodeEvent")}));
  EXPECT_TRUE(pairs(*rig.store, h, task::Vocabulary::sem("hasActor"))
                  .count({inst("seq", "c", 1), kVocab.kgr("robot_1")}));
  EXPECT_TRUE(pairs(*rig.store, h, task::Vocabulary::sem("hasPlace"))
                  .count({inst("seq", "c", 1), kVocab.kgr("table")}));
  auto stamps = pairs(*rig.store, h, task::Vocabulary::sem("hasTimeStamp"));
  EXPECT_TRUE(stamps.count({inst("seq", "a", 0), "2023-11-14T22:13:20.000Z"}));
  EXPECT_TRUE(stamps.count({inst("seq", "c", 1), "2023-11-14T22:13:20.001Z"}));
  // The timestamp is an inline dateTime id, so it is range-filterable.
  {
    auto snap = rig.store->read();
    auto id = snap.lookup(
        storage::Term::literal("2023-11-14T22:13:20.001Z", task::Vocabulary::xsd("dateTime")));
    ASSERT_TRUE(id);
    EXPECT_TRUE(storage::isInlineId(*id));
  }
  auto s = rig.service->get("seq");
  EXPECT_EQ(s.state, task::TaskState::Succeeded);
  EXPECT_EQ(s.ticks, 2u);
  EXPECT_EQ(s.events, 6u);
}

TEST(Routing, FallbackRoutesOnlyFromAFailedChild) {
  Rig rig;
  rig.service->submitJson(taskJson("fb", R"({"type": "Fallback", "name": "root", "children": [)" +
                                             sim("a", 0, "F") + "," + sim("b", 0, "S") + "," +
                                             sim("c", 0) + "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  const std::string h = rig.history("fb");
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("nextEvent")),
            (P{{inst("fb", "a", 0), inst("fb", "b", 0)}}));
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("hasStatus")),
            (P{{inst("fb", "root", 0), kVocab.revt("Success")},
               {inst("fb", "a", 0), kVocab.revt("Failure")},
               {inst("fb", "b", 0), kVocab.revt("Success")}}));
  EXPECT_EQ(rig.service->get("fb").state, task::TaskState::Succeeded);
}

TEST(Routing, ParallelLinksEveryTickedChild) {
  Rig rig;
  rig.service->submitJson(taskJson("par", R"({"type": "Parallel", "name": "root", "children": [)" +
                                              sim("a", 1) + "," + sim("b", 0) + "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  const std::string h = rig.history("par");
  // Tick 0: both children; tick 1: only a (b already succeeded in this run).
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("hasConcurrentEvent")),
            (P{{inst("par", "root", 0), inst("par", "a", 0)},
               {inst("par", "root", 0), inst("par", "b", 0)},
               {inst("par", "root", 1), inst("par", "a", 1)}}));
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("nextEvent")), P{});
  EXPECT_TRUE(pairs(*rig.store, h, task::Vocabulary::rdf("type"))
                  .count({inst("par", "root", 0), kVocab.kgs("ParallelNodeEvent")}));
}

TEST(Routing, DecoratorIsAnEventWithoutLinks) {
  Rig rig;
  rig.service->submitJson(taskJson(
      "dec",
      R"({"type": "Sequence", "name": "root", "children": [{"type": "Inverter", "name": "inv", "children": [)" +
          sim("a", 0, "F") + "]}," + sim("b", 0) + "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  const std::string h = rig.history("dec");
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("nextEvent")),
            (P{{inst("dec", "inv", 0), inst("dec", "b", 0)}}));
  EXPECT_TRUE(pairs(*rig.store, h, kVocab.kgs("hasStatus"))
                  .count({inst("dec", "inv", 0), kVocab.revt("Success")}));
  EXPECT_TRUE(pairs(*rig.store, h, task::Vocabulary::rdf("type"))
                  .count({inst("dec", "inv", 0), kVocab.kgs("InverterNodeEvent")}));
}

TEST(Executor, FailureStaysInHistoryButNotInTheKnowledgeBase) {
  Rig rig;
  rig.service->submitJson(taskJson(
      "bad", R"({"type": "Sequence", "name": "root", "children": [)" + sim("a", 2, "F") + "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  auto s = rig.service->get("bad");
  EXPECT_EQ(s.state, task::TaskState::Failed);
  EXPECT_EQ(s.message, "the root node returned Failure");
  EXPECT_EQ(s.ticks, 3u);
  EXPECT_TRUE(s.knowledgeGraph.empty());
  EXPECT_FALSE(graphExists(*rig.store, kVocab.knowledgeGraph("bad")));
  EXPECT_TRUE(graphExists(*rig.store, rig.history("bad")));
  EXPECT_TRUE(pairs(*rig.store, rig.history("bad"), kVocab.kgs("hasStatus"))
                  .count({inst("bad", "a", 2), kVocab.revt("Failure")}));
}

TEST(Executor, PullsQueuedTasksFromTheStoreInOrder) {
  Rig rig;
  rig.service->submitJson(taskJson("first", sim("a", 0)));
  // A task graph written straight into the store (as a SPARQL Update would), not through the
  // service: the executor finds it by its kgs:Queued state.
  {
    task::TaskDescription d;
    d.iri = kVocab.taskIri("second");
    d.state = kVocab.state(task::TaskState::Queued);
    d.tree = bt::NodeSpec{"Sim", "a", {}, {}};
    task::TaskGraphCodec codec;
    auto rdf = codec.toRdf(d);
    auto w = rig.store->write();
    auto g = w.intern(storage::Term::iri(kVocab.taskGraph("second")));
    for (const auto& t : rdf.triples()) w.insert({w.intern(t.s), w.intern(t.p), w.intern(t.o), g});
    w.commit();
  }
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("first").state, task::TaskState::Succeeded);
  EXPECT_EQ(rig.service->get("second").state, task::TaskState::Queued);
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("second").state, task::TaskState::Succeeded);
  EXPECT_EQ(rig.service->get("second").ticks, 1u);
  EXPECT_FALSE(rig.executor->runNext());
}

TEST(Executor, TickLimitFails) {
  ExecutorOptions options;
  options.maxTicksPerTask = 50;
  Rig rig(options);
  rig.service->submitJson(taskJson("slow", sim("a", 1000)));
  ASSERT_TRUE(rig.executor->runNext());
  auto s = rig.service->get("slow");
  EXPECT_EQ(s.state, task::TaskState::Failed);
  EXPECT_EQ(s.ticks, 50u);
}

}  // namespace
}  // namespace rkg::executor::testing

namespace rkg::executor::testing {
namespace {

TEST(Executor, TasksInterruptedByARestartAreFailed) {
  Rig rig;
  rig.service->submitJson(R"({"id": "stale", "tree": {"type": "AlwaysSuccess"}})");
  {  // as if a previous process had pulled it and died
    auto w = rig.store->write();
    auto g = *w.lookup(storage::Term::iri(kVocab.taskGraph("stale")));
    auto t = *w.lookup(storage::Term::iri(kVocab.taskIri("stale")));
    auto p = *w.lookup(storage::Term::iri(kVocab.kgs("hasTaskState")));
    w.erase({t, p, *w.lookup(storage::Term::iri(kVocab.state(task::TaskState::Queued))), g});
    w.insert({t, p, w.intern(storage::Term::iri(kVocab.state(task::TaskState::Executing))), g});
    w.commit();
  }
  rig.executor->start();
  rig.executor->stop();
  auto s = rig.service->get("stale");
  EXPECT_EQ(s.state, task::TaskState::Failed);
  EXPECT_EQ(s.message, "interrupted: the executor restarted");
}

}  // namespace
}  // namespace rkg::executor::testing
