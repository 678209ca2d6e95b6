// SPDX-License-Identifier: MIT
// The simulated arm: commands move the tool as asked on the virtual clock, limits and faults
// hold, and the gripper grasps, carries and releases scene objects.
#include "drivers/sim/sim_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drivers/pose_eigen.h"

namespace rkg::drivers::sim {

namespace {
std::unique_ptr<SimWorld> world(const std::string& file) {
  return SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/" + file);
}

Pose offset(double x, double y, double z) { return Pose{{x, y, z}, {1, 0, 0, 0}}; }
}  // namespace

TEST(SimArm, StartsAtTheScenesToolPose) {
  auto w = world("marker_pen.json");
  const Eigen::Isometry3d t = w->arm().toolIsometry();
  EXPECT_LT((t.translation() - Eigen::Vector3d(0.42, 0, 0.30)).norm(), 1e-3);
  EXPECT_NEAR(t.linear().col(2).z(), -1.0, 1e-6);  // pointing down
}

TEST(SimArm, TwistInToolFrameMovesTheTool) {
  auto w = world("marker_pen.json");
  SimArm& arm = w->arm();
  const Eigen::Isometry3d t0 = arm.toolIsometry();
  arm.sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0}}, ReferenceFrame::Tool);
  w->clock().sleepFor(1.0);
  arm.stop();
  w->clock().sleepFor(0.2);
  const Eigen::Vector3d moved = t0.inverse() * arm.toolIsometry().translation();
  EXPECT_NEAR(moved.x(), 0.05, 0.004);  // minus the acceleration ramps
  EXPECT_NEAR(moved.y(), 0.0, 1e-3);
  EXPECT_NEAR(moved.z(), 0.0, 1e-3);
  EXPECT_NEAR(w->clock().now(), 1.2, 1e-9);
}

TEST(SimArm, JointSpeedsAreLimited) {
  auto w = world("marker_pen.json");
  SimArm& arm = w->arm();
  const std::vector<double> fast{5, 0, 0, 0, 0, 0, 0};
  const double q0 = arm.joints()[0];
  arm.sendJointVelocities(fast);
  w->clock().sleepFor(1.0);
  const double speed = arm.jointState().velocity[0];
  EXPECT_NEAR(speed, 80.0 * M_PI / 180.0, 1e-9);
  EXPECT_LT(arm.joints()[0] - q0, 80.0 * M_PI / 180.0);
}

TEST(SimArm, JointPositionLimitsHold) {
  auto w = world("marker_pen.json");
  SimArm& arm = w->arm();
  std::vector<double> v(7, 0.0);
  v[5] = 1.2;  // joint 6 towards +120.3 deg
  arm.sendJointVelocities(v);
  w->clock().sleepFor(4.0);
  EXPECT_LE(arm.joints()[5], Gen3Kinematics::limits()[5].upper + 1e-12);
  EXPECT_THROW(arm.moveToJoints(std::vector<double>{0, 2.5, 0, 0, 0, 0, 0}), DriverError);
}

TEST(SimArm, BlockingMovesReachTheirTargets) {
  auto w = world("marker_pen.json");
  SimArm& arm = w->arm();
  const double t0 = w->clock().now();
  arm.moveRelative(offset(0.02, -0.03, 0.05), ReferenceFrame::Tool);
  EXPECT_GT(w->clock().now(), t0);
  Pose target = arm.toolPose();
  target.position[2] += 0.05;
  arm.moveToPose(target);
  EXPECT_NEAR(arm.toolPose().position[2], target.position[2], 5e-4);
  const auto home = Gen3Kinematics::homeJoints();
  arm.moveToJoints(std::vector<double>(home.data(), home.data() + 7));
  EXPECT_LT((arm.joints() - home).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(SimArm, UnreachablePoseFailsWithADriverError) {
  auto w = world("marker_pen.json");
  try {
    w->arm().moveToPose(offset(2.0, 0, 0.3));
    FAIL() << "expected a DriverError";
  } catch (const DriverError& e) {
    EXPECT_TRUE(e.fault() == Fault::Unreachable || e.fault() == Fault::Timeout) << e.what();
  }
}

TEST(SimArm, TableCollisionLatchesAFault) {
  auto w = world("marker_pen.json");
  SimArm& arm = w->arm();
  arm.sendTwist(Twist{{0, 0, 0.2}, {0, 0, 0}}, ReferenceFrame::Tool);  // tool z points down
  w->clock().sleepFor(3.0);
  EXPECT_EQ(arm.fault(), Fault::Collision);
  EXPECT_THROW(arm.sendTwist(Twist{}, ReferenceFrame::Tool), DriverError);
  arm.clearFaults();
  EXPECT_EQ(arm.fault(), Fault::None);
}

TEST(SimArm, EmergencyStopHaltsAndLatches) {
  auto w = world("marker_pen.json");
  SimArm& arm = w->arm();
  arm.sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0}}, ReferenceFrame::Tool);
  w->clock().sleepFor(0.3);
  arm.emergencyStop();
  const Eigen::Vector3d p = arm.toolIsometry().translation();
  w->clock().sleepFor(0.5);
  EXPECT_LT((arm.toolIsometry().translation() - p).norm(), 1e-12);
  EXPECT_EQ(arm.fault(), Fault::EmergencyStop);
  EXPECT_THROW(arm.setGripper(1.0), DriverError);
}

TEST(SimArm, GripperClosesOnEnclosedObjectAndCarriesIt) {
  auto w = world("marker_pen.json");
  SimArm& arm = w->arm();
  SceneObject& pen = w->scene().at("pen");
  // Put the tool over the pen with the fingers across its axis (tool x across the pen).
  const Eigen::Isometry3d penPose = pen.pose;
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis = penPose.linear().col(0);  // the pen's long axis
  const Eigen::Vector3d down(0, 0, -1);
  grasp.linear().col(1) = axis;
  grasp.linear().col(2) = down;
  grasp.linear().col(0) = axis.cross(down);
  grasp.translation() = penPose.translation() + Eigen::Vector3d(0, 0, 0.10);
  arm.moveToPose(toPose(grasp));
  grasp.translation() = penPose.translation() + Eigen::Vector3d(0, 0, 0.004);
  arm.moveToPose(toPose(grasp), MoveOptions{0.05, 0, 0, 0});
  arm.setGripper(1.0);
  EXPECT_EQ(arm.heldObject(), "pen");
  EXPECT_NEAR(arm.gripperOpening(), 0.017, 0.002);  // the pen's cap is the widest part
  arm.moveRelative(offset(0, 0, -0.1), ReferenceFrame::Tool);
  EXPECT_GT(pen.bounds().first.z(), 0.08);
  arm.setGripper(0.0);
  EXPECT_EQ(arm.heldObject(), "");
  EXPECT_NEAR(pen.bounds().first.z(), 0.0, 1e-6);  // dropped back onto the table
}

TEST(SimArm, ClosingOnNothingGraspsNothing) {
  auto w = world("marker_pen.json");
  w->arm().setGripper(1.0);
  EXPECT_EQ(w->arm().heldObject(), "");
  EXPECT_NEAR(w->arm().gripperPosition(), 1.0, 1e-12);
}

TEST(SimArm, PullingTheDrawerHandleOpensIt) {
  auto w = world("drawer_ball.json");
  SimArm& arm = w->arm();
  SceneObject& drawer = w->scene().at("drawer");
  const Eigen::Vector3d handle = drawer.pose * Eigen::Vector3d(-0.175, 0, 0.06);
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  // Fingers close along world x onto the handle bar (thin in x).
  grasp.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  grasp.translation() = handle + Eigen::Vector3d(0, 0, 0.10);
  arm.moveToPose(toPose(grasp));
  grasp.translation() = handle;
  arm.moveToPose(toPose(grasp), MoveOptions{0.05, 0, 0, 0});
  arm.setGripper(1.0);
  ASSERT_EQ(arm.heldObject(), "drawer");
  arm.moveRelative(offset(-0.12, 0, 0), ReferenceFrame::Base);
  EXPECT_NEAR(drawer.joint->position, 0.12, 2e-3);
  EXPECT_TRUE(w->scene().isInside("tennis_ball", "drawer"));
}

}  // namespace rkg::drivers::sim
