// SPDX-License-Identifier: MIT
// The kinematic workcell read from 4 threads while the control thread moves the arm.
#include <gtest/gtest.h>

#include "drivers/factory.h"
#include "hammer.h"

namespace rkg::drivers {
namespace {

/// Velocity commands at 15 Hz, then blocking moves and the gripper.
void moveArm(Workcell& cell, const std::function<bool()>& enough) {
  // Joint speeds at 15 Hz until the readers have done enough (200 s at most).
  for (int i = 0; i < 3000 && (i < 15 || !enough()); ++i) {
    cell.robot().sendJointVelocities(
        std::vector<double>{0, 0, 0, 0, 0, 0, (i / 75) % 2 ? -0.4 : 0.4});
    cell.clock().sleepFor(1.0 / 15);
  }
  cell.robot().stop();
  cell.robot().moveRelative(Pose{{0, 0, 0.04}, {1, 0, 0, 0}}, ReferenceFrame::Base);
  cell.robot().setGripper(0.5);
  cell.robot().setGripper(0.0);
}

TEST(DriverConcurrency, KinematicStateReadsFromFourThreadsDuringAMove) {
  WorkcellOptions o;
  o.driver = "kinematic";
  o.scene = std::string(RKG_SCENES_DIR) + "/marker_pen.json";
  o.seed = 2;
  const std::unique_ptr<Workcell> cell = openWorkcell(o);
  const test::HammerResult r = test::hammer(
      *cell, "pen", [&](const std::function<bool()>& enough) { moveArm(*cell, enough); });
  EXPECT_TRUE(r.sane);
  EXPECT_GT(r.reads, 20);
  EXPECT_GE(r.frames, 3);
  // The readers saw the arm move, not one frozen state.
  EXPECT_GT(r.distinctPositions, 3);
  EXPECT_EQ(cell->robot().fault(), Fault::None);
}

}  // namespace
}  // namespace rkg::drivers
