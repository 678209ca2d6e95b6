// SPDX-License-Identifier: MIT
// MujocoWorkcell: the world behind the safety layer, with its truth and camera.
#include <gtest/gtest.h>

#include "drivers/mujoco/mujoco_workcell.h"

namespace rkg::drivers::mujoco {
namespace {

TEST(MujocoWorkcell, RunsHere) { EXPECT_EQ(unavailableReason(), ""); }

TEST(MujocoWorkcell, RunsTheArmBehindTheSafetyLayer) {
  MujocoWorkcell cell(std::string(RKG_SCENES_DIR) + "/lemon_bowl.json", 3,
                      safety::SafetyLimits::gen3());
  EXPECT_EQ(cell.driverName(), "mujoco");
  EXPECT_TRUE(cell.simulated());
  ASSERT_NE(cell.truth(), nullptr);
  EXPECT_EQ(cell.truth()->heldObject(), "");
  EXPECT_EQ(cell.truth()->containerOf("lemon"), "");
  EXPECT_FALSE(cell.truth()->isInside("lemon", "bowl"));
  const Frame f = cell.camera().grab();
  EXPECT_EQ(f.color.cols, 640);
  EXPECT_EQ(f.depth.rows, 480);
  const long steps = cell.steps();
  // Refreshed within the safety layer's watchdog period.
  for (int i = 0; i < 4; ++i) {
    cell.robot().sendJointVelocities(std::vector<double>{0, 0, 0, 0, 0, 0, 0.5});
    cell.clock().sleepFor(0.1);
  }
  EXPECT_GT(cell.steps(), steps + 150);
  EXPECT_GT(cell.world().arm().jointVelocities()[6], 0.3);
  cell.robot().emergencyStop();
  cell.clock().sleepFor(0.1);
  EXPECT_LT(cell.world().arm().jointVelocities().cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_THROW(cell.robot().sendTwist({}, ReferenceFrame::Base), DriverError);
}

}  // namespace
}  // namespace rkg::drivers::mujoco
