// SPDX-License-Identifier: MIT
// Conversions between the drivers' plain pose/twist types and Eigen. Include from .cpp files only.
#pragma once

#include <Eigen/Geometry>

#include "drivers/types.h"

namespace rkg::drivers {

inline Eigen::Isometry3d toIsometry(const Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(p.orientation[0], p.orientation[1], p.orientation[2], p.orientation[3])
          .normalized()
          .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position[0], p.position[1], p.position[2]);
  return t;
}

inline Pose toPose(const Eigen::Isometry3d& t) {
  Eigen::Quaterniond q(t.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return Pose{{t.translation().x(), t.translation().y(), t.translation().z()},
              {q.w(), q.x(), q.y(), q.z()}};
}

/// Twist as a 6-vector (linear; angular).
inline Eigen::Matrix<double, 6, 1> toVector(const Twist& t) {
  Eigen::Matrix<double, 6, 1> v;
  v << t.linear[0], t.linear[1], t.linear[2], t.angular[0], t.angular[1], t.angular[2];
  return v;
}

inline Twist toTwist(const Eigen::Matrix<double, 6, 1>& v) {
  return Twist{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

/// The pose a relative move from `now` by `delta` aims at: `delta` composed in the tool frame,
/// or (base frame) its translation added and its rotation applied before the current one.
inline Eigen::Isometry3d relativeTarget(const Eigen::Isometry3d& now,
                                        const Eigen::Isometry3d& delta, ReferenceFrame frame) {
  if (frame == ReferenceFrame::Tool) return now * delta;
  Eigen::Isometry3d target = now;
  target.translation() += delta.translation();
  target.linear() = delta.linear() * now.linear();
  return target;
}

/// Pose error from `current` to `target`: translation and rotation vector, both in the base frame.
inline Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& current,
                                             const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

/// A pose from position and roll-pitch-yaw (extrinsic X, then Y, then Z), radians.
inline Eigen::Isometry3d fromRpy(const Eigen::Vector3d& xyz, double roll, double pitch,
                                 double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz;
  return t;
}

}  // namespace rkg::drivers
