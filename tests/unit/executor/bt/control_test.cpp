// SPDX-License-Identifier: MIT
// Sequence and fallback, with memory and reactive: routing, memory and halting.
#include "tests/unit/executor/bt/bt_test_support.h"

namespace rkg::executor::bt::test {
namespace {

using ControlTest = BtTest;

TEST_F(ControlTest, SequenceSucceedsWhenAllChildrenSucceed) {
  Tree t = build(N("Sequence", "seq", {A("a", "S"), A("b", "S"), A("c", "S")}));
  EXPECT_EQ(run(t, 1), "S");
  EXPECT_EQ(observer.ticks.back(), "seq=S{a=S > b=S > c=S}");
}

TEST_F(ControlTest, SequenceStopsAtFirstFailureAndRestartsFromFirstChild) {
  Tree t = build(N("Sequence", "seq", {A("a", "S"), A("b", "F"), A("c", "S")}));
  EXPECT_EQ(run(t, 2), "FF");
  EXPECT_EQ(observer.ticks[0], "seq=F{a=S > b=F}");
  EXPECT_EQ(observer.ticks[1], "seq=F{a=S > b=F}");
  EXPECT_EQ(probe("a").starts, 2);
  EXPECT_EQ(probe("c").starts, 0);
}

TEST_F(ControlTest, SequenceWithMemoryResumesTheRunningChild) {
  Tree t = build(N("Sequence", "seq", {A("a", "S"), A("b", "RRS"), A("c", "S")}));
  EXPECT_EQ(run(t, 3), "RRS");
  EXPECT_EQ(observer.ticks[0], "seq=R{a=S > b=R}");
  EXPECT_EQ(observer.ticks[1], "seq=R{b=R}");
  EXPECT_EQ(observer.ticks[2], "seq=S{b=S > c=S}");
  EXPECT_EQ(probe("a").starts, 1);
  EXPECT_EQ(probe("b").starts, 1);
  EXPECT_EQ(probe("b").runs, 2);
  EXPECT_EQ(probe("b").halts, 0);
}

TEST_F(ControlTest, SequenceStartsANewRunAfterCompleting) {
  Tree t = build(N("Sequence", "seq", {A("a", "S"), A("b", "RS")}));
  EXPECT_EQ(run(t, 4), "RSRS");
  EXPECT_EQ(observer.ticks[2], "seq=R{a=S > b=R}");
  EXPECT_EQ(probe("a").starts, 2);
  EXPECT_EQ(probe("b").starts, 2);
}

TEST_F(ControlTest, ReactiveSequenceReticksEarlierChildrenEveryTick) {
  Tree t = build(N("ReactiveSequence", "seq", {A("a", "S"), A("b", "RRS")}));
  EXPECT_EQ(run(t, 3), "RRS");
  EXPECT_EQ(observer.ticks[1], "seq=R{a=S > b=R}");
  EXPECT_EQ(observer.ticks[2], "seq=S{a=S > b=S}");
  EXPECT_EQ(probe("a").starts, 3);
  EXPECT_EQ(probe("b").starts, 1);
}

TEST_F(ControlTest, ReactiveSequenceHaltsTheRunningChildWhenAnEarlierConditionFails) {
  Tree t = build(N("ReactiveSequence", "seq", {C("ok", "ok"), A("work", "R")}));
  t.blackboard().set("ok", true);
  EXPECT_EQ(run(t, 2), "RR");
  t.blackboard().set("ok", false);
  EXPECT_EQ(run(t, 1), "F");
  EXPECT_EQ(observer.ticks.back(), "seq=F{ok=F} halted[work]");
  EXPECT_EQ(probe("work").halts, 1);
  EXPECT_EQ(probe("work").starts, 1);
  EXPECT_EQ(t.find("work")->status(), Status::Idle);
  // The halted child starts afresh when the condition holds again.
  t.blackboard().set("ok", true);
  EXPECT_EQ(run(t, 1), "R");
  EXPECT_EQ(probe("work").starts, 2);
  EXPECT_EQ(probe("work").halts, 1);
}

TEST_F(ControlTest, ReactiveSequenceHaltsALaterRunningChildWhenAnEarlierOneRunsAgain) {
  Tree t = build(N("ReactiveSequence", "seq", {A("a", "S|R"), A("b", "R")}));
  EXPECT_EQ(run(t, 1), "R");
  EXPECT_EQ(observer.ticks.back(), "seq=R{a=S > b=R}");
  EXPECT_EQ(run(t, 1), "R");
  EXPECT_EQ(observer.ticks.back(), "seq=R{a=R} halted[b]");
  EXPECT_EQ(probe("b").halts, 1);
  EXPECT_EQ(run(t, 1), "R");  // a keeps running; b is not halted twice
  EXPECT_EQ(probe("b").halts, 1);
  EXPECT_EQ(probe("a").runs, 1);
}

TEST_F(ControlTest, FallbackTriesChildrenUntilOneSucceeds) {
  Tree t = build(N("Fallback", "fb", {A("a", "F"), A("b", "S"), A("c", "S")}));
  EXPECT_EQ(run(t, 1), "S");
  EXPECT_EQ(observer.ticks.back(), "fb=S{a=F > b=S}");
  EXPECT_EQ(probe("c").starts, 0);
}

TEST_F(ControlTest, FallbackFailsWhenAllChildrenFail) {
  Tree t = build(N("Fallback", "fb", {A("a", "F"), A("b", "F")}));
  EXPECT_EQ(run(t, 1), "F");
  EXPECT_EQ(observer.ticks.back(), "fb=F{a=F > b=F}");
}

TEST_F(ControlTest, FallbackWithMemoryResumesTheRunningChild) {
  Tree t = build(N("Fallback", "fb", {A("a", "F"), A("b", "RF"), A("c", "RS")}));
  EXPECT_EQ(run(t, 3), "RRS");
  EXPECT_EQ(observer.ticks[0], "fb=R{a=F > b=R}");
  EXPECT_EQ(observer.ticks[1], "fb=R{b=F > c=R}");
  EXPECT_EQ(observer.ticks[2], "fb=S{c=S}");
  EXPECT_EQ(probe("a").starts, 1);
}

TEST_F(ControlTest, ReactiveFallbackHaltsTheRunningChildWhenAnEarlierOneSucceeds) {
  Tree t = build(N("ReactiveFallback", "fb", {C("done", "done"), A("work", "R")}));
  EXPECT_EQ(run(t, 2), "RR");
  EXPECT_EQ(observer.ticks[1], "fb=R{done=F > work=R}");
  t.blackboard().set("done", true);
  EXPECT_EQ(run(t, 1), "S");
  EXPECT_EQ(observer.ticks.back(), "fb=S{done=S} halted[work]");
  EXPECT_EQ(probe("work").halts, 1);
}

TEST_F(ControlTest, HaltingASequenceHaltsOnlyItsRunningChildOnce) {
  Tree t = build(N("Sequence", "seq", {A("a", "S"), A("b", "R"), A("c", "S")}));
  EXPECT_EQ(run(t, 2), "RR");
  t.halt();
  EXPECT_EQ(probe("a").halts, 0);
  EXPECT_EQ(probe("b").halts, 1);
  EXPECT_EQ(probe("c").halts, 0);
  ASSERT_EQ(observer.cancels.size(), 1u);
  EXPECT_EQ(observer.cancels[0], "halted[b, seq]");
  t.halt();  // already idle: nothing more is halted or reported
  EXPECT_EQ(probe("b").halts, 1);
  EXPECT_EQ(observer.cancels.size(), 1u);
  // After a cancellation the tree starts from scratch.
  EXPECT_EQ(run(t, 1), "R");
  EXPECT_EQ(observer.ticks.back(), "seq=R{a=S > b=R}");
}

TEST_F(ControlTest, NestedRunningSubtreesAreHaltedChildrenFirst) {
  Tree t = build(
      N("Sequence", "root",
        {N("Fallback", "fb", {A("a", "F"), N("Sequence", "inner", {A("b", "R")})}), A("c", "S")}));
  EXPECT_EQ(run(t, 1), "R");
  EXPECT_EQ(observer.ticks.back(), "root=R{fb=R{a=F > inner=R{b=R}}}");
  t.halt();
  EXPECT_EQ(observer.cancels.back(), "halted[b, inner, fb, root]");
  EXPECT_EQ(probe("b").halts, 1);
  EXPECT_EQ(probe("a").halts, 0);
  for (const Node* n : t.nodes()) EXPECT_EQ(n->status(), Status::Idle) << n->name();
}

}  // namespace
}  // namespace rkg::executor::bt::test
