// SPDX-License-Identifier: MIT
// Robot action nodes in the simulator: trees from task descriptions grasp and place, lost
// features and driver faults fail with a reason, halting stops the arm, parameters are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "drivers/sim/sim_workcell.h"
#include "executor/bt/errors.h"
#include "executor/robot/robot_actions.h"
#include "executor/task/json_task.h"

namespace rkg::executor::robot {
namespace {

/// The kinematic simulator behind the session (tests reach into it; the session does not).
drivers::sim::SimWorld& simWorld(RobotSession& session) {
  return dynamic_cast<drivers::sim::KinematicWorkcell&>(session.workcell()).world();
}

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
  simWorld(*rig.session).scene().find("pen")->pose.translation().x() += 2.0;
  const bt::Status s = rig.run(tree, 60);
  EXPECT_EQ(s, bt::Status::Failure);
  EXPECT_NE(tree.root().lastError().find("lost"), std::string::npos) << tree.root().lastError();
}

TEST(RobotActions, DriverFaultFailsWithReason) {
  Rig rig;
  bt::Tree tree = rig.start(rig.task(R"({"tree": {"type": "Sequence", "children": [
    {"type": "Approach", "name": "a", "params": {"object": "pen"}}]}})"));
  simWorld(*rig.session).arm().emergencyStop();  // below the safety layer: the driver's own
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
  const drivers::Pose before = simWorld(*rig.session).arm().toolPose();
  rig.session->advance(std::chrono::seconds(1));
  const drivers::Pose after = simWorld(*rig.session).arm().toolPose();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(before.position[i], after.position[i], 1e-6);
  for (double v : simWorld(*rig.session).arm().jointState().velocity) EXPECT_NEAR(v, 0, 1e-9);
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

namespace rkg::executor::robot {
namespace {

/// A rig whose session publishes its state (as in rkgd), running the pen grasp.
struct PublishingRig : Rig {
  PublishingRig() {
    SessionOptions o;
    o.scenesDir = RKG_SCENES_DIR;
    o.publish = true;
    session = std::make_unique<RobotSession>(o);
    registry = bt::NodeRegistry::withBuiltins();
    registerRobotActions(registry, *session);
  }
};

double fastest(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

TEST(RobotSafety, EmergencyStopFailsTheTaskAndStopsTheArm) {
  PublishingRig rig;
  bt::Tree tree = rig.start(rig.task(kPenGrasp));
  EXPECT_EQ(tree.tick(), bt::Status::Running);
  // Into the velocity-mode servo: the arm is moving when the stop comes.
  for (int i = 0; i < 60; ++i) {
    if (rig.session->servoView().phase == "servo" &&
        fastest(rig.session->robotStatus().jointVelocities) > 1e-2)
      break;
    rig.session->advance(std::chrono::milliseconds(100));
  }
  ASSERT_GT(fastest(rig.session->robotStatus().jointVelocities), 1e-2);
  std::thread([&] { rig.session->requestEmergencyStop(); }).join();
  EXPECT_TRUE(rig.session->robotStatus().estop);
  try {
    rig.session->advance(std::chrono::seconds(1));
    ADD_FAILURE() << "advance went on after the emergency stop";
  } catch (const drivers::DriverError& e) {
    EXPECT_EQ(e.fault(), drivers::Fault::EmergencyStop);
    EXPECT_STREQ(e.what(), "emergency stop");
  }
  const RobotStatus s = rig.session->robotStatus();
  EXPECT_EQ(s.state, "estop");
  EXPECT_LT(fastest(s.jointVelocities), 1e-3);
  ASSERT_GE(s.estopAt, 0);
  ASSERT_GE(s.stoppedAt, s.estopAt);
  EXPECT_LE(s.stoppedAt - s.estopAt, 0.1);
  EXPECT_EQ(rig.session->records()[0].reason, "emergency stop");
  // Latched: no task starts until the release.
  EXPECT_THROW(rig.session->beginTask(rig.task(kPenGrasp)), std::runtime_error);
  rig.session->releaseEmergencyStop();
  EXPECT_FALSE(rig.session->robotStatus().estop);
  bt::Tree again = rig.start(rig.task(kPenGrasp));
  EXPECT_EQ(rig.run(again), bt::Status::Success);
}

TEST(RobotSafety, WatchdogStopsAStalledControlLoop) {
  PublishingRig rig;
  bt::Tree tree = rig.start(rig.task(R"({"tree": {"type": "Servo", "name": "s",
    "params": {"constraint": "p2p", "points": "gripper.grasp_point apple.centroid"}}})"));
  EXPECT_EQ(tree.tick(), bt::Status::Running);
  // Into the velocity-mode servo (past the blocking exploratory moves).
  for (int i = 0; i < 60; ++i) {
    if (rig.session->servoView().phase == "servo" &&
        fastest(rig.session->robotStatus().jointVelocities) > 1e-2)
      break;
    rig.session->advance(std::chrono::milliseconds(100));
  }
  ASSERT_GT(fastest(rig.session->robotStatus().jointVelocities), 1e-2);
  rig.session->stallControl(1.0);
  rig.session->advance(std::chrono::seconds(1));
  const RobotStatus s = rig.session->robotStatus();
  EXPECT_EQ(s.watchdogTrips, 1);
  ASSERT_GE(s.stalledAt, 0);
  // The last command was at most one control period (1/15 s) old when the loop stalled.
  EXPECT_LE(s.watchdogAt - s.stalledAt, 0.25 + 1e-3);
  EXPECT_GE(s.watchdogAt - s.stalledAt, 0.25 - 1.0 / 15 - 1e-3);
  ASSERT_GT(s.restAt, s.watchdogAt);
  EXPECT_LT(s.restAt - s.watchdogAt, 0.1);
  EXPECT_LT(fastest(s.jointVelocities), 1e-3);
  // The loop resumes and the servo goes on to converge.
  EXPECT_EQ(rig.run(tree), bt::Status::Success) << tree.root().lastError();
}

TEST(RobotSafety, ADriverFaultFailsTheNodeAndStopsTheArm) {
  PublishingRig rig;
  bt::Tree tree = rig.start(rig.task(kPenGrasp));
  EXPECT_EQ(tree.tick(), bt::Status::Running);
  rig.session->advance(std::chrono::milliseconds(2500));
  rig.session->injectFault(drivers::Fault::Communication, "simulated disconnect");
  EXPECT_EQ(rig.run(tree, 10), bt::Status::Failure);
  EXPECT_NE(tree.find("c_par")->lastError().find("simulated disconnect"), std::string::npos)
      << tree.find("c_par")->lastError();
  const RobotStatus s = rig.session->robotStatus();
  EXPECT_EQ(s.fault, "communication");
  EXPECT_EQ(s.state, "fault");
  EXPECT_LT(fastest(s.jointVelocities), 1e-3);
}

TEST(RobotPerception, AnotherBlueOfThePenIsStillThePen) {
  // Perception knows the pen as "blue" (what the task says), not the scene's colour of it.
  Rig rig;
  bt::Tree tree = rig.start(rig.task(kPenGrasp));
  drivers::sim::SceneObject& pen = *simWorld(*rig.session).scene().find("pen");
  const std::uint8_t nominal[3] = {pen.mainColor[0], pen.mainColor[1], pen.mainColor[2]};
  const std::uint8_t other[3] = {217, 113, 43};  // BGR of hue 216 deg (OpenCV 108), was 111
  for (drivers::sim::Face& f : pen.mesh.faces)
    if (std::equal(f.color, f.color + 3, nominal)) std::copy(other, other + 3, f.color);
  EXPECT_EQ(rig.run(tree), bt::Status::Success);
  for (const ActionRecord& r : rig.session->records())
    EXPECT_EQ(r.status, control::StepStatus::Success) << r.node << ": " << r.reason;
  EXPECT_EQ(rig.session->heldObject(), "pen");
}

}  // namespace rkg::executor::robot
