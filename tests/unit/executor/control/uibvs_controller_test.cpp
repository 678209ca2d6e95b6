// SPDX-License-Identifier: MIT
// The UIBVS controller in the simulator: it converges in velocity and waypoint mode, stacks
// concurrent constraints, and turns lost features, time-outs, faults and halts into Failure.
#include "executor/control/uibvs_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/sim_world.h"

namespace rkg::executor::control {

namespace {
using drivers::sim::SimWorld;

struct Rig {
  std::unique_ptr<SimWorld> world;
  perception::Perception perception;

  explicit Rig(const std::string& scene, std::vector<std::string> objects)
      : world(SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/" + scene)),
        perception(models(*world, objects)) {}

  static std::vector<perception::ObjectModel> models(SimWorld& w,
                                                     const std::vector<std::string>& names) {
    std::vector<perception::ObjectModel> out;
    for (const auto& n : names) {
      const auto& o = w.scene().at(n);
      out.push_back(
          {n, perception::ColorModel::fromRgb(o.mainColor[2], o.mainColor[1], o.mainColor[0])});
    }
    return out;
  }

  UibvsController controller(ControllerOptions o) {
    return UibvsController(world->arm(), world->camera(), world->clock(), perception, o);
  }

  Point2 project(const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = world->camera().worldFromCamera().inverse() * p;
    const auto k = world->camera().intrinsics();
    return {k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy};
  }
};

ConstraintSpec appleToPixel(Point2 target) {
  return ConstraintSpec::make(ConstraintType::PointToPoint, Operand::fixedPoint(target),
                              Operand::point("apple", "centroid"));
}

ControllerOptions planar(ControlMode mode) {
  ControllerOptions o;
  o.mode = mode;
  o.axes = {MotorAxis::Vx, MotorAxis::Vy};
  return o;
}
}  // namespace

TEST(UibvsController, VelocityModeServoesAPointOntoAPixel) {
  Rig rig("marker_pen.json", {"apple"});
  UibvsController c = rig.controller(planar(ControlMode::Velocity));
  c.start({appleToPixel({300, 300})});
  ASSERT_EQ(c.run(), StepStatus::Success) << c.report().reason;
  const ControlReport& r = c.report();
  EXPECT_EQ(r.explorationMoves, 2);
  EXPECT_GT(r.broydenUpdates, 0);
  ASSERT_EQ(r.error.size(), 2u);
  EXPECT_LT(std::abs(r.error[0]), 3.0);
  EXPECT_LT(std::abs(r.error[1]), 3.0);
  // The apple really is there: its centre's projection (the blob is a little above it).
  const Point2 truth = rig.project(rig.world->scene().at("apple").pose.translation());
  EXPECT_LT(std::hypot(truth.u - 300, truth.v - 300), 6.0);
  EXPECT_EQ(rig.world->arm().fault(), drivers::Fault::None);
}

TEST(UibvsController, WaypointModeServoesAPointOntoAPixel) {
  Rig rig("marker_pen.json", {"apple"});
  UibvsController c = rig.controller(planar(ControlMode::Waypoint));
  c.start({appleToPixel({250, 200})});
  ASSERT_EQ(c.run(), StepStatus::Success) << c.report().reason;
  const Point2 truth = rig.project(rig.world->scene().at("apple").pose.translation());
  EXPECT_LT(std::hypot(truth.u - 250, truth.v - 200), 6.0);
  EXPECT_GT(c.report().steps, 1);
}

TEST(UibvsController, StackedParallelAndPointConstraintsAlignThePen) {
  Rig rig("marker_pen.json", {"pen"});
  ControllerOptions o;  // vx, vy, wz
  UibvsController c = rig.controller(o);
  c.start(
      {ConstraintSpec::make(ConstraintType::Parallel, Operand::line("gripper", "slot"),
                            Operand::line("pen", "axis")),
       ConstraintSpec::make(ConstraintType::PointToPoint, Operand::point("gripper", "grasp_point"),
                            Operand::point("pen", "centroid"))});
  ASSERT_EQ(c.run(), StepStatus::Success) << c.report().reason;
  ASSERT_EQ(c.report().error.size(), 3u);
  EXPECT_EQ(c.report().explorationMoves, 3);
  EXPECT_EQ(c.jacobian().size(), 9u);
  // The pen's true image axis is now vertical (along the gripper's slot).
  const auto& pose = rig.world->scene().at("pen").pose;
  const Point2 a = rig.project(pose * Eigen::Vector3d(-0.05, 0, 0));
  const Point2 b = rig.project(pose * Eigen::Vector3d(0.05, 0, 0));
  const double angle = std::atan2(std::abs(b.u - a.u), std::abs(b.v - a.v));
  EXPECT_LT(angle, 3.0 * M_PI / 180);
}

TEST(UibvsController, ARowThatDuplicatesAnotherIsPruned) {
  // The parallel can task: the can's centroid onto the finger line (p2l) says what the p2p's v
  // row says (the finger line runs along u), so the stacked Jacobian has two parallel rows.
  Rig rig("drink_can.json", {"can"});
  UibvsController c = rig.controller(planar(ControlMode::Velocity));
  c.start(
      {ConstraintSpec::make(ConstraintType::PointToLine, Operand::point("can", "centroid"),
                            Operand::line("gripper", "finger_line")),
       ConstraintSpec::make(ConstraintType::PointToPoint, Operand::point("gripper", "grasp_point"),
                            Operand::point("can", "centroid"))});
  ASSERT_EQ(c.run(), StepStatus::Success) << c.report().reason;
  const ControlReport& r = c.report();
  ASSERT_EQ(r.error.size(), 3u);
  EXPECT_EQ(r.prunedRows, std::vector<int>{2});  // p2p's v row: the p2l row keeps priority
  EXPECT_EQ(r.rank, 2);
  ASSERT_EQ(r.singularValues.size(), 2u);
  for (double e : r.error) EXPECT_LT(std::abs(e), 3.0);  // the pruned row converged too
  const ServoSnapshot snap = c.snapshot();
  EXPECT_EQ(snap.prunedRows, r.prunedRows);
  ASSERT_EQ(snap.operands.size(), 2u);
  EXPECT_EQ(snap.operands[0].second.size(), 2u);  // the finger line's two pixels
  EXPECT_EQ(snap.phase, "done");
}

TEST(UibvsController, IndependentRowsAreAllKept) {
  Rig rig("marker_pen.json", {"pen"});
  UibvsController c = rig.controller(ControllerOptions{});
  c.start(
      {ConstraintSpec::make(ConstraintType::Parallel, Operand::line("gripper", "slot"),
                            Operand::line("pen", "axis")),
       ConstraintSpec::make(ConstraintType::PointToPoint, Operand::point("gripper", "grasp_point"),
                            Operand::point("pen", "centroid"))});
  ASSERT_EQ(c.run(), StepStatus::Success) << c.report().reason;
  EXPECT_TRUE(c.report().prunedRows.empty());
  EXPECT_EQ(c.report().rank, 3);
}

TEST(UibvsController, LostFeatureEndsInFailure) {
  Rig rig("marker_pen.json", {"apple"});
  ControllerOptions o = planar(ControlMode::Velocity);
  o.lostFrames = 3;
  UibvsController c = rig.controller(o);
  c.start({appleToPixel({300, 300})});
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(c.step(), StepStatus::Running);
    rig.world->clock().sleepFor(1.0 / o.rate);
  }
  rig.world->scene().at("apple").pose.translation().x() += 5.0;  // the apple vanishes
  EXPECT_EQ(c.run(), StepStatus::Failure);
  EXPECT_NE(c.report().reason.find("lost feature apple.centroid"), std::string::npos)
      << c.report().reason;
}

TEST(UibvsController, TimeOutEndsInFailure) {
  Rig rig("marker_pen.json", {"apple"});
  ControllerOptions o = planar(ControlMode::Velocity);
  o.timeout = 0.5;
  UibvsController c = rig.controller(o);
  c.start({appleToPixel({50, 50})});
  EXPECT_EQ(c.run(), StepStatus::Failure);
  EXPECT_EQ(c.report().reason, "timed out");
  EXPECT_LT(rig.world->clock().now(), 1.0);
}

TEST(UibvsController, DriverFaultEndsInFailure) {
  Rig rig("marker_pen.json", {"apple"});
  rig.world->arm().emergencyStop();
  UibvsController c = rig.controller(planar(ControlMode::Velocity));
  c.start({appleToPixel({300, 300})});
  EXPECT_EQ(c.run(), StepStatus::Failure);
  EXPECT_NE(c.report().reason.find("driver"), std::string::npos) << c.report().reason;
}

TEST(UibvsController, StepWaitsForTheControlPeriod) {
  Rig rig("marker_pen.json", {"apple"});
  UibvsController c = rig.controller(planar(ControlMode::Velocity));
  c.start({appleToPixel({300, 300})});
  for (int i = 0; i < 200 && c.report().steps == 0; ++i) {
    c.step();
    rig.world->clock().sleepFor(0.01);
  }
  ASSERT_GT(c.report().steps, 0);
  const int steps = c.report().steps;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c.step(), StepStatus::Running);  // no time passed
  EXPECT_EQ(c.report().steps, steps);
  rig.world->clock().sleepFor(1.0 / c.options().rate);
  c.step();
  EXPECT_EQ(c.report().steps, steps + 1);
}

TEST(UibvsController, HaltStopsTheArm) {
  Rig rig("marker_pen.json", {"apple"});
  UibvsController c = rig.controller(planar(ControlMode::Velocity));
  c.start({appleToPixel({100, 400})});
  for (int i = 0; i < 20; ++i) {
    c.step();
    rig.world->clock().sleepFor(1.0 / 15);
  }
  c.halt();
  EXPECT_EQ(c.report().status, StepStatus::Failure);
  EXPECT_EQ(c.report().reason, "halted");
  rig.world->clock().sleepFor(0.5);  // decelerate
  const Eigen::Vector3d p = rig.world->arm().toolIsometry().translation();
  rig.world->clock().sleepFor(0.5);
  EXPECT_LT((rig.world->arm().toolIsometry().translation() - p).norm(), 1e-6);
  EXPECT_EQ(c.step(), StepStatus::Failure);
}

}  // namespace rkg::executor::control
