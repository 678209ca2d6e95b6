// SPDX-License-Identifier: MIT
// Gen3 kinematics: Kinova's documented home pose, the Jacobian against finite differences,
// damped least squares, inverse kinematics and limits.
#include "drivers/sim/gen3_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace rkg::drivers::sim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

Gen3Kinematics::Vector7 randomJoints(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Gen3Kinematics::Vector7 q;
  for (int i = 0; i < 7; ++i) {
    const JointLimit& l = Gen3Kinematics::limits()[i];
    q[i] = l.continuous ? u(rng) * std::numbers::pi : u(rng) * 0.9 * l.upper;
  }
  return q;
}
}  // namespace

TEST(Gen3Kinematics, HomePoseMatchesKinovaUserGuide) {
  // Kortex reports the bracelet (no tool) at home as x 0.457, y 0.001, z 0.434 m with
  // Tait-Bryan angles (90, 0, 90) degrees.
  const Gen3Kinematics k(Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d t = k.flange(Gen3Kinematics::homeJoints());
  EXPECT_NEAR(t.translation().x(), 0.4566, 1e-3);
  EXPECT_NEAR(t.translation().y(), 0.0010, 1e-3);
  EXPECT_NEAR(t.translation().z(), 0.4338, 1e-3);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(0, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_TRUE(t.linear().isApprox(expected, 1e-6)) << t.linear();
  EXPECT_TRUE(Gen3Kinematics::withinLimits(Gen3Kinematics::homeJoints()));
}

TEST(Gen3Kinematics, ZeroPoseIsStraightUp) {
  // All joints at zero: the arm stands vertical, 1.1873 m from the base to the interface.
  const Gen3Kinematics k(Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d t = k.flange(Gen3Kinematics::Vector7::Zero());
  EXPECT_NEAR(t.translation().x(), 0.0, 1e-9);
  EXPECT_NEAR(t.translation().z(), 1.1873, 1e-9);
  EXPECT_NEAR(t.translation().y(), -0.0246, 1e-9);  // the offsets of joints 2 and 4 add up
}

TEST(Gen3Kinematics, ToolOffsetAlongFlangeZ) {
  const Gen3Kinematics k;
  const auto q = Gen3Kinematics::homeJoints();
  const Eigen::Isometry3d f = k.flange(q), t = k.forward(q);
  EXPECT_TRUE((t.translation() - f.translation()).isApprox(f.linear().col(2) * 0.13, 1e-12));
  // At home the tool points forward along base x.
  EXPECT_NEAR(t.translation().x(), 0.4566 + 0.13, 1e-3);
}

TEST(Gen3Kinematics, JacobianMatchesFiniteDifferences) {
  const Gen3Kinematics k;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = randomJoints(rng);
    const auto j = k.jacobian(q);
    const Eigen::Isometry3d t0 = k.forward(q);
    const double h = 1e-6;
    for (int i = 0; i < 7; ++i) {
      auto qh = q;
      qh[i] += h;
      const Eigen::Isometry3d t1 = k.forward(qh);
      const Eigen::Vector3d dv = (t1.translation() - t0.translation()) / h;
      const Eigen::AngleAxisd aa(t1.linear() * t0.linear().transpose());
      const Eigen::Vector3d dw = aa.axis() * aa.angle() / h;
      EXPECT_TRUE(dv.isApprox(j.block<3, 1>(0, i), 1e-4) ||
                  (dv - j.block<3, 1>(0, i)).norm() < 1e-6)
          << "trial " << trial << " joint " << i;
      EXPECT_LT((dw - j.block<3, 1>(3, i)).norm(), 1e-5) << "trial " << trial << " joint " << i;
    }
  }
}

TEST(Gen3Kinematics, DampedLeastSquaresRealisesTwist) {
  const Gen3Kinematics k;
  const auto q = Gen3Kinematics::homeJoints();
  Gen3Kinematics::Twist6 twist;
  twist << 0.05, -0.02, 0.03, 0.0, 0.1, -0.05;
  const auto qdot = k.twistToJointVelocities(q, twist, 1e-3);
  EXPECT_LT((k.jacobian(q) * qdot - twist).norm(), 1e-4);
}

TEST(Gen3Kinematics, SpeedLimitScalesWholeVector) {
  Gen3Kinematics::Vector7 qdot;
  qdot << 10, 1, 0, 0, 0, 0, 0;
  const auto limited = Gen3Kinematics::limitSpeeds(qdot);
  EXPECT_NEAR(limited[0], 80 * kDeg, 1e-12);
  EXPECT_NEAR(limited[1] / limited[0], 0.1, 1e-12);  // direction kept
}

TEST(Gen3Kinematics, FrozenJointAtLimitIsNotPushedFurther) {
  const Gen3Kinematics k;
  auto q = Gen3Kinematics::homeJoints();
  q[3] = Gen3Kinematics::limits()[3].upper;  // joint 4 at its upper limit
  Gen3Kinematics::Twist6 twist = Gen3Kinematics::Twist6::Zero();
  // Find a twist that joint 4 alone would serve with positive speed.
  twist = k.jacobian(q).col(3) * 0.1;
  const auto qdot = k.twistToJointVelocities(q, twist, 1e-3);
  EXPECT_LE(qdot[3], 0.0);
}

TEST(Gen3Kinematics, InverseKinematicsReachesPoseAboveTable) {
  const Gen3Kinematics k;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;  // tool pointing down
  target.translation() = Eigen::Vector3d(0.45, 0.05, 0.30);
  const auto q = k.inverse(target, Gen3Kinematics::homeJoints());
  ASSERT_TRUE(q.has_value());
  EXPECT_TRUE(Gen3Kinematics::withinLimits(*q));
  EXPECT_LT((k.forward(*q).translation() - target.translation()).norm(), 1e-4);
}

TEST(Gen3Kinematics, JointLimitsFromUserGuide) {
  const auto& l = Gen3Kinematics::limits();
  EXPECT_TRUE(l[0].continuous && l[2].continuous && l[4].continuous && l[6].continuous);
  EXPECT_NEAR(l[1].upper, 128.9 * kDeg, 1e-9);
  EXPECT_NEAR(l[3].upper, 147.8 * kDeg, 1e-9);
  EXPECT_NEAR(l[5].upper, 120.3 * kDeg, 1e-9);
  EXPECT_NEAR(l[0].maxSpeed, 80 * kDeg, 1e-9);
  EXPECT_NEAR(l[6].maxSpeed, 70 * kDeg, 1e-9);
}

}  // namespace rkg::drivers::sim
