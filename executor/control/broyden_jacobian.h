// SPDX-License-Identifier: MIT
// The estimated visuomotor Jacobian: exploratory initialisation, Broyden rank-one update and
// the damped-least-squares step. Numeric core of the controller; includes Eigen.
#pragma once

#include <Eigen/Core>

namespace rkg::executor::control {

class BroydenJacobian {
 public:
  /// `rows` error rows by `cols` motor axes, zero until initialised.
  BroydenJacobian(int rows = 0, int cols = 0);

  void resize(int rows, int cols);
  void set(const Eigen::MatrixXd& j) { j_ = j; }
  void setColumn(int col, const Eigen::VectorXd& c) { j_.col(col) = c; }
  const Eigen::MatrixXd& matrix() const { return j_; }

  /// J <- J + alpha (de - J dq) dq^T / (dq^T dq). Skipped (returns false) when |dq| < minDq or
  /// |de| < minDe: such steps carry more noise than information.
  bool update(const Eigen::VectorXd& dq, const Eigen::VectorXd& de);

  /// dq = -gain J+ e with damped least squares: J+ = J^T (J J^T + mu^2 I)^-1, where mu is
  /// `damping` times the largest singular value (so it is scale-free).
  Eigen::VectorXd step(const Eigen::VectorXd& e, double gain, double damping) const;

  double alpha = 0.5;
  double minDq = 5e-4;
  double minDe = 1.0;

 private:
  Eigen::MatrixXd j_;
};

}  // namespace rkg::executor::control
