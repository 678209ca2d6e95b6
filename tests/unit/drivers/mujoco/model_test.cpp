// SPDX-License-Identifier: MIT
// The generated model: its kinematics are the DH table's; grasping works by contact only.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "drivers/mujoco/model.h"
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

WorldOptions noCamera() {
  WorldOptions o;
  o.cameraEnabled = false;
  return o;
}

Pose downAt(double x, double y, double z) {
  return toPose(fromRpy({x, y, z}, 180 * kDeg, 0, -90 * kDeg));
}

TEST(MujocoModel, ForwardKinematicsMatchTheDhTable) {
  mjModel* m = nullptr;
  {
    const std::string xml = buildArmMjcf();
    char error[1000] = "";
    mjVFS* vfs = new mjVFS;
    mj_defaultVFS(vfs);
    ASSERT_EQ(mj_makeEmptyFileVFS(vfs, "arm.xml", static_cast<int>(xml.size())), 0);
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs, "arm.xml")], xml.data(), xml.size());
    m = mj_loadXML("arm.xml", vfs, error, sizeof error);
    mj_deleteVFS(vfs);
    delete vfs;
    ASSERT_NE(m, nullptr) << error;
  }
  mjData* d = mj_makeData(m);
  const int tcp = mj_name2id(m, mjOBJ_SITE, ModelNames::kTcpSite);
  ASSERT_GE(tcp, 0);
  const sim::Gen3Kinematics kin;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double worstPosition = 0, worstRotation = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Vector7 q;
    for (int j = 0; j < 7; ++j) {
      const sim::JointLimit& l = sim::Gen3Kinematics::limits()[j];
      q[j] = l.continuous ? u(rng) * std::numbers::pi : u(rng) * l.upper;
      d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, ModelNames::arm(j).c_str())]] = q[j];
    }
    mj_kinematics(m, d);
    const Eigen::Isometry3d want = kin.forward(q);
    const Eigen::Vector3d p(d->site_xpos[3 * tcp], d->site_xpos[3 * tcp + 1],
                            d->site_xpos[3 * tcp + 2]);
    Eigen::Matrix3d r;
    for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = d->site_xmat[9 * tcp + i];
    worstPosition = std::max(worstPosition, (p - want.translation()).norm());
    worstRotation = std::max(worstRotation, (r - want.linear()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worstPosition, 1e-6);
  EXPECT_LT(worstRotation, 1e-6);
  // Kinova's home pose: the TCP 0.13 m past the bracelet at (0.457, 0.001, 0.434).
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(MujocoModel, EverySceneLoadsAndSettles) {
  for (const char* file :
       {"apple_basket.json", "composition_fruits.json", "drawer_ball.json", "drink_can.json",
        "lemon_bowl.json", "marker_pen.json", "pen_box.json", "teabag_mug.json"}) {
    SCOPED_TRACE(file);
    MujocoWorld world(sceneText(file), noCamera());
    // After settling every object stays near where the scene put it (nothing fell through,
    // nothing was thrown by an interpenetration at the start).
    const sim::Scene reference = sim::Scene::fromJson(sceneText(file));
    for (const sim::SceneObject& o : reference.objects) {
      const Eigen::Vector3d at = world.objectPose(o.name).translation();
      EXPECT_LT((at - o.pose.translation()).norm(), 0.01) << o.name;
    }
    world.clock().sleepFor(0.5);
    for (const sim::SceneObject& o : reference.objects)
      EXPECT_LT((world.objectPose(o.name).translation() - o.pose.translation()).norm(), 0.012)
          << o.name;
  }
}

TEST(MujocoModel, ClosedGripperLiftsTheCanAndOpeningDropsIt) {
  MujocoWorld world(sceneText("drink_can.json"), noCamera());
  MujocoArm& arm = world.arm();
  const Eigen::Vector3d can = world.objectPose("can").translation();
  arm.moveToPose(downAt(can.x(), can.y(), 0.22));
  arm.moveToPose(downAt(can.x(), can.y(), 0.065));
  EXPECT_TRUE(arm.heldObject().empty());
  arm.setGripper(1.0);
  EXPECT_EQ(arm.heldObject(), "can");
  // The fingers stop on the can (66 mm), not closed.
  EXPECT_NEAR(arm.gripperOpening(), 0.066, 0.004);
  arm.moveToPose(downAt(can.x(), can.y(), 0.22));
  const Eigen::Vector3d lifted = world.objectPose("can").translation();
  EXPECT_NEAR(lifted.z(), can.z() + 0.155, 0.015);
  EXPECT_EQ(arm.heldObject(), "can");
  arm.setGripper(0.0);
  world.clock().sleepFor(1.0);
  const Eigen::Vector3d dropped = world.objectPose("can").translation();
  EXPECT_LT(dropped.z(), 0.07);
  EXPECT_TRUE(arm.heldObject().empty());
  EXPECT_EQ(arm.fault(), Fault::None);
}

TEST(MujocoModel, OpenGripperLeavesTheCanOnTheTable) {
  MujocoWorld world(sceneText("drink_can.json"), noCamera());
  MujocoArm& arm = world.arm();
  const Eigen::Vector3d can = world.objectPose("can").translation();
  arm.moveToPose(downAt(can.x(), can.y(), 0.22));
  arm.moveToPose(downAt(can.x(), can.y(), 0.065));
  arm.moveToPose(downAt(can.x(), can.y(), 0.22));
  EXPECT_NEAR(world.objectPose("can").translation().z(), can.z(), 0.005);
  EXPECT_TRUE(arm.heldObject().empty());
}

TEST(MujocoModel, EachGraspableObjectCanBePickedFromAboveByFriction) {
  struct Case {
    const char* scene;
    const char* object;
    double width;  ///< across the fingers (m)
  };
  for (const Case& c :
       {Case{"marker_pen.json", "pen", 0.015}, Case{"lemon_bowl.json", "lemon", 0.05},
        Case{"composition_fruits.json", "candy", 0.025}, Case{"teabag_mug.json", "teabag", 0.045},
        Case{"apple_basket.json", "apple", 0.072}}) {
    SCOPED_TRACE(c.object);
    MujocoWorld world(sceneText(c.scene), noCamera());
    MujocoArm& arm = world.arm();
    const Eigen::Isometry3d pose = world.objectPose(c.object);
    const Eigen::Vector3d at = pose.translation();
    // Fingers across the object's y axis (its short one), pads at its middle but the tips
    // never below the table.
    const double yaw = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)) + std::numbers::pi / 2;
    const double z = std::max(at.z(), 0.011);
    const auto above = [&](double height) {
      return toPose(fromRpy({at.x(), at.y(), height}, 180 * kDeg, 0, yaw));
    };
    arm.moveToPose(above(0.2));
    arm.moveToPose(above(z));
    arm.setGripper(1.0);
    EXPECT_EQ(arm.heldObject(), c.object);
    EXPECT_NEAR(arm.gripperOpening(), c.width, 0.006);
    arm.moveToPose(above(0.2));
    EXPECT_NEAR(world.objectPose(c.object).translation().z() - at.z(), 0.2 - z, 0.02);
    EXPECT_EQ(arm.heldObject(), c.object);
  }
}

TEST(MujocoModel, TheDrawerSlidesWhenItsHandleIsPulledAndCarriesTheBall) {
  MujocoWorld world(sceneText("drawer_ball.json"), noCamera());
  MujocoArm& arm = world.arm();
  const auto at = [](double x, double z) {
    return toPose(fromRpy({x, 0.08, z}, 180 * kDeg, 0, 0));
  };
  // The handle stands 65 mm off the drawer's front: the open fingers (85 mm) go down on both
  // sides of it without touching the front or the cabinet, as a servoed approach does.
  EXPECT_EQ(arm.gripperPosition(), 0.0);
  arm.moveToPose(at(0.475, 0.2));
  arm.moveToPose(at(0.475, 0.064));
  arm.setGripper(1.0);
  EXPECT_EQ(arm.heldObject(), "drawer");
  MoveOptions slow;
  slow.maxLinearSpeed = 0.05;
  arm.moveToPose(at(0.355, 0.064), slow);
  sim::Scene& scene = world.scene();
  EXPECT_NEAR(scene.find("drawer")->joint->position, 0.12, 0.01);
  EXPECT_TRUE(scene.isInside("tennis_ball", "drawer"));
  EXPECT_NEAR(world.objectPose("tennis_ball").translation().x(), 0.60 - 0.12, 0.015);
  // Its travel ends at the joint's limit (0.16 m): pulling further holds the arm back.
  EXPECT_THROW(arm.moveToPose(at(0.255, 0.064), slow), DriverError);
  EXPECT_LE(world.scene().find("drawer")->joint->position, 0.165);
}

}  // namespace
}  // namespace rkg::drivers::mujoco
