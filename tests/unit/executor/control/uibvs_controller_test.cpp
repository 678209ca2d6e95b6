// SPDX-License-Identifier: MIT
// The UIBVS controller in the simulator: it converges in velocity and waypoint mode, stacks
// concurrent constraints, and turns lost features, time-outs, faults and halts into Failure.
#include "executor/control/uibvs_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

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

TEST(UibvsController, SixAxisJacobianIsExploredAndServoes) {
  // Every tool axis: one exploratory motion each initialises the 3x6 Jacobian, Broyden refines
  // it, and damped least squares takes the smallest twist that zeroes the three rows.
  Rig rig("marker_pen.json", {"pen"});
  ControllerOptions o;
  o.axes = {MotorAxis::Vx, MotorAxis::Vy, MotorAxis::Vz,
            MotorAxis::Wx, MotorAxis::Wy, MotorAxis::Wz};
  UibvsController c = rig.controller(o);
  c.start(
      {ConstraintSpec::make(ConstraintType::Parallel, Operand::line("gripper", "slot"),
                            Operand::line("pen", "axis")),
       ConstraintSpec::make(ConstraintType::PointToPoint, Operand::point("gripper", "grasp_point"),
                            Operand::point("pen", "centroid"))});
  ASSERT_EQ(c.run(), StepStatus::Success) << c.report().reason;
  const ControlReport& r = c.report();
  EXPECT_EQ(r.explorationMoves, 6);
  EXPECT_GT(r.broydenUpdates, 0);
  EXPECT_EQ(c.jacobian().size(), 18u);
  EXPECT_EQ(r.rank, 3);  // three independent rows, six axes
  for (double e : r.error) EXPECT_LT(std::abs(e), 3.0);
  // The explored columns are real: vz (depth) moves the pen's centroid in the image far less
  // than vx, and the rotations about the optical axis turn the pen line (par row).
  const std::vector<double> j = c.jacobian();  // rows: par, p2p u, p2p v; px per m or rad
  EXPECT_GT(std::abs(j[0 * 6 + 5]), 10.0);     // d par / d wz
}

namespace {
/// The arm, with every twist it is sent recorded (clock time, linear and angular speed); a
/// stop records a zero twist.
class RecordingArm final : public drivers::RobotDriver {
 public:
  RecordingArm(drivers::RobotDriver& arm, drivers::Clock& clock) : arm_(arm), clock_(clock) {}
  struct Command {
    double t, linear, angular;
  };
  std::vector<Command> commands;

  int dof() const override { return arm_.dof(); }
  drivers::JointState jointState() override { return arm_.jointState(); }
  drivers::Pose toolPose() override { return arm_.toolPose(); }
  void sendJointVelocities(std::span<const double> v) override { arm_.sendJointVelocities(v); }
  void sendTwist(const drivers::Twist& t, drivers::ReferenceFrame f) override {
    commands.push_back({clock_.now(), std::hypot(t.linear[0], t.linear[1], t.linear[2]),
                        std::hypot(t.angular[0], t.angular[1], t.angular[2])});
    arm_.sendTwist(t, f);
  }
  void moveToPose(const drivers::Pose& p, const drivers::MoveOptions& o) override {
    arm_.moveToPose(p, o);
  }
  void moveRelative(const drivers::Pose& d, drivers::ReferenceFrame f,
                    const drivers::MoveOptions& o) override {
    arm_.moveRelative(d, f, o);
  }
  void moveToJoints(std::span<const double> q, const drivers::MoveOptions& o) override {
    arm_.moveToJoints(q, o);
  }
  void setGripper(double p) override { arm_.setGripper(p); }
  double gripperPosition() override { return arm_.gripperPosition(); }
  void stop() override {
    commands.push_back({clock_.now(), 0, 0});
    arm_.stop();
  }
  void emergencyStop() override { arm_.emergencyStop(); }
  drivers::Fault fault() const override { return arm_.fault(); }
  void clearFaults() override { arm_.clearFaults(); }

 private:
  drivers::RobotDriver& arm_;
  drivers::Clock& clock_;
};
}  // namespace

TEST(UibvsController, VelocityCommandsKeepTheAccelerationCaps) {
  // From rest, each commanded twist differs from the one before by at most the caps times the
  // time between them (a stop, the controller's verdict, is the driver's own deceleration).
  Rig rig("marker_pen.json", {"pen"});
  RecordingArm arm(rig.world->arm(), rig.world->clock());
  ControllerOptions o;             // vx, vy, wz
  o.maxLinearAcceleration = 0.06;  // m/s^2: 4 mm/s per 15 Hz period
  o.maxAngularAcceleration = 0.6;  // rad/s^2
  UibvsController c(arm, rig.world->camera(), rig.world->clock(), rig.perception, o);
  c.start(
      {ConstraintSpec::make(ConstraintType::Parallel, Operand::line("gripper", "slot"),
                            Operand::line("pen", "axis")),
       ConstraintSpec::make(ConstraintType::PointToPoint, Operand::point("gripper", "grasp_point"),
                            Operand::point("pen", "centroid"))});
  ASSERT_EQ(c.run(), StepStatus::Success) << c.report().reason;
  ASSERT_GT(arm.commands.size(), 10u);
  double peakLinear = 0, peakAngular = 0, last = 0, lastW = 0, lastT = 0;
  bool first = true;
  for (const auto& k : arm.commands) {
    if (k.linear == 0 && k.angular == 0) {  // a stop: the next command starts from rest
      last = lastW = 0;
      first = true;
      continue;
    }
    const double dt = first ? 1.0 / o.rate : std::min(k.t - lastT, 2.0 / o.rate);
    EXPECT_LE(std::abs(k.linear - last), 0.06 * dt + 1e-9) << "at " << k.t;
    EXPECT_LE(std::abs(k.angular - lastW), 0.6 * dt + 1e-9) << "at " << k.t;
    peakLinear = std::max(peakLinear, k.linear);
    peakAngular = std::max(peakAngular, k.angular);
    last = k.linear;
    lastW = k.angular;
    lastT = k.t;
    first = false;
  }
  EXPECT_GT(peakLinear, 0.01);  // it did get going, over several periods
  EXPECT_GT(peakAngular, 0.02);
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
