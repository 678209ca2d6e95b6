// SPDX-License-Identifier: MIT
// Broyden's rank-one update converges to the true Jacobian of a linear plant; damped least
// squares steps solve the linearised problem.
#include "executor/control/broyden_jacobian.h"

#include <gtest/gtest.h>

#include <random>

namespace rkg::executor::control {

TEST(BroydenJacobian, ConvergesToTheTrueJacobianOfALinearPlant) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd truth(4, 3);
  for (int i = 0; i < truth.size(); ++i) truth(i) = 100 * n(rng);
  BroydenJacobian j(4, 3);
  j.alpha = 1.0;
  Eigen::MatrixXd start = truth;
  for (int i = 0; i < start.size(); ++i) start(i) += 60 * n(rng);  // a poor initial estimate
  j.set(start);
  const double before = (j.matrix() - truth).norm();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd e = truth * q;
  for (int k = 0; k < 60; ++k) {
    Eigen::VectorXd dq(3);
    for (int i = 0; i < 3; ++i) dq[i] = 0.01 * n(rng);
    q += dq;
    const Eigen::VectorXd e1 = truth * q;
    j.update(dq, e1 - e);
    e = e1;
  }
  EXPECT_LT((j.matrix() - truth).norm(), 1e-3 * before);
}

TEST(BroydenJacobian, SecantConditionHoldsAfterAFullUpdate) {
  BroydenJacobian j(2, 2);
  j.alpha = 1.0;
  j.set(Eigen::Matrix2d::Identity());
  Eigen::Vector2d dq(0.02, -0.01), de(3.0, 1.0);
  ASSERT_TRUE(j.update(dq, de));
  EXPECT_TRUE((j.matrix() * dq).isApprox(de, 1e-12));
}

TEST(BroydenJacobian, SkipsUninformativeSteps) {
  BroydenJacobian j(2, 2);
  j.set(Eigen::Matrix2d::Identity() * 50);
  const Eigen::MatrixXd before = j.matrix();
  EXPECT_FALSE(j.update(Eigen::Vector2d(1e-6, 0), Eigen::Vector2d(5, 5)));     // tiny motion
  EXPECT_FALSE(j.update(Eigen::Vector2d(0.01, 0), Eigen::Vector2d(0.01, 0)));  // tiny change
  EXPECT_TRUE(j.matrix().isApprox(before));
}

TEST(BroydenJacobian, DampedStepSolvesTheLinearisedProblem) {
  BroydenJacobian j(3, 3);
  Eigen::Matrix3d m;
  m << 800, 20, -5, -10, 850, 30, 5, 0, 120;
  j.set(m);
  const Eigen::Vector3d e(40, -25, 10);
  const Eigen::VectorXd dq = j.step(e, 0.5, 1e-4);
  EXPECT_TRUE((m * dq).isApprox(-0.5 * e, 1e-4));
  // Heavier damping shortens the step but keeps it a descent direction.
  const Eigen::VectorXd damped = j.step(e, 0.5, 0.5);
  EXPECT_LT(damped.norm(), dq.norm());
  EXPECT_LT(e.dot(m * damped), 0);
}

}  // namespace rkg::executor::control
