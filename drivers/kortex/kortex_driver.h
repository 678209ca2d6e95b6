// SPDX-License-Identifier: MIT
// The real Kinova Gen3 arm and its Robotiq 2F-85 through the Kortex API (TCP 10000 for
// commands, UDP 10001 for 1 kHz cyclic feedback). Built only with RKG_WITH_KORTEX.
#pragma once

#include <memory>
#include <string>

#include "drivers/robot_driver.h"

namespace rkg::drivers::kortex {

struct KortexConfig {
  std::string address = "192.168.1.10";  ///< the arm's factory default address
  int commandPort = 10000;               ///< TCP: Base services (twists, actions, gripper)
  int cyclicPort = 10001;                ///< UDP: BaseCyclic feedback
  std::string username = "admin";
  std::string password;  ///< never logged
  int sessionTimeoutMs = 60000;
  int connectionTimeoutMs = 2000;
  double actionTimeout = 30;  ///< s for blocking moves
};

/// `RobotDriver` over a Kortex session. Angles cross the API in degrees and are converted;
/// Kortex errors become `DriverError(Fault::Communication, ...)`, aborted actions
/// `Fault::Unreachable`, and a latched arm fault shows in `fault()`.
class KortexDriver final : public RobotDriver {
 public:
  /// Connects and opens a session; throws DriverError when the arm does not answer.
  explicit KortexDriver(const KortexConfig& config);
  ~KortexDriver() override;

  int dof() const override;
  JointState jointState() override;
  Pose toolPose() override;
  void sendJointVelocities(std::span<const double> velocities) override;
  void sendTwist(const Twist& twist, ReferenceFrame frame) override;
  void moveToPose(const Pose& target, const MoveOptions& options = {}) override;
  void moveRelative(const Pose& delta, ReferenceFrame frame,
                    const MoveOptions& options = {}) override;
  void moveToJoints(std::span<const double> target, const MoveOptions& options = {}) override;
  void setGripper(double position) override;
  double gripperPosition() override;
  void stop() override;
  void emergencyStop() override;
  Fault fault() const override;
  void clearFaults() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rkg::drivers::kortex
