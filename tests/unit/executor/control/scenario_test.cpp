// SPDX-License-Identifier: MIT
// The paper's tasks end to end in the simulator, on the virtual clock: every scenario file
// parses, and each task ends with the object really grasped or really inside its container.
#include "executor/control/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

namespace rkg::executor::control {

namespace {
Scenario scenario(const std::string& name) {
  return Scenario::load(std::string(RKG_SCENARIOS_DIR) + "/" + name + ".json");
}

/// Every servo step's stack, as the controller explored it: the rows it kept are independent
/// (their rank is their number, or the number of motor axes when there are fewer), and rows are
/// pruned only where a scenario's constraints duplicate one another (the parallel-can task's
/// p2l row and the p2p's v row: `duplicates` names such steps).
void expectIndependentStacks(const std::string& name, const ScenarioResult& r,
                             const std::vector<std::string>& duplicates) {
  for (const StepRecord& s : r.steps) {
    if (s.singularValues.empty()) continue;  // not a servo step, or it never explored
    SCOPED_TRACE(name + ": " + s.name);
    const int rows = static_cast<int>(s.finalError.size());
    const int kept = rows - static_cast<int>(s.prunedRows.size());
    EXPECT_EQ(s.rank, std::min(kept, s.axes));
    EXPECT_EQ(static_cast<int>(s.singularValues.size()), std::min(kept, s.axes));
    const bool duplicate =
        std::find(duplicates.begin(), duplicates.end(), s.name) != duplicates.end();
    if (duplicate)
      EXPECT_FALSE(s.prunedRows.empty());
    else
      EXPECT_TRUE(s.prunedRows.empty());
  }
}

const std::vector<std::string> kDuplicateStacks = {
    "p2l(can.centroid, gripper.finger_line) || p2p(gripper.grasp_point, can.centroid)"};

ScenarioResult run(const std::string& name, std::optional<ControlMode> mode = std::nullopt,
                   unsigned seed = 0) {
  RunOptions o;
  o.mode = mode;
  o.seed = seed;
  const ScenarioResult r = runScenario(scenario(name), o);
  std::cout << name << (mode ? std::string(" ") + controlModeName(*mode) : "") << ": " << r.toJson()
            << "\n";
  expectIndependentStacks(name, r, kDuplicateStacks);
  return r;
}
}  // namespace

TEST(Scenario, EveryScenarioFileParses) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(RKG_SCENARIOS_DIR)) {
    if (e.path().extension() != ".json") continue;
    SCOPED_TRACE(e.path().string());
    const Scenario s = Scenario::load(e.path().string());
    EXPECT_FALSE(s.name.empty());
    EXPECT_FALSE(s.task.children.empty());
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(Scenario, RejectsMalformedScripts) {
  EXPECT_THROW(Scenario::fromJson(R"({"scene": "x.json", "task": {"p2p": ["pen.centroid"]}})"),
               ScenarioError);
  EXPECT_THROW(Scenario::fromJson(R"({"scene": "x.json", "task": {"parallel": [{"grasp": {}}]}})"),
               ScenarioError);
  EXPECT_THROW(Scenario::fromJson(R"({"scene": "x.json", "task": {"par": ["pen", "pen.axis"]}})"),
               ScenarioError);
  EXPECT_THROW(Scenario::fromJson(R"({"scene": "x.json", "task": {"dance": {}}})"), ScenarioError);
  EXPECT_THROW(Scenario::fromJson("[1, 2"), ScenarioError);
}

TEST(Scenario, GraspMarkerPenParallel) {
  const auto r = run("grasp_pen_parallel");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.held, "pen");
}

TEST(Scenario, GraspMarkerPenSequence) {
  const auto r = run("grasp_pen_sequence");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.held, "pen");
}

TEST(Scenario, GraspMarkerPenParallelWaypoint) {
  const auto r = run("grasp_pen_parallel", ControlMode::Waypoint);
  EXPECT_TRUE(r.success) << r.reason;
}

TEST(Scenario, GraspCanParallel) {
  const auto r = run("grasp_can_parallel");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.held, "can");
  // The stack is rank-deficient as written (p2l on the finger line = the p2p's v row): the
  // controller keeps the p2l row and drops the p2p's v row, leaving two independent rows.
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps[0].name, kDuplicateStacks[0]);
  EXPECT_EQ(r.steps[0].prunedRows, std::vector<int>{2});
  EXPECT_EQ(r.steps[0].rank, 2);
}

TEST(Scenario, PickAndPlacePenIntoBoxLineToLine) {
  // l2l: both of the held pen's slot points onto the box's long axis (axes vx vy wz).
  for (const auto mode : {ControlMode::Velocity, ControlMode::Waypoint}) {
    const auto r = run("pen_to_box_l2l", mode);
    EXPECT_TRUE(r.success) << controlModeName(mode) << ": " << r.reason;
    EXPECT_EQ(r.containerOfExpected, "box");
    int l2l = 0;
    for (const StepRecord& s : r.steps)
      if (s.name.starts_with("l2l(")) {
        ++l2l;
        EXPECT_EQ(s.status, StepStatus::Success) << s.reason;
        EXPECT_EQ(s.finalError.size(), 2u);
        EXPECT_EQ(s.rank, 2);
        for (double e : s.finalError) EXPECT_LT(std::abs(e), 3.0);
      }
    EXPECT_EQ(l2l, 1);
  }
}

TEST(Scenario, GraspCanSequence) {
  const auto r = run("grasp_can_sequence");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.held, "can");
}

TEST(Scenario, PickAndPlaceLemonIntoBowl) {
  const auto r = run("lemon_to_bowl");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.containerOfExpected, "bowl");
  EXPECT_EQ(r.held, "");
}

TEST(Scenario, PickAndPlaceAppleIntoBasket) {
  const auto r = run("apple_to_basket");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.containerOfExpected, "basket");
}

TEST(Scenario, PickAndPlaceTeabagIntoMug) {
  const auto r = run("teabag_to_mug");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.containerOfExpected, "mug");
}

TEST(Scenario, PickAndPlacePenIntoBox) {
  const auto r = run("pen_to_box");
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.containerOfExpected, "box");
}

TEST(Scenario, PickAndPlacePenIntoBoxParallel) {
  // The box's long axis and its centre servoed together while the held pen hides its middle.
  for (const auto mode : {ControlMode::Velocity, ControlMode::Waypoint}) {
    const auto r = run("pen_to_box_parallel", mode);
    EXPECT_TRUE(r.success) << controlModeName(mode) << ": " << r.reason;
    EXPECT_EQ(r.containerOfExpected, "box");
  }
}

TEST(Scenario, TeabagIntoMugWhenTheMugLeftTheView) {
  // With these seeds the wrist turns so far for the teabag that the mug is out of view after
  // the grasp: the servo searches (sweeps about the tool axis) before it explores.
  for (const auto& [seed, mode] : std::vector<std::pair<unsigned, ControlMode>>{
           {1, ControlMode::Velocity}, {1, ControlMode::Waypoint}, {3, ControlMode::Waypoint}}) {
    const auto r = run("teabag_to_mug", mode, seed);
    EXPECT_TRUE(r.success) << "seed " << seed << " " << controlModeName(mode) << ": " << r.reason;
  }
}

TEST(Scenario, Composition1FruitsAndCandyIntoBasketVelocity) {
  // Three pick-and-place rounds into one basket; fruit already inside occludes its rim.
  const auto r = run("composition_1", ControlMode::Velocity);
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.containerOfExpected, "basket");
}

TEST(Scenario, Composition1FruitsAndCandyIntoBasketWaypoint) {
  const auto r = run("composition_1", ControlMode::Waypoint);
  EXPECT_TRUE(r.success) << r.reason;
}

TEST(Scenario, Composition2DrawerBallBoxVelocity) {
  // The ball is hidden under the cabinet until the drawer is pulled open on its slide.
  const auto r = run("composition_2", ControlMode::Velocity);
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.containerOfExpected, "box");
}

TEST(Scenario, Composition2DrawerBallBoxWaypoint) {
  const auto r = run("composition_2", ControlMode::Waypoint);
  EXPECT_TRUE(r.success) << r.reason;
}

TEST(Scenario, MultipleInsideExpectationsAndPulls) {
  const Scenario s = Scenario::fromJson(R"({"scene": "x.json", "task": {"sequence": [
      {"retreat": {"distance": 0.1, "direction": [-2, 0, 0], "frame": "base"}}]},
      "expect": {"inside": [["a", "b"], ["c", "b"]]}})");
  EXPECT_EQ(s.expect.insideObject, "a");
  ASSERT_EQ(s.expect.moreInside.size(), 1u);
  EXPECT_EQ(s.expect.moreInside[0].first, "c");
  const TaskNode& pull = s.task.children.at(0);
  EXPECT_EQ(pull.frame, drivers::ReferenceFrame::Base);
  EXPECT_DOUBLE_EQ(pull.direction[0], -2);
  EXPECT_THROW(
      Scenario::fromJson(R"({"scene": "x.json", "task": {"retreat": {"direction": [0, 0, 0]}}})"),
      ScenarioError);
  EXPECT_THROW(
      Scenario::fromJson(R"({"scene": "x.json", "task": {"retreat": {"frame": "world"}}})"),
      ScenarioError);
}

TEST(Scenario, EveryPassingTaskAlsoInWaypointMode) {
  for (const char* name : {"grasp_pen_sequence", "grasp_can_parallel", "grasp_can_sequence",
                           "lemon_to_bowl", "apple_to_basket", "teabag_to_mug", "pen_to_box"}) {
    const auto r = run(name, ControlMode::Waypoint);
    EXPECT_TRUE(r.success) << name << ": " << r.reason;
  }
}

TEST(Scenario, RandomisedPosesAndNoise) {
  // Seeded runs move the objects within their scene's jitter ranges and change the noise.
  for (const auto& [name, seed] : std::vector<std::pair<std::string, unsigned>>{
           {"grasp_pen_parallel", 3}, {"grasp_can_parallel", 1}, {"lemon_to_bowl", 2}}) {
    const auto r = run(name, std::nullopt, seed);
    EXPECT_TRUE(r.success) << name << " seed " << seed << ": " << r.reason;
  }
}

TEST(Scenario, ExpectationIsCheckedAgainstTheScene) {
  // The same grasp, but expecting the pen in a container it was never put in: a real outcome
  // check, not the script's own verdict.
  Scenario s = scenario("grasp_pen_parallel");
  s.expect.held.clear();
  s.expect.insideObject = "pen";
  s.expect.insideContainer = "apple";
  const auto r = runScenario(s);
  EXPECT_TRUE(r.scriptSucceeded);
  EXPECT_FALSE(r.success);
}

}  // namespace rkg::executor::control
