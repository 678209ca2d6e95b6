// SPDX-License-Identifier: MIT
// The safety layer on the kinematic simulator: caps, ramps, the workspace box, the watchdog,
// joint-limit margins and hits, and the emergency stop (latched, released only on request).
#include "drivers/safety/safety_driver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "drivers/factory.h"
#include "drivers/sim/sim_workcell.h"

namespace rkg::drivers::safety {

namespace {

std::unique_ptr<sim::KinematicWorkcell> cell(SafetyLimits limits = SafetyLimits::gen3()) {
  return std::make_unique<sim::KinematicWorkcell>(std::string(RKG_SCENES_DIR) + "/marker_pen.json",
                                                  0, limits);
}

double fastestJoint(RobotDriver& robot) {
  double m = 0;
  for (double v : robot.jointState().velocity) m = std::max(m, std::abs(v));
  return m;
}

/// Steps the clock until every joint is under `speed`; the time it took, or -1.
double timeToRest(Workcell& c, double limit, double speed = 1e-3) {
  const double t0 = c.clock().now();
  while (c.clock().now() - t0 < limit) {
    if (fastestJoint(c.robot()) < speed) return c.clock().now() - t0;
    c.clock().sleepFor(0.001);
  }
  return -1;
}

}  // namespace

TEST(SafetyDriver, CapsJointSpeedsAndRampsThem) {
  SafetyLimits l = SafetyLimits::gen3();
  l.maxJointSpeed = 0.5;
  auto c = cell(l);
  const std::vector<double> fast{2, 0, 0, 0, 0, 0, 0};
  c->robot().sendJointVelocities(fast);
  // Ramped at 8 rad/s^2: after 20 ms at most 0.16 rad/s (plus one step).
  c->clock().sleepFor(0.02);
  EXPECT_LT(c->robot().jointState().velocity[0], 0.17);
  EXPECT_GT(c->robot().jointState().velocity[0], 0.05);
  for (int i = 0; i < 4; ++i) {  // refreshed within the watchdog period
    c->robot().sendJointVelocities(fast);
    c->clock().sleepFor(0.1);
  }
  EXPECT_NEAR(c->robot().jointState().velocity[0], 0.5, 1e-6);
  EXPECT_GE(c->robot().status().cappedCommands, 1);
}

TEST(SafetyDriver, CapsTwists) {
  auto c = cell();
  const Pose p0 = c->robot().toolPose();
  for (int i = 0; i < 10; ++i) {
    c->robot().sendTwist(Twist{{0, 3.0, 0}, {0, 0, 0}}, ReferenceFrame::Base);
    c->clock().sleepFor(0.1);
  }
  const Pose p1 = c->robot().toolPose();
  // 1 s at most 0.25 m/s.
  EXPECT_LT(std::abs(p1.position[1] - p0.position[1]), 0.25 + 1e-3);
  EXPECT_GT(std::abs(p1.position[1] - p0.position[1]), 0.15);
}

TEST(SafetyDriver, WatchdogStopsAStalledController) {
  auto c = cell();
  ASSERT_EQ(c->robot().limits().watchdog, 0.25);
  c->robot().sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0.3}}, ReferenceFrame::Tool);
  c->clock().sleepFor(0.1);
  EXPECT_GT(fastestJoint(c->robot()), 0.05);
  EXPECT_TRUE(c->robot().status().moving);
  // No refresh: the command expires 0.25 s after it was sent and the arm ramps to rest.
  c->clock().sleepFor(0.16);
  EXPECT_EQ(c->robot().status().watchdogTrips, 1);
  const double rest = timeToRest(*c, 1.0);
  ASSERT_GE(rest, 0);
  EXPECT_LT(rest, 0.1);
  EXPECT_FALSE(c->robot().status().moving);
  const SafetyStatus s = c->robot().status();
  EXPECT_NEAR(s.watchdogAt, 0.25, 2e-3);
  ASSERT_GT(s.restAt, s.watchdogAt);
  EXPECT_LT(s.restAt - s.watchdogAt, 0.1);
  // A later command is followed again.
  c->robot().sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0}}, ReferenceFrame::Tool);
  c->clock().sleepFor(0.1);
  EXPECT_GT(fastestJoint(c->robot()), 0.01);
}

TEST(SafetyDriver, RefreshedCommandsDoNotExpire) {
  auto c = cell();
  for (int i = 0; i < 30; ++i) {
    c->robot().sendTwist(Twist{{0.03, 0, 0}, {0, 0, 0}}, ReferenceFrame::Tool);
    c->clock().sleepFor(1.0 / 15);
  }
  EXPECT_EQ(c->robot().status().watchdogTrips, 0);
  EXPECT_GT(fastestJoint(c->robot()), 0.01);
}

TEST(SafetyDriver, EmergencyStopLatchesUntilReleased) {
  auto c = cell();
  for (int i = 0; i < 3; ++i) {
    c->robot().sendTwist(Twist{{0.05, 0.05, 0}, {0, 0, 0.4}}, ReferenceFrame::Tool);
    c->clock().sleepFor(0.05);
  }
  ASSERT_GT(fastestJoint(c->robot()), 0.05);
  // From another thread, as the HTTP route does; applied at the next simulator step.
  std::thread([&] { c->robot().requestEmergencyStop(); }).join();
  EXPECT_TRUE(c->robot().estopped());
  const double rest = timeToRest(*c, 0.5);
  ASSERT_GE(rest, 0);
  EXPECT_LE(rest, 0.1);
  const SafetyStatus s = c->robot().status();
  EXPECT_TRUE(s.estop);
  EXPECT_EQ(s.fault, Fault::EmergencyStop);
  ASSERT_GE(s.stoppedAt, s.estopAt);
  EXPECT_LE(s.stoppedAt - s.estopAt, 0.1);
  EXPECT_THROW(c->robot().sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0}}, ReferenceFrame::Tool),
               DriverError);
  EXPECT_THROW(c->robot().moveRelative(Pose{{0, 0, 0.01}, {1, 0, 0, 0}}, ReferenceFrame::Tool),
               DriverError);
  c->robot().clearFaults();  // does not release an emergency stop
  EXPECT_EQ(c->robot().fault(), Fault::EmergencyStop);
  c->robot().requestRelease();
  c->robot().sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0}}, ReferenceFrame::Tool);
  c->clock().sleepFor(0.1);
  EXPECT_FALSE(c->robot().status().estop);
  EXPECT_EQ(c->robot().fault(), Fault::None);
  EXPECT_GT(fastestJoint(c->robot()), 0.01);
}

TEST(SafetyDriver, EmergencyStopEndsABlockingMove) {
  auto c = cell();
  // A stepper standing in for the HTTP thread: the stop arrives 0.2 s into a long move.
  auto& clock = dynamic_cast<SimClock&>(c->clock());
  const double t0 = clock.now();
  const int id = clock.addStepper([&](double) {
    if (clock.now() - t0 > 0.2) c->robot().requestEmergencyStop();
  });
  try {
    c->robot().moveRelative(Pose{{0.2, 0, 0}, {1, 0, 0, 0}}, ReferenceFrame::Tool);
    ADD_FAILURE() << "the move ended normally";
  } catch (const DriverError& e) {
    EXPECT_EQ(e.fault(), Fault::EmergencyStop);
    EXPECT_NE(std::string(e.what()).find("emergency stop"), std::string::npos) << e.what();
  }
  clock.removeStepper(id);
  EXPECT_LT(clock.now() - t0, 0.3);
  EXPECT_LT(fastestJoint(c->robot()), 1e-3);
}

TEST(SafetyDriver, WorkspaceBoxRefusesMovesAndClipsTwists) {
  SafetyLimits l = SafetyLimits::gen3();
  l.workspace.min = {0.3, -0.3, 0.2};
  l.workspace.max = {0.6, 0.3, 0.5};
  auto c = cell(l);
  Pose target = c->robot().toolPose();
  target.position[2] = 0.1;
  try {
    c->robot().moveToPose(target);
    ADD_FAILURE() << "a target below the box was accepted";
  } catch (const DriverError& e) {
    EXPECT_EQ(e.fault(), Fault::Unreachable);
    EXPECT_NE(std::string(e.what()).find("workspace box"), std::string::npos);
  }
  // Down at 5 cm/s in the base frame for 3 s: the tool stops at the box's floor (z = 0.2).
  for (int i = 0; i < 45; ++i) {
    c->robot().sendTwist(Twist{{0, 0, -0.05}, {0, 0, 0}}, ReferenceFrame::Base);
    c->clock().sleepFor(1.0 / 15);
  }
  EXPECT_GT(c->robot().toolPose().position[2], 0.2 - 2e-3);
  EXPECT_LT(c->robot().toolPose().position[2], 0.21);
  EXPECT_GT(c->robot().status().clippedCommands, 0);
}

TEST(SafetyDriver, JointMarginsAreCheckedBeforeAMove) {
  auto c = cell();
  std::vector<double> q = c->robot().jointState().position;
  q[3] = 147.8 * M_PI / 180.0 - 0.01;  // within the 0.03 rad margin of joint 4's limit
  try {
    c->robot().moveToJoints(q);
    ADD_FAILURE() << "a target inside the margin was accepted";
  } catch (const DriverError& e) {
    EXPECT_EQ(e.fault(), Fault::JointLimit);
    EXPECT_NE(std::string(e.what()).find("joint 4"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c->robot().fault(), Fault::None);  // a refused move is no fault
  EXPECT_EQ(c->robot().status().rejectedMoves, 1);
}

TEST(SafetyDriver, JointSpeedTowardsALimitStopsAtTheMargin) {
  auto c = cell();
  std::vector<double> v(7, 0.0);
  v[5] = 1.0;  // joint 6 towards +120.3 deg
  for (int i = 0; i < 60; ++i) {
    c->robot().sendJointVelocities(v);
    c->clock().sleepFor(0.05);
  }
  const double q = c->robot().jointState().position[5];
  EXPECT_LT(q, 120.3 * M_PI / 180.0 - 1e-3);  // never hit the limit
  EXPECT_GT(q, 120.3 * M_PI / 180.0 - 0.03 - 0.06);
  EXPECT_EQ(c->robot().fault(), Fault::None);
}

TEST(SafetyDriver, AJointLimitHitIsAFaultThatStopsTheArm) {
  SafetyLimits l = SafetyLimits::gen3();
  l.jointMargin = 0;  // let the speed command run into the limit
  auto c = cell(l);
  std::vector<double> v(7, 0.0);
  v[5] = 1.0;
  for (int i = 0; i < 60 && c->robot().fault() == Fault::None; ++i) {
    c->robot().sendJointVelocities(v);
    c->clock().sleepFor(0.05);
  }
  EXPECT_EQ(c->robot().fault(), Fault::JointLimit);
  EXPECT_NE(c->robot().status().faultReason.find("joint 6"), std::string::npos);
  EXPECT_LT(fastestJoint(c->robot()), 1e-3);
  EXPECT_THROW(c->robot().sendJointVelocities(v), DriverError);
  c->robot().clearFaults();
  EXPECT_EQ(c->robot().fault(), Fault::None);
}

TEST(SafetyDriver, AnInjectedFaultStopsTheArmUntilCleared) {
  auto c = cell();
  c->robot().sendTwist(Twist{{0.05, 0, 0}, {0, 0, 0}}, ReferenceFrame::Tool);
  c->clock().sleepFor(0.1);
  c->robot().injectFault(Fault::Communication, "simulated disconnect");
  EXPECT_LT(fastestJoint(c->robot()), 1e-3);
  try {
    c->robot().setGripper(1.0);
    ADD_FAILURE();
  } catch (const DriverError& e) {
    EXPECT_EQ(e.fault(), Fault::Communication);
    EXPECT_NE(std::string(e.what()).find("simulated disconnect"), std::string::npos);
  }
  c->robot().clearFaults();
  EXPECT_NO_THROW(c->robot().setGripper(0.0));
}

TEST(DriverFactory, OpensTheKinematicSimulatorAndRefusesWhatIsNotBuilt) {
  WorkcellOptions o;
  o.driver = "kinematic";
  o.scene = std::string(RKG_SCENES_DIR) + "/lemon_bowl.json";
  auto c = openWorkcell(o);
  EXPECT_EQ(c->driverName(), "kinematic");
  EXPECT_TRUE(c->simulated());
  ASSERT_NE(c->truth(), nullptr);
  EXPECT_EQ(c->truth()->heldObject(), "");
  EXPECT_FALSE(c->camera().grab().color.empty());
  o.driver = "no-such-driver";
  EXPECT_THROW(openWorkcell(o), DriverError);
  EXPECT_TRUE(driverAvailable("kinematic"));
  EXPECT_FALSE(driverAvailable("no-such-driver"));
  for (const DriverInfo& d : driverInfos())
    if (!d.available) {
      o.driver = d.name;
      EXPECT_THROW(openWorkcell(o), DriverError) << d.name;
    }
  EXPECT_TRUE(driverAvailable(defaultDriver()));
  const auto names = sceneObjectNames(o.scene);
  EXPECT_NE(std::find(names.begin(), names.end(), "bowl"), names.end());
}

}  // namespace rkg::drivers::safety
