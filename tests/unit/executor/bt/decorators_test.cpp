// SPDX-License-Identifier: MIT
// Decorators: Inverter, ForceSuccess/ForceFailure, Retry and Repeat counts, Timeout on the
// virtual clock, and halting through decorators.
#include "tests/unit/executor/bt/bt_test_support.h"

namespace rkg::executor::bt::test {
namespace {

using DecoratorTest = BtTest;
using std::chrono::milliseconds;

TEST_F(DecoratorTest, InverterSwapsSuccessAndFailureAndPassesRunning) {
  Tree t = build(N("Inverter", "inv", {A("a", "RS|F")}));
  EXPECT_EQ(run(t, 3), "RFS");
  EXPECT_EQ(observer.ticks[1], "inv=F{a=S}");
  EXPECT_EQ(observer.ticks[2], "inv=S{a=F}");
}

TEST_F(DecoratorTest, ForceSuccessAndForceFailure) {
  Tree s = build(N("ForceSuccess", "fs", {A("a", "RF")}));
  EXPECT_EQ(run(s, 2), "RS");
  Tree f = build(N("ForceFailure", "ff", {A("b", "RS")}));
  EXPECT_EQ(run(f, 2), "RF");
}

TEST_F(DecoratorTest, RetryGivesUpAfterNumAttemptsRuns) {
  Tree t = build(N("Retry", "retry", {A("a", "F")}, {{"numAttempts", "3"}}));
  EXPECT_EQ(run(t, 3), "RRF");
  EXPECT_EQ(probe("a").starts, 3);
  EXPECT_EQ(observer.ticks[0], "retry=R{a=F}");
  // The count starts over with the next run.
  EXPECT_EQ(run(t, 3), "RRF");
  EXPECT_EQ(probe("a").starts, 6);
}

TEST_F(DecoratorTest, RetryStopsAtTheFirstSuccess) {
  Tree t = build(N("Retry", "retry", {A("a", "F|RS")}, {{"numAttempts", "5"}}));
  EXPECT_EQ(run(t, 3), "RRS");
  EXPECT_EQ(probe("a").starts, 2);
  EXPECT_EQ(probe("a").halts, 0);
}

TEST_F(DecoratorTest, RetryWithMinusOneRetriesForever) {
  Tree t = build(N("Retry", "retry", {A("a", "F")}, {{"numAttempts", "-1"}}));
  EXPECT_EQ(run(t, 20), std::string(20, 'R'));
  EXPECT_EQ(probe("a").starts, 20);
}

TEST_F(DecoratorTest, RepeatRunsTheChildNumCyclesTimes) {
  Tree t = build(N("Repeat", "rep", {A("a", "S")}, {{"numCycles", "3"}}));
  EXPECT_EQ(run(t, 3), "RRS");
  EXPECT_EQ(probe("a").starts, 3);
}

TEST_F(DecoratorTest, RepeatCountsCyclesOfRunningChildren) {
  Tree t = build(N("Repeat", "rep", {A("a", "RS")}, {{"numCycles", "2"}}));
  EXPECT_EQ(run(t, 4), "RRRS");
  EXPECT_EQ(probe("a").starts, 2);
  EXPECT_EQ(probe("a").runs, 2);
}

TEST_F(DecoratorTest, RepeatStopsAtTheFirstFailure) {
  Tree t = build(N("Repeat", "rep", {A("a", "S|F")}, {{"numCycles", "5"}}));
  EXPECT_EQ(run(t, 2), "RF");
  EXPECT_EQ(run(t, 1), "F");  // the next run starts counting again; the child keeps failing
  EXPECT_EQ(probe("a").starts, 3);
}

TEST_F(DecoratorTest, TimeoutFailsAndHaltsTheChildOnTheVirtualClock) {
  Tree t = build(N("Timeout", "to", {A("a", "R")}, {{"timeoutMs", "2500"}}));
  EXPECT_EQ(run(t, 3), "RRR");  // ticks at 0 s, 1 s, 2 s
  EXPECT_EQ(probe("a").halts, 0);
  EXPECT_EQ(run(t, 1), "F");  // 3 s ≥ 2.5 s: the child is halted, not ticked
  EXPECT_EQ(observer.ticks.back(), "to=F halted[a]");
  EXPECT_EQ(probe("a").halts, 1);
  EXPECT_EQ(probe("a").starts + probe("a").runs, 3);
}

TEST_F(DecoratorTest, TimeoutDeadlineIsInclusive) {
  Tree t = build(N("Timeout", "to", {A("a", "R")}, {{"timeoutMs", "2000"}}));
  EXPECT_EQ(run(t, 3), "RRF");
}

TEST_F(DecoratorTest, TimeoutPassesAResultReachedInTimeAndRestartsItsClock) {
  Tree t = build(N("Timeout", "to", {A("a", "RRS")}, {{"timeoutMs", "2500"}}));
  EXPECT_EQ(run(t, 3), "RRS");  // done at 2 s
  clock.advance(std::chrono::hours(1));
  EXPECT_EQ(run(t, 3), "RRS");  // a new run measures from its own start
  EXPECT_EQ(probe("a").halts, 0);
}

TEST_F(DecoratorTest, TimeoutReadsOnlyTheInjectedClock) {
  Tree t = build(N("Timeout", "to", {A("a", "R")}, {{"timeoutMs", "1"}}));
  EXPECT_EQ(run(t, 50, Clock::Duration::zero()), std::string(50, 'R'));
  clock.advance(milliseconds(1));
  EXPECT_EQ(run(t, 1), "F");
}

TEST_F(DecoratorTest, TimeoutAcceptsFractionalMilliseconds) {
  Tree t = build(N("Timeout", "to", {A("a", "R")}, {{"timeoutMs", "0.5"}}));
  EXPECT_EQ(run(t, 2, std::chrono::microseconds(499)), "RR");
  EXPECT_EQ(run(t, 1), "F");
}

TEST_F(DecoratorTest, HaltPassesThroughEveryDecoratorOnce) {
  for (const char* type :
       {"Inverter", "ForceSuccess", "ForceFailure", "Retry", "Repeat", "Timeout"}) {
    NodeParams params;
    if (std::string(type) == "Retry") params.set("numAttempts", "2");
    if (std::string(type) == "Repeat") params.set("numCycles", "2");
    if (std::string(type) == "Timeout") params.set("timeoutMs", "100000");
    Tree t = build(N(type, "dec", {A("a", "R")}, params));
    EXPECT_EQ(run(t, 2), "RR") << type;
    t.halt();
    EXPECT_EQ(probe("a").halts, 1) << type;
    EXPECT_EQ(observer.cancels.back(), "halted[a, dec]") << type;
    t.halt();
    EXPECT_EQ(probe("a").halts, 1) << type;
  }
}

TEST_F(DecoratorTest, RetryForgetsItsFailuresWhenHalted) {
  Tree t = build(N("Retry", "retry", {A("a", "F|F|R")}, {{"numAttempts", "3"}}));
  EXPECT_EQ(run(t, 3), "RRR");  // two failures, third attempt running
  t.halt();
  EXPECT_EQ(run(t, 3), "RRR");  // three more attempts are allowed (a keeps running)
  EXPECT_EQ(probe("a").starts, 4);
}

TEST_F(DecoratorTest, CountsMustBePositiveOrMinusOne) {
  for (const char* bad : {"0", "-2", "x", ""}) {
    EXPECT_THROW(build(N("Retry", "r", {A("a", "S")}, {{"numAttempts", bad}})), BuildError) << bad;
    EXPECT_THROW(build(N("Repeat", "r", {A("a", "S")}, {{"numCycles", bad}})), BuildError) << bad;
  }
  EXPECT_THROW(build(N("Retry", "r", {A("a", "S")})), BuildError);
  EXPECT_THROW(build(N("Timeout", "t", {A("a", "S")})), BuildError);
  EXPECT_THROW(build(N("Timeout", "t", {A("a", "S")}, {{"timeoutMs", "0"}})), BuildError);
  EXPECT_THROW(build(N("Timeout", "t", {A("a", "S")}, {{"timeoutMs", "nan"}})), BuildError);
  EXPECT_THROW(build(N("Timeout", "t", {A("a", "S")}, {{"timeoutMs", "inf"}})), BuildError);
  EXPECT_THROW(build(N("Timeout", "t", {A("a", "S")}, {{"timeoutMs", "1e13"}})), BuildError);
}

}  // namespace
}  // namespace rkg::executor::bt::test
