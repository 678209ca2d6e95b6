// SPDX-License-Identifier: MIT
// Halts as events: a running node halted because its parent completed, because a Timeout
// expired, or because the tree was cancelled becomes <node>_h<tick> with kgs:hasStatus
// revt:Halted and kgs:haltedBy the tick instance that halted it; the abstraction keeps it.
#include <gtest/gtest.h>

#include "core_test_support.h"
#include "executor/bt/clock.h"

namespace rkg::executor::testing {
namespace {

using P = std::set<std::pair<std::string, std::string>>;
using task::Vocabulary;

std::string sim(const std::string& name, int running) {
  return R"({"type": "Sim", "name": ")" + name + R"(", "params": {"running": )" +
         std::to_string(running) + "}}";
}

std::string taskJson(const std::string& id, const std::string& tree) {
  return R"({"id": ")" + id + R"(", "actor": "robot_1", "tickRate": 1000, "tree": )" + tree + "}";
}

std::string halt(const std::string& task, const std::string& name, int tick) {
  return kVocab.revt(task + "_" + name + "_h" + std::to_string(tick));
}

/// The halt events of a graph: (event, status) pairs whose status is revt:Halted.
P halted(storage::QuadStore& store, const std::string& graph) {
  P out;
  for (const auto& [e, s] : pairs(store, graph, kVocab.kgs("hasStatus")))
    if (s == kVocab.revt("Halted")) out.emplace(e, s);
  return out;
}

TEST(Halts, AParallelThatSucceedsHaltsItsRunningChild) {
  Rig rig;
  rig.service->submitJson(
      taskJson("hp", R"({"type": "Parallel", "name": "par", "params": {"successThreshold": 1},
                 "children": [)" +
                         sim("a", 2) + "," + sim("b", 5) + "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("hp").state, task::TaskState::Succeeded);
  const std::string h = rig.history("hp");
  // Ticks 0, 1: a R, b R. Tick 2: a S reaches the threshold, par S halts b (not ticked).
  const std::string H = kVocab.revt("Halted");
  EXPECT_EQ(halted(*rig.store, h), (P{{halt("hp", "b", 2), H}}));
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("haltedBy")),
            (P{{halt("hp", "b", 2), inst("hp", "par", 2)}}));
  // Typed, indexed, timed and linked from its node like a tick instance.
  EXPECT_TRUE(pairs(*rig.store, h, Vocabulary::rdf("type"))
                  .count({halt("hp", "b", 2), kVocab.kgs("ActionNodeEvent")}));
  EXPECT_TRUE(pairs(*rig.store, h, kVocab.kgs("tickIndex")).count({halt("hp", "b", 2), "2"}));
  EXPECT_TRUE(pairs(*rig.store, h, Vocabulary::sem("hasTimeStamp"))
                  .count({halt("hp", "b", 2), "2023-11-14T22:13:20.002Z"}));
  EXPECT_TRUE(pairs(*rig.store, h, Vocabulary::sem("hasActor"))
                  .count({halt("hp", "b", 2), kVocab.kgr("robot_1")}));
  EXPECT_TRUE(pairs(*rig.store, h, Vocabulary::sem("hasSubEvent"))
                  .count({node("hp", "b"), halt("hp", "b", 2)}));
  // b was not ticked in tick 2, so it has no tick instance there.
  EXPECT_FALSE(pairs(*rig.store, h, kVocab.kgs("hasStatus")).count({inst("hp", "b", 2), H}));

  // The abstract view keeps the halt (ticks 0-1 are one run, tick 2 another).
  const std::string kb = kVocab.knowledgeGraph("hp");
  EXPECT_EQ(halted(*rig.store, kb), (P{{halt("hp", "b", 2), H}}));
  EXPECT_EQ(pairs(*rig.store, kb, kVocab.kgs("haltedBy")),
            (P{{halt("hp", "b", 2), inst("hp", "par", 2)}}));
  EXPECT_TRUE(pairs(*rig.store, kb, kVocab.kgs("repeatCount")).count({halt("hp", "b", 2), "1"}));
}

TEST(Halts, AnExpiredTimeoutHaltsItsChild) {
  Rig rig;
  rig.service->submitJson(
      taskJson("ht", R"({"type": "Timeout", "name": "limit", "params": {"timeoutMs": 3},
                          "children": [)" +
                         sim("a", 100) + "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("ht").state, task::TaskState::Failed);
  const std::string h = rig.history("ht");
  EXPECT_EQ(halted(*rig.store, h), (P{{halt("ht", "a", 3), kVocab.revt("Halted")}}));
  EXPECT_EQ(pairs(*rig.store, h, kVocab.kgs("haltedBy")),
            (P{{halt("ht", "a", 3), inst("ht", "limit", 3)}}));
  EXPECT_TRUE(pairs(*rig.store, h, kVocab.kgs("hasStatus"))
                  .count({inst("ht", "limit", 3), kVocab.revt("Failure")}));
}

TEST(Halts, NoHaltEventsWhenNothingIsHalted) {
  Rig rig;
  rig.service->submitJson(
      taskJson("hn", R"({"type": "Sequence", "name": "root", "children": [)" + sim("a", 1) + "]}"));
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(halted(*rig.store, rig.history("hn")), P{});
  EXPECT_EQ(pairs(*rig.store, rig.history("hn"), kVocab.kgs("haltedBy")), P{});
}

/// Forwards ticks and cancellations to a conceptualizer (what the executor's recorder does).
class Forward final : public bt::TickObserver {
 public:
  explicit Forward(Conceptualizer& c) : c_(c) {}
  void onTick(const bt::TickTrace& t) override { c_.conceptualize(t, kWallStart); }
  void onHalt(const bt::TickTrace& t) override { c_.conceptualize(t, kWallStart + 5); }

 private:
  Conceptualizer& c_;
};

TEST(Halts, ACancellationHaltsEveryRunningNodeWithoutACause) {
  TempStore store;
  StoreEventWriter writer(*store, StoreEventWriter::Mode::PerTick);
  bt::NodeRegistry registry = simRegistry();
  bt::VirtualClock clock;
  bt::NodeSpec spec{"Sequence", "root", {}, {{"Sim", "a", {{"running", "9"}}, {}}}};
  const std::string g = "urn:test:history";
  Conceptualizer c({g,
                    "urn:test:robot",
                    "",
                    {"urn:test:root", "urn:test:a"},
                    {kVocab.kgs("SequenceNodeEvent"), kVocab.kgs("ActionNodeEvent")}},
                   writer);
  Forward forward(c);
  bt::Tree tree = registry.build(spec, {.clock = &clock, .observer = &forward});
  ASSERT_EQ(tree.tick(), bt::Status::Running);
  ASSERT_EQ(tree.tick(), bt::Status::Running);
  tree.halt();
  writer.flush();
  // Children first; the cancellation's tick index is the tick that never ran.
  const std::string H = kVocab.revt("Halted");
  EXPECT_EQ(halted(*store, g), (P{{"urn:test:a_h2", H}, {"urn:test:root_h2", H}}));
  EXPECT_EQ(pairs(*store, g, kVocab.kgs("haltedBy")), P{});
  EXPECT_TRUE(pairs(*store, g, Vocabulary::sem("hasTimeStamp"))
                  .count({"urn:test:a_h2", "2023-11-14T22:13:20.005Z"}));
  EXPECT_EQ(c.ticks(), 2u);
  EXPECT_EQ(c.events(), 6u);
  EXPECT_EQ(writer.stats().commits, 3u);
  // Halting a tree that is not running writes nothing.
  tree.halt();
  writer.flush();
  EXPECT_EQ(writer.stats().commits, 3u);
}

}  // namespace
}  // namespace rkg::executor::testing
