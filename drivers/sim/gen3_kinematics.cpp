// SPDX-License-Identifier: MIT
// Kinova Gen3 7-DOF kinematics (Kinova Gen3 user guide, classic DH table).
#include "drivers/sim/gen3_kinematics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace rkg::drivers::sim {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double deg(double d) { return d * kPi / 180.0; }

Eigen::Isometry3d dhTransform(const DhRow& row, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(row.alpha), sa = std::sin(row.alpha);
  Eigen::Matrix4d m;
  m << ct, -st * ca, st * sa, row.a * ct,  //
      st, ct * ca, -ct * sa, row.a * st,   //
      0, sa, ca, row.d,                    //
      0, 0, 0, 1;
  Eigen::Isometry3d t;
  t.matrix() = m;
  return t;
}
}  // namespace

const std::array<DhRow, 8>& Gen3Kinematics::dhTable() {
  // Base -> frame 1 is fixed (alpha = pi); then joints 1..7; the last row reaches the
  // interface module. theta = 0, q1, q2 + pi, ..., q7 + pi.
  static const std::array<DhRow, 8> table{{
      {kPi, 0, 0.0, 0, false},
      {kPi / 2, 0, -0.2848, 0, true},
      {kPi / 2, 0, -0.0118, kPi, true},
      {kPi / 2, 0, -0.4208, kPi, true},
      {kPi / 2, 0, -0.0128, kPi, true},
      {kPi / 2, 0, -0.3143, kPi, true},
      {kPi / 2, 0, 0.0, kPi, true},
      {kPi, 0, -0.1674, kPi, true},
  }};
  return table;
}

const std::array<JointLimit, 7>& Gen3Kinematics::limits() {
  static const std::array<JointLimit, 7> l{{
      {true, 0, 0, deg(80)},
      {false, deg(-128.9), deg(128.9), deg(80)},
      {true, 0, 0, deg(80)},
      {false, deg(-147.8), deg(147.8), deg(80)},
      {true, 0, 0, deg(70)},
      {false, deg(-120.3), deg(120.3), deg(70)},
      {true, 0, 0, deg(70)},
  }};
  return l;
}

Gen3Kinematics::Gen3Kinematics(const Eigen::Isometry3d& tool) : tool_(tool) {}

Eigen::Isometry3d Gen3Kinematics::defaultTool() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0, 0, 0.13);
  return t;
}

Gen3Kinematics::Vector7 Gen3Kinematics::homeJoints() {
  Vector7 q;
  q << deg(0), deg(15), deg(180), deg(-130), deg(0), deg(55), deg(90);
  return q;
}

Eigen::Isometry3d Gen3Kinematics::flange(const Vector7& q) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  int joint = 0;
  for (const DhRow& row : dhTable()) {
    const double theta = row.thetaOffset + (row.actuated ? q[joint++] : 0.0);
    t = t * dhTransform(row, theta);
  }
  return t;
}

Eigen::Isometry3d Gen3Kinematics::forward(const Vector7& q) const { return flange(q) * tool_; }

Gen3Kinematics::Jacobian Gen3Kinematics::jacobian(const Vector7& q) const {
  // Joint i turns about the z axis of the frame before its own DH row.
  std::array<Eigen::Vector3d, 7> axes, origins;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  int joint = 0;
  for (const DhRow& row : dhTable()) {
    if (row.actuated) {
      axes[joint] = t.linear().col(2);
      origins[joint] = t.translation();
    }
    const double theta = row.thetaOffset + (row.actuated ? q[joint++] : 0.0);
    t = t * dhTransform(row, theta);
  }
  const Eigen::Vector3d p = (t * tool_).translation();
  Jacobian j;
  for (int i = 0; i < kDof; ++i) {
    j.block<3, 1>(0, i) = axes[i].cross(p - origins[i]);
    j.block<3, 1>(3, i) = axes[i];
  }
  return j;
}

Gen3Kinematics::Vector7 Gen3Kinematics::limitSpeeds(const Vector7& qdot, double fraction) {
  double scale = 1.0;
  for (int i = 0; i < kDof; ++i) {
    const double cap = fraction * limits()[i].maxSpeed;
    if (std::abs(qdot[i]) > cap) scale = std::min(scale, cap / std::abs(qdot[i]));
  }
  return qdot * scale;
}

bool Gen3Kinematics::withinLimits(const Vector7& q) {
  for (int i = 0; i < kDof; ++i) {
    const JointLimit& l = limits()[i];
    if (!l.continuous && (q[i] < l.lower || q[i] > l.upper)) return false;
  }
  return true;
}

Gen3Kinematics::Vector7 Gen3Kinematics::twistToJointVelocities(const Vector7& q,
                                                               const Twist6& twist, double damping,
                                                               const Vector7* margins) const {
  Jacobian j = jacobian(q);
  Vector7 qdot = Vector7::Zero();
  std::array<bool, kDof> frozen{};
  for (int pass = 0; pass < 3; ++pass) {
    Jacobian jm = j;
    for (int i = 0; i < kDof; ++i)
      if (frozen[i]) jm.col(i).setZero();
    const Eigen::Matrix<double, 6, 6> a =
        jm * jm.transpose() + damping * damping * Eigen::Matrix<double, 6, 6>::Identity();
    qdot = jm.transpose() * a.ldlt().solve(twist);
    bool changed = false;
    for (int i = 0; i < kDof; ++i) {
      const JointLimit& l = limits()[i];
      if (l.continuous || frozen[i]) continue;
      const double margin = margins ? (*margins)[i] : 1e-3;
      if ((q[i] >= l.upper - margin && qdot[i] > 0) || (q[i] <= l.lower + margin && qdot[i] < 0)) {
        frozen[i] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (int i = 0; i < kDof; ++i)
    if (frozen[i]) qdot[i] = 0;
  return limitSpeeds(qdot);
}

std::optional<Gen3Kinematics::Vector7> Gen3Kinematics::inverse(const Eigen::Isometry3d& target,
                                                               const Vector7& seed) const {
  Vector7 q = seed;
  for (int it = 0; it < 500; ++it) {
    const Eigen::Isometry3d t = forward(q);
    Twist6 e;
    e.head<3>() = target.translation() - t.translation();
    const Eigen::AngleAxisd aa(target.linear() * t.linear().transpose());
    e.tail<3>() = aa.axis() * aa.angle();
    if (e.head<3>().norm() < 1e-4 && e.tail<3>().norm() < 1e-3) return q;
    // Limit the step so the linearisation holds.
    const double n = e.norm();
    if (n > 0.1) e *= 0.1 / n;
    const Jacobian j = jacobian(q);
    const Eigen::Matrix<double, 6, 6> a =
        j * j.transpose() + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
    q += j.transpose() * a.ldlt().solve(e);
    for (int i = 0; i < kDof; ++i) {
      const JointLimit& l = limits()[i];
      if (!l.continuous) q[i] = std::clamp(q[i], l.lower, l.upper);
    }
  }
  return std::nullopt;
}

}  // namespace rkg::drivers::sim
