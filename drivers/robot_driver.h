// SPDX-License-Identifier: MIT
// The arm as the executor sees it: state, velocity commands, blocking moves, gripper, stop.
#pragma once

#include <span>

#include "drivers/types.h"

namespace rkg::drivers {

/// One robot arm with a parallel gripper. Implemented by the simulator and the Kortex driver.
/// Commands throw `DriverError` when the arm is faulted or the command is invalid; once a fault
/// is latched every command but `clearFaults` throws until it is cleared.
class RobotDriver {
 public:
  virtual ~RobotDriver() = default;

  /// Number of actuated joints (7 for the Gen3).
  virtual int dof() const = 0;
  virtual JointState jointState() = 0;
  /// Tool centre point pose in the base frame.
  virtual Pose toolPose() = 0;

  /// Non-blocking joint speeds (rad/s), held until the next command, `stop` or a fault.
  /// Speeds over the joint limits are scaled down as a whole.
  virtual void sendJointVelocities(std::span<const double> velocities) = 0;
  /// Non-blocking tool twist in `frame`, held until the next command, `stop` or a fault.
  virtual void sendTwist(const Twist& twist, ReferenceFrame frame) = 0;

  /// Blocking move of the tool to `target` (base frame). Throws on fault or time-out.
  virtual void moveToPose(const Pose& target, const MoveOptions& options = {}) = 0;
  /// Blocking move of the tool by `delta` expressed in `frame` (position offset and rotation).
  virtual void moveRelative(const Pose& delta, ReferenceFrame frame,
                            const MoveOptions& options = {}) = 0;
  /// Blocking joint-space move. Throws on fault, an out-of-limit target or time-out.
  virtual void moveToJoints(std::span<const double> target, const MoveOptions& options = {}) = 0;

  /// Blocking gripper move; `position` is 0 (open) to 1 (closed). Returns when the fingers stop,
  /// either at the target or on an object.
  virtual void setGripper(double position) = 0;
  /// Current finger position, 0 (open) to 1 (closed).
  virtual double gripperPosition() = 0;

  /// Stops all motion (zero velocity), keeps the driver usable.
  virtual void stop() = 0;
  /// Stops and latches `Fault::EmergencyStop`.
  virtual void emergencyStop() = 0;
  virtual Fault fault() const = 0;
  virtual void clearFaults() = 0;
};

}  // namespace rkg::drivers
