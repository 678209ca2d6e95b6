// SPDX-License-Identifier: MIT
// The kinematic workcell read from 4 threads while the control thread moves the arm.
#include <gtest/gtest.h>

#include "drivers/factory.h"
#include "hammer.h"

namespace rkg::drivers {
namespace {

TEST(DriverConcurrency, KinematicStateReadsFromFourThreadsDuringAMove) {
  WorkcellOptions o;
  o.driver = "kinematic";
  o.scene = std::string(RKG_SCENES_DIR) + "/marker_pen.json";
  o.seed = 2;
  const std::unique_ptr<Workcell> cell = openWorkcell(o);
  const test::HammerResult r = test::hammer(
      *cell, "pen", [&](const std::function<bool()>& enough) { test::moveArm(*cell, enough); });
  EXPECT_TRUE(r.sane);
  EXPECT_GT(r.reads, 20);
  EXPECT_GE(r.frames, 3);
  // The readers saw the arm move, not one frozen state.
  EXPECT_GT(r.distinctPositions, 3);
  EXPECT_EQ(cell->robot().fault(), Fault::None);
}

}  // namespace
}  // namespace rkg::drivers
