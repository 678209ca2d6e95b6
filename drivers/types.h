// SPDX-License-Identifier: MIT
// Plain value types shared by every robot driver: poses, twists, joint state and faults.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rkg::drivers {

/// A rigid transform: position in metres, orientation as a unit quaternion (w, x, y, z).
struct Pose {
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 4> orientation{1, 0, 0, 0};
};

/// A spatial velocity: linear in m/s, angular in rad/s, about the tool centre point.
struct Twist {
  std::array<double, 3> linear{0, 0, 0};
  std::array<double, 3> angular{0, 0, 0};
};

/// The frame a twist or a relative move is expressed in (Kortex: CARTESIAN_REFERENCE_FRAME_*).
enum class ReferenceFrame : std::uint8_t { Base, Tool };

/// Joint positions (rad) and velocities (rad/s) at one instant of the driver's clock.
struct JointState {
  std::vector<double> position;
  std::vector<double> velocity;
  double timestamp = 0;  ///< seconds on the driver's clock
};

/// What stopped the arm. `None` means the driver accepts commands.
enum class Fault : std::uint8_t {
  None,
  EmergencyStop,
  JointLimit,
  Collision,
  Unreachable,
  Timeout,
  Communication,
  InvalidCommand,
};

const char* faultName(Fault f);

/// A driver's failure. Thrown by commands; the executor maps it to a node Failure.
class DriverError : public std::runtime_error {
 public:
  DriverError(Fault fault, const std::string& what) : std::runtime_error(what), fault_(fault) {}
  Fault fault() const { return fault_; }

 private:
  Fault fault_;
};

/// Limits of one blocking move; zero means the driver's default.
struct MoveOptions {
  double maxLinearSpeed = 0;     ///< m/s
  double maxAngularSpeed = 0;    ///< rad/s
  double timeout = 0;            ///< seconds on the driver's clock
  double positionTolerance = 0;  ///< m (pose moves) or rad (joint moves)
};

}  // namespace rkg::drivers
