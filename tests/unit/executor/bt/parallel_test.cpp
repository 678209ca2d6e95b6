// SPDX-License-Identifier: MIT
// Parallel: thresholds, completed children, halting of the rest.
#include "tests/unit/executor/bt/bt_test_support.h"

namespace rkg::executor::bt::test {
namespace {

using ParallelTest = BtTest;

TEST_F(ParallelTest, ByDefaultAllMustSucceedAndCompletedChildrenAreNotTickedAgain) {
  Tree t = build(N("Parallel", "par", {A("a", "S"), A("b", "RS"), A("c", "RRS")}));
  EXPECT_EQ(run(t, 3), "RRS");
  EXPECT_EQ(observer.ticks[0], "par=R{a=S | b=R | c=R}");
  EXPECT_EQ(observer.ticks[1], "par=R{b=S | c=R}");
  EXPECT_EQ(observer.ticks[2], "par=S{c=S}");
  EXPECT_EQ(probe("a").starts, 1);
}

TEST_F(ParallelTest, ByDefaultOneFailureFailsAndHaltsTheRunningChildren) {
  Tree t = build(N("Parallel", "par", {A("a", "RF"), A("b", "R"), A("c", "R")}));
  EXPECT_EQ(run(t, 2), "RF");
  EXPECT_EQ(observer.ticks[1], "par=F{a=F} halted[b, c]");
  EXPECT_EQ(probe("b").halts, 1);
  EXPECT_EQ(probe("c").halts, 1);
  EXPECT_EQ(probe("a").halts, 0);
}

TEST_F(ParallelTest, SuccessThresholdEndsTheNodeAndHaltsTheOthers) {
  Tree t = build(
      N("Parallel", "par", {A("a", "RS"), A("b", "R"), A("c", "R")}, {{"successThreshold", "1"}}));
  EXPECT_EQ(run(t, 2), "RS");
  EXPECT_EQ(observer.ticks[1], "par=S{a=S} halted[b, c]");
  EXPECT_EQ(probe("b").halts, 1);
  EXPECT_EQ(probe("c").halts, 1);
  EXPECT_EQ(probe("b").runs, 0);  // not ticked in the tick the threshold was met
}

TEST_F(ParallelTest, FailuresBelowTheFailureThresholdAreTolerated) {
  Tree t = build(N("Parallel", "par", {A("a", "F"), A("b", "RS"), A("c", "RS")},
                   {{"successThreshold", "2"}, {"failureThreshold", "2"}}));
  EXPECT_EQ(run(t, 2), "RS");
  EXPECT_EQ(observer.ticks[0], "par=R{a=F | b=R | c=R}");
  EXPECT_EQ(observer.ticks[1], "par=S{b=S | c=S}");
}

TEST_F(ParallelTest, SecondFailureReachesTheFailureThreshold) {
  Tree t = build(N("Parallel", "par", {A("a", "F"), A("b", "RF"), A("c", "R")},
                   {{"successThreshold", "1"}, {"failureThreshold", "2"}}));
  EXPECT_EQ(run(t, 2), "RF");
  EXPECT_EQ(observer.ticks[1], "par=F{b=F} halted[c]");
}

TEST_F(ParallelTest, FailsAsSoonAsSuccessBecomesImpossible) {
  Tree t = build(
      N("Parallel", "par", {A("a", "F"), A("b", "R"), A("c", "R")}, {{"failureThreshold", "3"}}));
  EXPECT_EQ(run(t, 1), "F");
  EXPECT_EQ(observer.ticks[0], "par=F{a=F}");
  EXPECT_EQ(probe("b").starts, 0);
}

TEST_F(ParallelTest, NegativeThresholdsCountFromTheNumberOfChildren) {
  // -2 of 3 children: 2 successes are enough.
  Tree t = build(
      N("Parallel", "par", {A("a", "S"), A("b", "R"), A("c", "S")}, {{"successThreshold", "-2"}}));
  EXPECT_EQ(run(t, 1), "S");
  EXPECT_EQ(observer.ticks[0], "par=S{a=S | b=R | c=S} halted[b]");
}

TEST_F(ParallelTest, ANewRunStartsAfterCompletion) {
  Tree t = build(N("Parallel", "par", {A("a", "S"), A("b", "RS")}));
  EXPECT_EQ(run(t, 4), "RSRS");
  EXPECT_EQ(observer.ticks[2], "par=R{a=S | b=R}");
  EXPECT_EQ(probe("a").starts, 2);
}

TEST_F(ParallelTest, HaltingAParallelHaltsEachRunningChildOnce) {
  Tree t =
      build(N("Sequence", "seq", {N("Parallel", "par", {A("a", "R"), A("b", "S"), A("c", "R")})}));
  EXPECT_EQ(run(t, 3), "RRR");
  t.halt();
  EXPECT_EQ(observer.cancels.back(), "halted[a, c, par, seq]");
  EXPECT_EQ(probe("a").halts, 1);
  EXPECT_EQ(probe("b").halts, 0);
  EXPECT_EQ(probe("c").halts, 1);
  EXPECT_EQ(run(t, 1), "R");  // b runs again in the new run
  EXPECT_EQ(probe("b").starts, 2);
}

TEST_F(ParallelTest, InvalidThresholdsAreRejectedAtBuildTime) {
  for (const char* bad : {"0", "4", "-4", "two"}) {
    try {
      build(N("Parallel", "par", {A("a", "S"), A("b", "S"), A("c", "S")},
              {{"successThreshold", bad}}));
      ADD_FAILURE() << "accepted successThreshold=" << bad;
    } catch (const BuildError& e) {
      EXPECT_NE(std::string(e.what()).find("node 'par' (Parallel)"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("successThreshold"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rkg::executor::bt::test
