// SPDX-License-Identifier: MIT
// Kinova Gen3 7-DOF kinematics: forward kinematics from the published classic DH table, the
// geometric Jacobian, and damped-least-squares twist-to-joint mapping with limits.
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rkg::drivers::sim {

/// One classic Denavit-Hartenberg row: T = Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = q + offset.
struct DhRow {
  double alpha, a, d, thetaOffset;
  bool actuated;
};

/// Position and speed limits of one joint; `continuous` joints have no position limit.
struct JointLimit {
  bool continuous = true;
  double lower = 0, upper = 0;  ///< rad
  double maxSpeed = 0;          ///< rad/s
};

class Gen3Kinematics {
 public:
  static constexpr int kDof = 7;
  using Vector7 = Eigen::Matrix<double, 7, 1>;
  using Jacobian = Eigen::Matrix<double, 6, 7>;
  using Twist6 = Eigen::Matrix<double, 6, 1>;

  /// `tool` is the tool centre point in the interface-module (flange) frame.
  explicit Gen3Kinematics(const Eigen::Isometry3d& tool = defaultTool());

  /// The Robotiq 2F-85 on the Gen3 bracelet: the pads' centre 0.13 m along the flange z axis.
  static Eigen::Isometry3d defaultTool();
  /// Kinova's "Home" joint angles: (0, 15, 180, 230, 0, 55, 90) degrees as the Web App shows
  /// them, i.e. joint 4 at -130 degrees inside its +-147.8 degree range.
  static Vector7 homeJoints();

  static const std::array<DhRow, 8>& dhTable();
  static const std::array<JointLimit, 7>& limits();

  /// Flange (interface module) pose in the base frame.
  Eigen::Isometry3d flange(const Vector7& q) const;
  /// Tool centre point pose in the base frame.
  Eigen::Isometry3d forward(const Vector7& q) const;
  /// Geometric Jacobian at the tool centre point, base frame, rows (v; w).
  Jacobian jacobian(const Vector7& q) const;

  /// Joint velocities realising `twist` (base frame, at the TCP) by damped least squares.
  /// Joints at a position limit that the solution would push further are frozen and the rest
  /// re-solved; the result is scaled as a whole to respect every joint's speed limit.
  /// `margins` (rad per joint; null: 1e-3 each): how far before its limit a joint is frozen.
  Vector7 twistToJointVelocities(const Vector7& q, const Twist6& twist, double damping,
                                 const Vector7* margins = nullptr) const;

  /// Joint angles reaching `target` (TCP, base frame) by damped Newton steps from `seed`,
  /// respecting position limits; nothing when no solution within 0.1 mm / 0.05 deg is found.
  std::optional<Vector7> inverse(const Eigen::Isometry3d& target, const Vector7& seed) const;

  /// Scales `qdot` as a whole so that no joint exceeds `fraction` of its speed limit.
  static Vector7 limitSpeeds(const Vector7& qdot, double fraction = 1.0);
  /// True when every limited joint of `q` lies inside its range.
  static bool withinLimits(const Vector7& q);

  const Eigen::Isometry3d& tool() const { return tool_; }

 private:
  Eigen::Isometry3d tool_;
};

}  // namespace rkg::drivers::sim
