// SPDX-License-Identifier: MIT
// Broyden rank-one Jacobian update and damped least squares.
#include "executor/control/broyden_jacobian.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

namespace rkg::executor::control {

BroydenJacobian::BroydenJacobian(int rows, int cols) : j_(Eigen::MatrixXd::Zero(rows, cols)) {}

void BroydenJacobian::resize(int rows, int cols) { j_ = Eigen::MatrixXd::Zero(rows, cols); }

bool BroydenJacobian::update(const Eigen::VectorXd& dq, const Eigen::VectorXd& de) {
  const double dqn = dq.norm();
  if (dqn < minDq || de.norm() < minDe) return false;
  j_ += alpha * (de - j_ * dq) * dq.transpose() / (dqn * dqn);
  return true;
}

Eigen::VectorXd BroydenJacobian::step(const Eigen::VectorXd& e, double gain, double damping) const {
  const double sigma = j_.size() ? Eigen::JacobiSVD<Eigen::MatrixXd>(j_).singularValues()(0) : 0.0;
  const double mu = damping * sigma + 1e-9;
  const Eigen::MatrixXd a =
      j_ * j_.transpose() + mu * mu * Eigen::MatrixXd::Identity(j_.rows(), j_.rows());
  return -gain * j_.transpose() * a.ldlt().solve(e);
}

}  // namespace rkg::executor::control
