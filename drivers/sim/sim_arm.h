// SPDX-License-Identifier: MIT
// The simulated Kinova Gen3 with a 2F-85-like gripper: a RobotDriver integrated at the virtual
// clock's rate (1 kHz), interacting with the scene (grasp, carry, release, table collision).
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "drivers/clock.h"
#include "drivers/robot_driver.h"
#include "drivers/sim/gen3_kinematics.h"
#include "drivers/sim/gripper.h"
#include "drivers/sim/scene.h"

namespace rkg::drivers::sim {

struct ArmOptions {
  double maxAcceleration = 8.0;  ///< rad/s^2 per joint
  double damping = 0.02;         ///< damped least squares for twists
  double maxLinearSpeed = 0.25;  ///< m/s, blocking moves and twist commands
  double maxAngularSpeed = 1.0;  ///< rad/s
  double moveTimeout = 20.0;     ///< s of virtual time per blocking move
  double tableClearance = 0.0;   ///< a pad tip below this height (m) is a collision
};

/// Thread safety: one thread steps the clock; any thread may call any method. The arm's state
/// and the scene it moves are guarded by `stateMutex()`, held for one step or command (never
/// while a blocking move waits for the clock) and by the camera while it renders.
class SimCamera;

class SimArm final : public RobotDriver {
 public:
  /// Registers itself on `clock`; `scene` must outlive the arm.
  SimArm(SimClock& clock, Scene& scene, const ArmOptions& options = {});
  ~SimArm() override;
  SimArm(const SimArm&) = delete;
  SimArm& operator=(const SimArm&) = delete;

  int dof() const override { return Gen3Kinematics::kDof; }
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

  /// Places the arm at `q` at rest (no integration), e.g. for a scenario's start.
  void resetJoints(const Gen3Kinematics::Vector7& q);
  Gen3Kinematics::Vector7 joints() const;
  const Gen3Kinematics& kinematics() const { return kin_; }
  const GripperGeometry& gripper() const { return gripperGeometry_; }
  Eigen::Isometry3d toolIsometry() const;
  double gripperOpening() const;
  /// The object held by the fingers, or empty.
  std::string heldObject() const;
  /// Guards the arm's state and the scene's poses (the camera holds it while it renders).
  std::mutex& stateMutex() const { return mutex_; }
  /// Virtual seconds spent moving so far.
  double now() const { return clock_.now(); }

 private:
  friend class SimCamera;  // renders holding `mutex_`
  enum class Mode { Idle, JointVelocity, Twist, PoseTarget, JointTarget };
  // Everything below is called holding `mutex_`.
  Eigen::Isometry3d toolLocked() const { return kin_.forward(q_); }
  double openingLocked() const { return gripperGeometry_.opening(gripper_); }
  void step(double dt);
  void stepGripper(double dt);
  void carryHeld();
  void checkCollision();
  void requireNoFault(const char* command) const;
  void latch(Fault f, const std::string& why);
  /// Steps the clock until the current blocking target is reached; throws on fault/time-out.
  void runBlocking(std::unique_lock<std::mutex>& lock, double timeout, const char* what);

  mutable std::mutex mutex_;
  SimClock& clock_;
  Scene& scene_;
  ArmOptions options_;
  Gen3Kinematics kin_;
  GripperGeometry gripperGeometry_;
  int stepperId_ = -1;

  Gen3Kinematics::Vector7 q_, qdot_;
  Mode mode_ = Mode::Idle;
  Gen3Kinematics::Vector7 jointCommand_;
  Gen3Kinematics::Twist6 twistCommand_;
  ReferenceFrame twistFrame_ = ReferenceFrame::Base;
  Eigen::Isometry3d poseTarget_ = Eigen::Isometry3d::Identity();
  double linearCap_ = 0, angularCap_ = 0, tolerance_ = 0;
  bool targetReached_ = false;
  double bestError_ = 0, bestErrorTime_ = 0;

  double gripper_ = 0, gripperTarget_ = 0;
  double closeStartOpening_ = 0;  ///< fingers enclose what lay between them when closing began
  bool gripperMoving_ = false;
  std::string held_;
  Eigen::Isometry3d heldInTool_ = Eigen::Isometry3d::Identity();
  double heldWidth_ = 0;
  Eigen::Vector3d graspToolStart_ = Eigen::Vector3d::Zero();
  double graspJointStart_ = 0;

  Fault fault_ = Fault::None;
  std::string faultWhy_;
};

}  // namespace rkg::drivers::sim
