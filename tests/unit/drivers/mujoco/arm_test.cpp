// SPDX-License-Identifier: MIT
// MujocoArm as a RobotDriver: velocity commands within the speed and acceleration limits,
// twists, blocking moves, stop and emergency stop, faults.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "drivers/mujoco/mujoco_world.h"
#include "drivers/pose_eigen.h"

namespace rkg::drivers::mujoco {
namespace {

using Vector7 = sim::Gen3Kinematics::Vector7;
constexpr double kDeg = std::numbers::pi / 180;

std::string sceneText(const std::string& file) {
  std::ifstream in(std::string(RKG_SCENES_DIR) + "/" + file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::unique_ptr<MujocoWorld> world() {
  WorldOptions o;
  o.cameraEnabled = false;
  return std::make_unique<MujocoWorld>(sceneText("drink_can.json"), o);
}

TEST(MujocoArm, JointSpeedsAreTrackedWithinTheLimits) {
  auto w = world();
  MujocoArm& arm = w->arm();
  const Vector7 q0 = arm.joints();
  // Joint 7 asked for 200 deg/s: scaled to its 70 deg/s limit; reached at 8 rad/s^2.
  const std::vector<double> v{0, 0, 0, 0, 0, 0, 200 * kDeg};
  arm.sendJointVelocities(v);
  w->clock().sleepFor(0.05);
  EXPECT_LT(arm.jointVelocities()[6], 0.05 * 8 + 0.05);
  w->clock().sleepFor(0.5);
  EXPECT_NEAR(arm.jointVelocities()[6], 70 * kDeg, 0.02);
  EXPECT_LT(arm.jointVelocities().head<6>().cwiseAbs().maxCoeff(), 0.02);
  const double travelled = arm.joints()[6] - q0[6];
  EXPECT_GT(travelled, 0.5);
  arm.stop();
  w->clock().sleepFor(0.5);
  EXPECT_LT(arm.jointVelocities().cwiseAbs().maxCoeff(), 1e-3);
  const JointState s = arm.jointState();
  ASSERT_EQ(s.position.size(), 7u);
  EXPECT_NEAR(s.timestamp, w->clock().now(), 1e-9);
}

TEST(MujocoArm, ATwistMovesTheToolAlongIt) {
  auto w = world();
  MujocoArm& arm = w->arm();
  const Eigen::Vector3d p0 = arm.toolIsometry().translation();
  arm.sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0}}, ReferenceFrame::Base);
  w->clock().sleepFor(1.0);
  arm.stop();
  w->clock().sleepFor(0.5);
  const Eigen::Vector3d d = arm.toolIsometry().translation() - p0;
  EXPECT_NEAR(d.x(), 0.05 * 0.95, 0.01);  // 1 s at 5 cm/s, less the ramps
  EXPECT_LT(std::abs(d.y()) + std::abs(d.z()), 0.004);
  // In the tool frame: its z axis points down, so +z lowers the tool.
  const double z0 = arm.toolIsometry().translation().z();
  arm.sendTwist(Twist{{0, 0, 0.04}, {0, 0, 0}}, ReferenceFrame::Tool);
  w->clock().sleepFor(0.5);
  arm.stop();
  w->clock().sleepFor(0.3);
  EXPECT_LT(arm.toolIsometry().translation().z(), z0 - 0.01);
}

TEST(MujocoArm, BlockingMovesReachTheirTargets) {
  auto w = world();
  MujocoArm& arm = w->arm();
  const Eigen::Isometry3d start = arm.toolIsometry();
  Eigen::Isometry3d target = start;
  target.translation() += Eigen::Vector3d(0.05, -0.04, -0.06);
  target.linear() = target.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  arm.moveToPose(toPose(target));
  EXPECT_LT((arm.toolIsometry().translation() - target.translation()).norm(), 1e-3);
  arm.moveRelative(toPose(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.03))),
                   ReferenceFrame::Base);
  EXPECT_NEAR(arm.toolIsometry().translation().z(), target.translation().z() + 0.03, 1e-3);
  Vector7 q = arm.joints();
  q[0] += 0.2;
  arm.moveToJoints(std::vector<double>(q.data(), q.data() + 7));
  EXPECT_LT((arm.joints() - q).cwiseAbs().maxCoeff(), 3e-3);
  q[1] = 2.5;  // past joint 2's 128.9 degrees
  EXPECT_THROW(arm.moveToJoints(std::vector<double>(q.data(), q.data() + 7)), DriverError);
  EXPECT_THROW(arm.sendJointVelocities(std::vector<double>{1, 2}), DriverError);
}

TEST(MujocoArm, EmergencyStopHaltsWithin100msAndLatches) {
  auto w = world();
  MujocoArm& arm = w->arm();
  arm.sendJointVelocities(std::vector<double>{0.8, 0, 0, 0, 0, 0, 1.0});
  w->clock().sleepFor(0.5);
  ASSERT_GT(arm.jointVelocities().cwiseAbs().maxCoeff(), 0.7);
  arm.emergencyStop();
  w->clock().sleepFor(0.1);
  EXPECT_LT(arm.jointVelocities().cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(arm.fault(), Fault::EmergencyStop);
  EXPECT_THROW(arm.sendTwist({}, ReferenceFrame::Base), DriverError);
  EXPECT_THROW(arm.setGripper(1), DriverError);
  arm.clearFaults();
  EXPECT_EQ(arm.fault(), Fault::None);
  arm.sendJointVelocities(std::vector<double>{0, 0, 0, 0, 0, 0, 0.2});
  w->clock().sleepFor(0.3);
  EXPECT_GT(arm.jointVelocities()[6], 0.15);
}

TEST(MujocoArm, PressingTheGripperIntoTheTableLatchesACollision) {
  auto w = world();
  MujocoArm& arm = w->arm();
  const Eigen::Vector3d p = arm.toolIsometry().translation();
  // Straight down onto the table, in open space beside the objects.
  Eigen::Isometry3d target = arm.toolIsometry();
  target.translation() = Eigen::Vector3d(p.x(), p.y(), -0.02);
  try {
    arm.moveToPose(toPose(target));
    FAIL() << "the move through the table succeeded";
  } catch (const DriverError& e) {
    EXPECT_EQ(e.fault(), Fault::Collision) << e.what();
  }
  EXPECT_EQ(arm.fault(), Fault::Collision);
  EXPECT_FALSE(arm.faultReason().empty());
  w->clock().sleepFor(0.1);
  EXPECT_LT(arm.jointVelocities().cwiseAbs().maxCoeff(), 0.05);
}

TEST(MujocoArm, TheGripperStopsOnWhatItHoldsAndOpensFully) {
  auto w = world();
  MujocoArm& arm = w->arm();
  EXPECT_NEAR(arm.gripperPosition(), 0.0, 0.01);
  arm.setGripper(1.0);
  EXPECT_NEAR(arm.gripperPosition(), 1.0, 0.02);
  arm.setGripper(0.5);
  EXPECT_NEAR(arm.gripperOpening(), 0.0425, 0.002);
  arm.setGripper(0.0);
  EXPECT_NEAR(arm.gripperOpening(), 0.085, 0.002);
}

}  // namespace
}  // namespace rkg::drivers::mujoco
