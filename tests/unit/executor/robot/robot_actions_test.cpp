// SPDX-License-Identifier: MIT
// Robot action nodes in the simulator: trees from task descriptions grasp and place, lost
// features and driver faults fail with a reason, halting stops the arm, parameters are checked.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/sim_world.h"
#include "executor/bt/errors.h"
#include "executor/robot/robot_actions.h"
#include "executor/task/json_task.h"

namespace rkg::executor::robot {
namespace {

struct Rig {
  explicit Rig(const std::string& scene = "marker_pen.json") {
    SessionOptions o;
    o.scenesDir = RKG_SCENES_DIR;
    o.defaultScene = scene;
    session = std::make_unique<RobotSession>(o);
    registry = bt::NodeRegistry::withBuiltins();
    registerRobotActions(registry, *session);
  }

  task::TaskDescription task(const std::string& json) {
    return task::parseJsonTask(json, task::Vocabulary{}, "t1");
  }

  /// Ticks at 1 Hz, advancing the world between ticks, until the root finishes.
  bt::Status run(bt::Tree& tree, int maxTicks = 120) {
    for (int k = 0; k < maxTicks; ++k) {
      if (k > 0) {
        session->advance(std::chrono::seconds(1));
        clock.advance(std::chrono::seconds(1));
      }
      const bt::Status s = tree.tick();
      ++ticks;
      if (s != bt::Status::Running) return s;
    }
    return bt::Status::Running;
  }

  bt::Tree start(const task::TaskDescription& t) {
    session->beginTask(t);
    return registry.build(*t.tree, {.clock = &clock});
  }

  std::unique_ptr<RobotSession> session;
  bt::NodeRegistry registry;
  bt::VirtualClock clock;
  int ticks = 0;
};

const char* kPenGrasp = R"({"context": "grasp the marker pen", "tree": {"type": "Sequence",
  "name": "root", "children": [
    {"type": "Parallel", "name": "align", "children": [
      {"type": "Servo", "name": "c_par", "params": {"constraint": "par", "points": "gripper.slot pen.axis"}},
      {"type": "Servo", "name": "c_p2p", "params": {"constraint": "p2p", "points": "gripper.grasp_point pen.centroid"}}]},
    {"type": "Approach", "name": "approach", "params": {"object": "pen"}},
    {"type": "Grasp", "name": "grasp"},
    {"type": "Retreat", "name": "retreat"}]}})";

TEST(RobotActions, ParallelConstraintsGraspThePen) {
  Rig rig;
  bt::Tree tree = rig.start(rig.task(kPenGrasp));
  EXPECT_EQ(rig.run(tree), bt::Status::Success);
  EXPECT_EQ(rig.session->heldObject(), "pen");
  const auto& rec = rig.session->records();
  ASSERT_EQ(rec.size(), 5u);
  // The two constraints ran stacked in one controller: same start, same end.
  EXPECT_EQ(rec[0].node, "c_par");
  EXPECT_EQ(rec[1].node, "c_p2p");
  EXPECT_DOUBLE_EQ(rec[0].begin, rec[1].begin);
  EXPECT_DOUBLE_EQ(rec[0].seconds, rec[1].seconds);
  ASSERT_EQ(rec[0].finalError.size(), 1u);  // par: one row
  ASSERT_EQ(rec[1].finalError.size(), 2u);  // p2p: two rows
  for (double e : rec[1].finalError) EXPECT_LT(std::abs(e), 4.0);
  for (const ActionRecord& r : rec) EXPECT_EQ(r.status, control::StepStatus::Success) << r.node;
  // At 1 Hz, one tick per second of the world (plus the first).
  EXPECT_NEAR(rig.ticks, rig.session->now() + 1, 3.0);
}

TEST(RobotActions, KnowledgeBaseShapedPickAndPlace) {
  // The shape of the knowledge base's trees: only points and objects, no tuning parameters.
  Rig rig("apple_basket.json");
  bt::Tree tree = rig.start(rig.task(R"({"context": "move the apple to the basket", "tree":
    {"type": "Sequence", "children": [
      {"type": "Servo", "params": {"constraint": "p2p", "points": "gripper.grasp_point apple.centroid"}},
      {"type": "Approach", "params": {"object": "apple"}},
      {"type": "Grasp"}, {"type": "Retreat"},
      {"type": "Servo", "params": {"constraint": "p2p", "points": "gripper.grasp_point basket.center"}},
      {"type": "Approach", "params": {"object": "basket"}},
      {"type": "Release"}, {"type": "Retreat"}]}})"));
  EXPECT_EQ(rig.run(tree, 200), bt::Status::Success);
  EXPECT_TRUE(rig.session->isInside("apple", "basket"));
}

TEST(RobotActions, LostFeatureFailsWithReason) {
  Rig rig;
  bt::Tree tree = rig.start(rig.task(R"({"tree": {"type": "Servo", "name": "s",
    "params": {"constraint": "p2p", "points": "gripper.grasp_point pen.centroid"}}})"));
  EXPECT_EQ(tree.tick(), bt::Status::Running);
  rig.session->advance(std::chrono::seconds(1));
  // The pen leaves the camera's view.
  rig.session->world().scene().find("pen")->pose.translation().x() += 2.0;
  const bt::Status s = rig.run(tree, 60);
  EXPECT_EQ(s, bt::Status::Failure);
  EXPECT_NE(tree.root().lastError().find("lost"), std::string::npos) << tree.root().lastError();
}

TEST(RobotActions, DriverFaultFailsWithReason) {
  Rig rig;
  bt::Tree tree = rig.start(rig.task(R"({"tree": {"type": "Sequence", "children": [
    {"type": "Approach", "name": "a", "params": {"object": "pen"}}]}})"));
  rig.session->world().arm().emergencyStop();
  EXPECT_EQ(rig.run(tree, 10), bt::Status::Failure);
  EXPECT_FALSE(tree.find("a")->lastError().empty());
}

TEST(RobotActions, HaltStopsTheArm) {
  Rig rig;
  bt::Tree tree = rig.start(rig.task(R"({"tree": {"type": "Servo", "name": "s",
    "params": {"constraint": "p2p", "points": "gripper.grasp_point apple.centroid"}}})"));
  EXPECT_EQ(tree.tick(), bt::Status::Running);
  rig.session->advance(std::chrono::seconds(2));
  EXPECT_EQ(tree.tick(), bt::Status::Running);
  tree.halt();
  const drivers::Pose before = rig.session->world().arm().toolPose();
  rig.session->advance(std::chrono::seconds(1));
  const drivers::Pose after = rig.session->world().arm().toolPose();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(before.position[i], after.position[i], 1e-6);
  for (double v : rig.session->world().arm().jointState().velocity) EXPECT_NEAR(v, 0, 1e-9);
  EXPECT_EQ(rig.session->records().back().reason, "halted");
}

TEST(RobotActions, ParametersAreChecked) {
  Rig rig;
  auto build = [&](const std::string& params) {
    auto j = rig.task(R"({"tree": {"type": "Servo", "params": )" + params + "}}");
    return rig.registry.build(*j.tree);
  };
  EXPECT_THROW(build(R"({"constraint": "p3p", "points": "a.b c.d"})"), bt::BuildError);
  EXPECT_THROW(build(R"({"constraint": "p2p", "points": "a.b"})"), bt::BuildError);
  EXPECT_THROW(build(R"({"constraint": "p2p"})"), bt::BuildError);
  EXPECT_THROW(build(R"({"constraint": "par", "points": "1,2 pen.axis"})"), bt::BuildError);
  EXPECT_THROW(build(R"({"constraint": "p2p", "points": "a.b c.d", "axes": "vq"})"),
               bt::BuildError);
  EXPECT_THROW(build(R"({"constraint": "p2p", "points": "a.b c.d", "speed": 1})"), bt::BuildError);
  EXPECT_NO_THROW(build(R"({"constraint": "p2p", "points": "313,324 basket.center"})"));
  EXPECT_NO_THROW(build(R"({"constraint": "par", "points": "1,2,3,4 pen.axis"})"));
  auto retreat = [&](const std::string& params) {
    auto j = rig.task(R"({"tree": {"type": "Retreat", "params": )" + params + "}}");
    return rig.registry.build(*j.tree);
  };
  EXPECT_THROW(retreat(R"({"direction": "0 0 0"})"), bt::BuildError);
  EXPECT_THROW(retreat(R"({"direction": "1 0"})"), bt::BuildError);
  EXPECT_THROW(retreat(R"({"direction": "-1 0 0", "frame": "world"})"), bt::BuildError);
  EXPECT_NO_THROW(retreat(R"({"distance": 0.13, "direction": "-1 0 0", "frame": "base"})"));
  const control::ConstraintSpec c = parseConstraint("p2l", "can.centroid gripper.finger_line");
  EXPECT_EQ(formatPoints(c), "can.centroid gripper.finger_line");
  EXPECT_EQ(formatPoints(parseConstraint("p2p", "313,324.5 box.center")), "313,324.5 box.center");
}

TEST(RobotActions, SceneChosenByTheTreesObjects) {
  Rig rig;
  task::TaskDescription t =
      rig.task(R"({"tree": {"type": "Approach", "params": {"object": "lemon"}}})");
  const std::string lemon = rig.session->chooseScene(t);
  EXPECT_NE(drivers::sim::Scene::load(lemon).find("lemon"), nullptr) << lemon;
  t = rig.task(R"({"tree": {"type": "Sequence", "children": [
    {"type": "Approach", "params": {"object": "lemon"}},
    {"type": "Approach", "params": {"object": "bowl"}}]}})");
  EXPECT_NE(rig.session->chooseScene(t).find("lemon_bowl.json"), std::string::npos);
  t.scene = "pen_box.json";
  EXPECT_EQ(rig.session->chooseScene(t), "pen_box.json");
  task::TaskDescription pen = rig.task(kPenGrasp);
  EXPECT_NE(rig.session->chooseScene(pen).find("marker_pen.json"), std::string::npos);
}

}  // namespace
}  // namespace rkg::executor::robot
