// SPDX-License-Identifier: MIT
// A RobotDriver decorator that keeps any arm inside rkg's safety envelope: speed and
// acceleration caps, a workspace box, a command watchdog, joint-limit margins, emergency stop.
#pragma once

#include <array>
#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "drivers/clock.h"
#include "drivers/robot_driver.h"

namespace rkg::drivers::safety {

/// An axis-aligned box in the base frame (m) the tool centre point must stay in.
struct WorkspaceBox {
  std::array<double, 3> min{-0.1, -0.8, -0.05};
  std::array<double, 3> max{1.1, 0.8, 1.0};
  bool contains(const std::array<double, 3>& p) const;
};

/// Position range of one joint; continuous joints have none.
struct JointRange {
  bool continuous = true;
  double lower = 0, upper = 0;  ///< rad
};

/// The envelope. Caps apply to commands before the wrapped driver sees them; zero disables a
/// cap (or the watchdog).
struct SafetyLimits {
  double maxJointSpeed = 1.2;           ///< rad/s, any joint (the vector is scaled as a whole)
  double maxJointAcceleration = 8.0;    ///< rad/s^2, commanded joint speeds ramp at most this
  double maxLinearSpeed = 0.25;         ///< m/s, tool twists and blocking moves
  double maxAngularSpeed = 1.0;         ///< rad/s
  double maxLinearAcceleration = 2.0;   ///< m/s^2, commanded twists ramp at most this
  double maxAngularAcceleration = 8.0;  ///< rad/s^2
  WorkspaceBox workspace;
  /// A velocity command expires this long (s, on the driver's clock) after it was sent unless
  /// refreshed: a stalled control loop then ramps the arm down to rest.
  double watchdog = 0.25;
  /// Blocking joint moves must end this far (rad) inside each position limit; joint-speed
  /// commands towards a limit closer than this are zeroed on that joint.
  double jointMargin = 0.03;
  /// A joint this close (rad) to a position limit under a velocity command is a joint-limit
  /// hit: the arm stops and `Fault::JointLimit` latches (blocking moves are the driver's own
  /// trajectories, which keep to the limits).
  double jointHit = 1e-3;
  std::vector<JointRange> joints;  ///< empty: no joint-limit checks

  /// The Kinova Gen3's position limits (joints 2, 4, 6) with the defaults above.
  static SafetyLimits gen3();
};

/// What the layer did, for GET /robot and tests.
struct SafetyStatus {
  bool estop = false;         ///< an emergency stop is latched (until release)
  Fault fault = Fault::None;  ///< the layer's or the wrapped driver's latched fault
  std::string faultReason;
  double estopAt = -1;       ///< driver-clock time the stop was applied (-1: none)
  double stoppedAt = -1;     ///< first time after it every joint speed was under 1e-3 rad/s
  long watchdogTrips = 0;    ///< velocity commands that expired
  double watchdogAt = -1;    ///< when the last one expired (-1: never)
  double restAt = -1;        ///< first time after that every joint was under 1e-3 rad/s
  long cappedCommands = 0;   ///< commands scaled down by a speed cap
  long clippedCommands = 0;  ///< twists cut at the workspace box
  long rejectedMoves = 0;    ///< blocking moves refused (box, joint margins)
  bool moving = false;       ///< a velocity command is being followed
};

/// Wraps `inner`; every command goes through the envelope, and `watch()` enforces what does not
/// wait for a command (requested stops, the watchdog, ramps, joint-limit hits). The factory
/// calls `watch()` on every step of a simulator's clock, or from a monitor thread for a real arm.
/// Every method may be called from any thread: the layer's state is guarded by one mutex, held
/// for a command or a watch() step but not while a blocking move of the wrapped driver runs
/// (its clock steps call watch()); reads (jointState, toolPose, gripperPosition) go straight to
/// the wrapped driver, which must allow them from any thread (the simulators and Kortex do).
/// `requestEmergencyStop`, `requestRelease` and `estopped` take no lock at all.
class SafetyDriver final : public RobotDriver {
 public:
  /// `stopImmediately`: a requested stop calls the wrapped driver at once, on the requesting
  /// thread (a real arm, whose driver is thread-safe for it); otherwise at the next `watch()`
  /// (a simulator, which must be stepped on one thread).
  SafetyDriver(RobotDriver& inner, Clock& clock, SafetyLimits limits, bool stopImmediately = false);

  int dof() const override { return inner_.dof(); }
  JointState jointState() override { return inner_.jointState(); }
  Pose toolPose() override { return inner_.toolPose(); }
  void sendJointVelocities(std::span<const double> velocities) override;
  void sendTwist(const Twist& twist, ReferenceFrame frame) override;
  void moveToPose(const Pose& target, const MoveOptions& options = {}) override;
  void moveRelative(const Pose& delta, ReferenceFrame frame,
                    const MoveOptions& options = {}) override;
  void moveToJoints(std::span<const double> target, const MoveOptions& options = {}) override;
  void setGripper(double position) override;
  double gripperPosition() override { return inner_.gripperPosition(); }
  void stop() override;
  void emergencyStop() override;
  Fault fault() const override;
  /// Clears the layer's and the wrapped driver's faults, except a requested emergency stop
  /// (only `requestRelease` releases that).
  void clearFaults() override;

  /// Thread-safe: latches an emergency stop (applied at once or at the next watch()).
  void requestEmergencyStop();
  /// Thread-safe: releases a requested emergency stop (applied at the next command or watch).
  void requestRelease();
  bool estopped() const { return estopRequested_.load(); }
  /// Enforcement without a command: call at the control rate or faster.
  void watch();
  /// Latches `fault` in the layer as if the arm had reported it (a simulated disconnect or
  /// joint fault, for tests): the arm stops and every command throws until clearFaults().
  void injectFault(Fault fault, std::string why);

  SafetyStatus status() const;
  const SafetyLimits& limits() const { return limits_; }
  RobotDriver& inner() { return inner_; }

 private:
  enum class Active { None, Joints, Twist };
  // Every private function is called holding `mutex_`.
  void applyRequests();
  Fault faultLocked() const;
  void require(const char* command);
  void latch(Fault f, std::string why);
  void ramp(double now);
  void stopInner();
  void checkJointHit();
  void noteStopped(double now);

  RobotDriver& inner_;
  Clock& clock_;
  SafetyLimits limits_;
  bool stopImmediately_;
  std::atomic<bool> estopRequested_{false};
  std::atomic<bool> releaseRequested_{false};
  bool estopApplied_ = false;
  std::mutex immediateMutex_;  ///< serialises stops applied from other threads
  mutable std::mutex mutex_;   ///< guards everything below

  Active active_ = Active::None;
  ReferenceFrame frame_ = ReferenceFrame::Tool;
  std::vector<double> target_, sent_;  ///< commanded (after caps) and last sent to `inner_`
  double commandTime_ = 0;             ///< when the active command was last refreshed
  double rampTime_ = 0;                ///< when `sent_` was last updated
  bool expired_ = false;

  Fault fault_ = Fault::None;
  std::string faultWhy_;
  SafetyStatus stats_;
};

}  // namespace rkg::drivers::safety
