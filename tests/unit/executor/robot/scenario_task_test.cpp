// SPDX-License-Identifier: MIT
// Scenario files run as tasks through the executor into a store: tick events, constraint
// events, the knowledge-base experience.
#include <gtest/gtest.h>

#include <filesystem>

#include "executor/robot/scenario_task.h"

namespace rkg::executor::robot {
namespace {

namespace fs = std::filesystem;

struct TempStore {
  TempStore() {
    dir = fs::temp_directory_path() /
          ("rkg_robot_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir);
    store = std::make_unique<storage::QuadStore>((dir / "t.db").string());
  }
  ~TempStore() {
    store.reset();
    fs::remove_all(dir);
  }
  static inline int counter = 0;
  fs::path dir;
  std::unique_ptr<storage::QuadStore> store;
};

TEST(ScenarioTask, TreeOfAScript) {
  const control::Scenario s =
      control::Scenario::load(std::string(RKG_SCENARIOS_DIR) + "/pen_to_box.json");
  const bt::NodeSpec tree = scenarioTree(s.task);
  ASSERT_EQ(tree.type, "Sequence");
  ASSERT_EQ(tree.children.size(), 10u);
  EXPECT_EQ(tree.children[0].type, "Parallel");
  ASSERT_EQ(tree.children[0].children.size(), 2u);
  EXPECT_EQ(*tree.children[0].children[0].params.find("points"), "gripper.slot pen.axis");
  EXPECT_EQ(*tree.children[4].params.find("points"), "313,324 box.centroid");
  EXPECT_EQ(*tree.children[4].params.find("axes"), "vx vy");
  EXPECT_EQ(*tree.children[4].params.find("tolerance"), "20");
  EXPECT_EQ(*tree.children[7].params.find("path"), "down");
  EXPECT_EQ(*tree.children[7].params.find("reach"), "-0.05");
  EXPECT_EQ(tree.children[9].params.find("direction"), nullptr);  // back along the tool axis
  // A drawer pulled along its slide: a base-frame retreat.
  const control::Scenario drawer =
      control::Scenario::load(std::string(RKG_SCENARIOS_DIR) + "/composition_2.json");
  const bt::NodeSpec pull = scenarioTree(drawer.task).children[3];
  EXPECT_EQ(pull.type, "Retreat");
  EXPECT_EQ(*pull.params.find("direction"), "-1 0 0");
  EXPECT_EQ(*pull.params.find("frame"), "base");
}

TEST(ScenarioTask, GraspPenRunsThroughTheExecutor) {
  TempStore db;
  const control::Scenario s =
      control::Scenario::load(std::string(RKG_SCENARIOS_DIR) + "/grasp_pen_parallel.json");
  SimulateOptions o;
  o.scenesDir = RKG_SCENES_DIR;
  o.taskId = "pen1";
  const SimulateResult r = simulateScenario(s, *db.store, o);
  EXPECT_TRUE(r.success) << r.toJson();
  EXPECT_EQ(r.state, "Succeeded");
  EXPECT_EQ(r.held, "pen");
  EXPECT_GT(r.ticks, 5u);
  EXPECT_GT(r.historyQuads, 10 * r.ticks);
  EXPECT_GE(r.constraintEvents, 2u);
  EXPECT_EQ(r.knowledgeGraph, "https://w3id.org/rkg/graph/kb/pen1");
  EXPECT_EQ(r.steps.size(), 5u);
  // The same id again is refused before anything runs.
  EXPECT_THROW(simulateScenario(s, *db.store, o), std::runtime_error);
}

TEST(ScenarioTask, UnmetExpectationIsNoSuccess) {
  TempStore db;
  control::Scenario s =
      control::Scenario::load(std::string(RKG_SCENARIOS_DIR) + "/grasp_pen_parallel.json");
  s.expect.held = "apple";
  SimulateOptions o;
  o.scenesDir = RKG_SCENES_DIR;
  const SimulateResult r = simulateScenario(s, *db.store, o);
  EXPECT_EQ(r.state, "Succeeded");
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, "expected to hold apple");
}

}  // namespace
}  // namespace rkg::executor::robot
