// SPDX-License-Identifier: MIT
// The Gen3 on MuJoCo as a RobotDriver: joint-velocity or tool-twist commands turned into a
// joint reference (speed- and acceleration-limited) tracked by torque control with gravity
// compensation; blocking moves; contact-driven two-finger gripper.
#pragma once

#include <mutex>
#include <string>

#include "drivers/clock.h"
#include "drivers/robot_driver.h"
#include "drivers/sim/gen3_kinematics.h"

struct mjModel_;
struct mjData_;

namespace rkg::drivers::mujoco {

struct ArmOptions {
  double maxAcceleration = 8.0;    ///< rad/s^2 per joint (the reference's limit)
  double stopDeceleration = 40.0;  ///< rad/s^2 after an emergency stop or a fault
  double damping = 0.02;           ///< damped least squares for twists
  double maxLinearSpeed = 0.25;    ///< m/s, blocking moves and twist commands
  double maxAngularSpeed = 1.0;    ///< rad/s
  double moveTimeout = 20.0;       ///< s of simulated time per blocking move
  double gripperTimeout = 3.0;     ///< s of simulated time per gripper move
  double tableForceLimit = 25.0;  ///< N: the gripper pressing on the table harder latches Collision
  double maxFollowingError = 0.15;  ///< rad: an arm held back this far latches Collision
  /// Torque servo gains per joint (N m/rad, N m s/rad).
  double kpLarge = 2000, kdLarge = 80, kpSmall = 500, kdSmall = 20;
};

class MujocoWorld;

/// The arm of a `MujocoWorld`. Commands are served on the world's clock: non-blocking ones
/// take effect at the next physics step; blocking ones step the clock until done (on the thread
/// that steps it). Every method may be called from any thread: commands take the world's physics
/// mutex for their own duration only; state reads (joints, pose, gripper, fault, held object)
/// copy the snapshot published after each physics step and never wait for the physics.
class MujocoArm final : public RobotDriver {
 public:
  MujocoArm(MujocoWorld& world, SimClock& clock, const ArmOptions& options);
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;

  int dof() const override { return sim::Gen3Kinematics::kDof; }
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

  /// Places the arm at `q` at rest (no dynamics), e.g. for a scenario's start.
  void resetJoints(const sim::Gen3Kinematics::Vector7& q);
  /// The published state (as of the last physics step).
  sim::Gen3Kinematics::Vector7 joints() const;
  sim::Gen3Kinematics::Vector7 jointVelocities() const;
  const sim::Gen3Kinematics& kinematics() const { return kin_; }
  Eigen::Isometry3d toolIsometry() const;
  /// Distance between the finger pads (m).
  double gripperOpening() const;
  /// The object both finger pads touch, or empty: what the gripper holds, by contact only.
  std::string heldObject() const;
  /// Why the latched fault happened (empty without one).
  std::string faultReason() const;
  double now() const { return clock_.now(); }

  /// Called by the world, holding its physics mutex, between `mj_step1` and `mj_step2`: sets
  /// the actuators.
  void control(double dt);
  /// Called by the world, holding its physics mutex, after a physics step: latches table
  /// collisions and following errors.
  void check();
  /// Called by the world, holding its physics mutex, after `check`: publishes the state.
  void publish();

 private:
  enum class Mode { Idle, JointVelocity, Twist, PoseTarget, JointTarget };
  /// What readers see: a copy made after each physics step.
  struct State {
    sim::Gen3Kinematics::Vector7 q = sim::Gen3Kinematics::Vector7::Zero();
    sim::Gen3Kinematics::Vector7 qd = sim::Gen3Kinematics::Vector7::Zero();
    Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
    double opening = 0;
    double time = 0;
    Fault fault = Fault::None;
    std::string faultWhy;
    int heldBody = -1;  ///< a body both pads touch, or -1
  };
  // The *Locked functions need the world's physics mutex.
  sim::Gen3Kinematics::Vector7 liveJoints() const;
  sim::Gen3Kinematics::Vector7 liveVelocities() const;
  double liveOpening() const;
  int heldBodyLocked() const;
  void requireNoFaultLocked(const char* command) const;
  void latch(Fault f, const std::string& why);
  void runBlocking(double timeout, const char* what);
  sim::Gen3Kinematics::Vector7 command(const sim::Gen3Kinematics::Vector7& q);
  /// How far before its limit each joint is frozen (twists and blocking pose moves).
  sim::Gen3Kinematics::Vector7 limitMargins() const;

  MujocoWorld& world_;
  SimClock& clock_;
  ArmOptions options_;
  sim::Gen3Kinematics kin_;
  int qpos_[7]{}, dof_[7]{}, act_[7]{};
  int fingerQpos_[2]{}, fingerDof_[2]{}, fingerAct_[2]{};
  int padGeom_[2]{}, tableGeom_ = -1;
  double stroke_ = 0.085, fingerSpeed_ = 0.05;

  sim::Gen3Kinematics::Vector7 qRef_, qdRef_;
  Mode mode_ = Mode::Idle;
  sim::Gen3Kinematics::Vector7 jointCommand_;
  sim::Gen3Kinematics::Twist6 twistCommand_;
  ReferenceFrame twistFrame_ = ReferenceFrame::Base;
  Eigen::Isometry3d poseTarget_ = Eigen::Isometry3d::Identity();
  double linearCap_ = 0, angularCap_ = 0, tolerance_ = 0;
  bool targetReached_ = false;
  double bestError_ = 0, bestErrorTime_ = 0;

  double fingerRef_ = 0;     ///< each finger's closure reference (m)
  double fingerTarget_ = 0;  ///< closure the reference runs to

  Fault fault_ = Fault::None;
  std::string faultWhy_;
  bool braking_ = false;  ///< after a fault, until the arm stands still

  mutable std::mutex stateMutex_;  ///< guards `state_` only (held for a copy)
  State state_;
};

}  // namespace rkg::drivers::mujoco
