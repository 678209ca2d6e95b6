// SPDX-License-Identifier: MIT
// The MuJoCo workcell read from 4 threads (one rendering) while the control thread moves the
// arm; built with -fsanitize=thread once to check for races (tests/unit/drivers/hammer.h).
#include <gtest/gtest.h>

#include "../hammer.h"
#include "drivers/mujoco/mujoco_workcell.h"

namespace rkg::drivers::mujoco {
namespace {

TEST(MujocoConcurrency, StateReadsFromFourThreadsDuringAMove) {
  MujocoWorkcell cell(std::string(RKG_SCENES_DIR) + "/drink_can.json", 2,
                      safety::SafetyLimits::gen3());
  const test::HammerResult r = test::hammer(
      cell, "can", [&](const std::function<bool()>& enough) { test::moveArm(cell, enough); });
  std::printf("%ld state reads, %ld frames, %ld positions seen\n", r.reads, r.frames,
              r.distinctPositions);
  EXPECT_TRUE(r.sane);
  EXPECT_GT(r.reads, 20);
  EXPECT_GE(r.frames, 3);
  EXPECT_GT(r.distinctPositions, 3);
  EXPECT_EQ(cell.robot().fault(), Fault::None);
  // Commands from another thread are served too: an emergency stop requested there stops the
  // arm that this thread drives.
  std::thread([&] { cell.robot().requestEmergencyStop(); }).join();
  cell.clock().sleepFor(0.1);
  EXPECT_LT(cell.world().arm().jointVelocities().cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(cell.robot().fault(), Fault::EmergencyStop);
}

}  // namespace
}  // namespace rkg::drivers::mujoco
