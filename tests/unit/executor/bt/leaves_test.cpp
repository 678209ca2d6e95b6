// SPDX-License-Identifier: MIT
// Leaves (stateful actions, simple actions, conditions), the blackboard and the tree's tick.
#include "tests/unit/executor/bt/bt_test_support.h"

namespace rkg::executor::bt::test {
namespace {

using LeafTest = BtTest;

TEST_F(LeafTest, SleepRunsForItsDurationOnTheTreeClockThenSucceeds) {
  Tree t = build(N("Sleep", "nap", {}, {{"sleepMs", "2500"}}));
  EXPECT_EQ(run(t, 3), "RRR");   // ticks at 0 s, 1 s, 2 s
  EXPECT_EQ(run(t, 1), "S");     // 3 s >= 2.5 s
  EXPECT_EQ(run(t, 4), "RRRS");  // a new run measures from its own start
  // Halted while Running, the next run starts over.
  EXPECT_EQ(run(t, 2), "RR");
  t.halt();
  EXPECT_EQ(run(t, 2, std::chrono::milliseconds(1250)), "RR");  // at T and T + 1.25 s
  EXPECT_EQ(run(t, 1), "S");                                    // T + 2.5 s: done
  EXPECT_THROW(build(N("Sleep", "nap")), BuildError);
  EXPECT_THROW(build(N("Sleep", "nap", {}, {{"sleepMs", "0"}})), BuildError);
  EXPECT_THROW(build(N("Sleep", "nap", {}, {{"sleepMs", "soon"}})), BuildError);
}

TEST_F(LeafTest, StatefulActionStartsRunsAndIsHaltedOnce) {
  Tree t = build(A("servo", "RRRS"));
  EXPECT_EQ(run(t, 2), "RR");
  EXPECT_EQ(probe("servo").starts, 1);
  EXPECT_EQ(probe("servo").runs, 1);
  t.halt();
  EXPECT_EQ(probe("servo").halts, 1);
  t.halt();
  EXPECT_EQ(probe("servo").halts, 1);
  EXPECT_EQ(run(t, 4), "RRRS");  // a new run starts with onStart
  EXPECT_EQ(probe("servo").starts, 2);
  t.halt();  // completed: not halted
  EXPECT_EQ(probe("servo").halts, 1);
}

TEST_F(LeafTest, StatefulActionCompletingInOnStartIsNeverRunning) {
  Tree t = build(A("open", "S"));
  EXPECT_EQ(run(t, 3), "SSS");
  EXPECT_EQ(probe("open").starts, 3);
  EXPECT_EQ(probe("open").runs, 0);
}

class ThrowingAction final : public StatefulAction {
 public:
  Status onStart(TickContext&) override { return Status::Running; }
  Status onRunning(TickContext&) override { throw std::runtime_error("camera lost"); }
  void onHalted(TickContext&) override { ++halts; }
  int halts = 0;
};

TEST_F(LeafTest, StatefulActionExceptionIsAFailureWithoutHalt) {
  ThrowingAction* action = nullptr;
  registry.addStatefulAction("Throwing", [&](const NodeSpec&) {
    auto a = std::make_unique<ThrowingAction>();
    action = a.get();
    return a;
  });
  Tree t = build(N("Throwing", "servo"));
  EXPECT_EQ(run(t, 2), "RF");
  EXPECT_EQ(t.find("servo")->lastError(), "camera lost");
  EXPECT_EQ(action->halts, 0);
  t.halt();
  EXPECT_EQ(action->halts, 0);
}

TEST_F(LeafTest, SimpleActionSeesItsParametersAndIsHaltedWhileRunning) {
  int halts = 0;
  registry.addAction(
      "Count",
      [](TickContext& ctx, const NodeParams& p) {
        int& n = *ctx.blackboard().find<int>("n");
        ++n;
        return n >= p.getInt("until", 0) ? Status::Success : Status::Running;
      },
      [&](TickContext&, const NodeParams&) { ++halts; }, std::vector<std::string>{"until"});
  Tree t = build(N("Count", "count", {}, {{"until", "3"}}));
  t.blackboard().set("n", 0);
  EXPECT_EQ(run(t, 3), "RRS");
  EXPECT_EQ(halts, 0);
  t.blackboard().set("n", 0);
  EXPECT_EQ(run(t, 1), "R");
  t.halt();
  EXPECT_EQ(halts, 1);
}

TEST_F(LeafTest, ConditionReflectsItsPredicate) {
  Tree t = build(C("grasped", "grasped"));
  EXPECT_EQ(run(t, 1), "F");
  t.blackboard().set("grasped", true);
  EXPECT_EQ(run(t, 1), "S");
}

TEST_F(LeafTest, ConditionExceptionIsAFailure) {
  registry.addCondition("Strict", [](TickContext& ctx, const NodeParams&) {
    return ctx.blackboard().get<bool>("missing");
  });
  Tree t = build(N("Strict", "strict"));
  EXPECT_EQ(run(t, 1), "F");
  EXPECT_NE(t.find("strict")->lastError().find("missing"), std::string::npos);
}

TEST_F(LeafTest, AlwaysSuccessAndAlwaysFailure) {
  Tree t = build(N("Sequence", "seq",
                   {N("AlwaysSuccess", "yes"), N("Inverter", "not", {N("AlwaysFailure", "no")})}));
  EXPECT_EQ(run(t, 1), "S");
}

TEST_F(LeafTest, AnActionReturningIdleBreaksTheContractAndHaltsTheTree) {
  registry.addAction("Idle", [](TickContext&, const NodeParams&) { return Status::Idle; });
  Tree t = build(N("Parallel", "par", {A("a", "R"), N("Idle", "idle")}));
  EXPECT_THROW(t.tick(), TickError);
  EXPECT_EQ(probe("a").halts, 1);
  EXPECT_EQ(t.status(), Status::Idle);
  EXPECT_EQ(t.tickCount(), 1u);
}

TEST_F(LeafTest, TickingAfterCompletionStartsANewRun) {
  Tree t = build(N("Sequence", "seq", {A("a", "RS")}));
  EXPECT_EQ(run(t, 2), "RS");
  EXPECT_EQ(t.status(), Status::Success);
  EXPECT_EQ(t.tickCount(), 2u);
  EXPECT_EQ(run(t, 1), "R");
}

TEST(BlackboardTest, StoresTypedValues) {
  struct Pose {
    double x, y, z;
  };
  Blackboard bb;
  EXPECT_FALSE(bb.contains("apple"));
  bb.set("apple", Pose{0.1, 0.2, 0.3});
  bb.set("features", std::vector<double>{412.5, 198.0});
  ASSERT_NE(bb.find<Pose>("apple"), nullptr);
  EXPECT_EQ(bb.get<Pose>("apple").y, 0.2);
  EXPECT_EQ(bb.find<int>("apple"), nullptr);
  EXPECT_EQ(bb.get<std::vector<double>>("features").size(), 2u);
  EXPECT_EQ(bb.typeOf("features"), typeid(std::vector<double>));
  EXPECT_EQ(bb.typeOf("nothing"), typeid(void));
  EXPECT_EQ(bb.getOr<int>("nothing", 7), 7);
  EXPECT_EQ(bb.size(), 2u);
  EXPECT_EQ(bb.keys(), (std::vector<std::string>{"apple", "features"}));
}

TEST(BlackboardTest, ReplacingChangesTheTypeAndErrorsNameTheKey) {
  Blackboard bb;
  bb.set("x", 1);
  *bb.find<int>("x") += 1;
  EXPECT_EQ(bb.get<int>("x"), 2);
  bb.set("x", std::string("one"));
  EXPECT_EQ(bb.get<std::string>("x"), "one");
  try {
    (void)bb.get<int>("x");
    FAIL();
  } catch (const BlackboardError& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos);
  }
  EXPECT_THROW((void)bb.get<int>("y"), BlackboardError);
  EXPECT_TRUE(bb.erase("x"));
  EXPECT_FALSE(bb.erase("x"));
  EXPECT_EQ(bb.size(), 0u);
}

TEST(ParamsTest, TypedReadersParseAndReject) {
  NodeParams p{{"n", "42"}, {"plus", "+3"}, {"d", "2.5e-1"}, {"b", "true"}, {"s", "hello world"}};
  EXPECT_EQ(p.getInt("n"), 42);
  EXPECT_EQ(p.getInt("plus"), 3);
  EXPECT_EQ(p.getInt("absent", -1), -1);
  EXPECT_DOUBLE_EQ(*p.getDouble("d"), 0.25);
  EXPECT_DOUBLE_EQ(*p.getDouble("n"), 42.0);
  EXPECT_EQ(p.getBool("b"), true);
  EXPECT_EQ(p.getString("s"), "hello world");
  EXPECT_THROW((void)p.getInt("d"), BuildError);
  EXPECT_THROW((void)p.getInt("s"), BuildError);
  EXPECT_THROW((void)p.getBool("n"), BuildError);
  EXPECT_THROW((void)p.getDouble("s"), BuildError);
}

TEST(ClockTest, VirtualClockMovesOnlyWhenTold) {
  VirtualClock c(Clock::TimePoint{std::chrono::seconds(10)});
  EXPECT_EQ(c.now(), Clock::TimePoint{std::chrono::seconds(10)});
  c.advance(std::chrono::milliseconds(1500));
  EXPECT_EQ(c.now(), Clock::TimePoint{std::chrono::milliseconds(11500)});
  c.set(Clock::TimePoint{});
  EXPECT_EQ(c.now().time_since_epoch().count(), 0);
  const Clock::TimePoint before = SteadyClock::instance().now();
  const Clock::TimePoint after = SteadyClock::instance().now();
  EXPECT_LE(before, after);
}

}  // namespace
}  // namespace rkg::executor::bt::test
