// SPDX-License-Identifier: MIT
// The UIBVS control step: perceive, stack errors, update the Jacobian, check verdicts, command.
#include "executor/control/uibvs_controller.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "drivers/pose_eigen.h"
#include "executor/control/broyden_jacobian.h"

namespace rkg::executor::control {

void stopQuietly(drivers::RobotDriver& robot) {
  try {
    robot.stop();
  } catch (const std::exception&) {
    // A faulted arm is already stopped; a halt path has nobody to report to.
  }
}

const char* stepStatusName(StepStatus s) {
  switch (s) {
    case StepStatus::Running:
      return "running";
    case StepStatus::Success:
      return "success";
    case StepStatus::Failure:
      return "failure";
  }
  return "?";
}

const char* controlModeName(ControlMode m) {
  return m == ControlMode::Velocity ? "velocity" : "waypoint";
}

std::optional<ControlMode> parseControlMode(std::string_view n) {
  if (n == "velocity") return ControlMode::Velocity;
  if (n == "waypoint") return ControlMode::Waypoint;
  return std::nullopt;
}

std::optional<MotorAxis> parseMotorAxis(std::string_view n) {
  if (n == "vx") return MotorAxis::Vx;
  if (n == "vy") return MotorAxis::Vy;
  if (n == "vz") return MotorAxis::Vz;
  if (n == "wx") return MotorAxis::Wx;
  if (n == "wy") return MotorAxis::Wy;
  if (n == "wz") return MotorAxis::Wz;
  return std::nullopt;
}

const char* motorAxisName(MotorAxis a) {
  switch (a) {
    case MotorAxis::Vx:
      return "vx";
    case MotorAxis::Vy:
      return "vy";
    case MotorAxis::Vz:
      return "vz";
    case MotorAxis::Wx:
      return "wx";
    case MotorAxis::Wy:
      return "wy";
    case MotorAxis::Wz:
      return "wz";
  }
  return "?";
}

namespace {
bool isLinear(MotorAxis a) {
  return a == MotorAxis::Vx || a == MotorAxis::Vy || a == MotorAxis::Vz;
}
int component(MotorAxis a) { return static_cast<int>(a); }  // index into (v; w)

/// Resolves an operand to its pixels through perception; empty when a feature is missing.
std::vector<Point2> resolve(const Operand& o, const perception::Perception& p) {
  if (!o.feature) return o.pixels;
  if (o.isLine) {
    const auto l = p.line(*o.feature);
    if (!l) return {};
    return {l->a, l->b};
  }
  const auto pt = p.point(*o.feature);
  if (!pt) return {};
  return {*pt};
}
}  // namespace

struct UibvsController::Impl {
  drivers::RobotDriver& robot;
  drivers::Camera& camera;
  drivers::Clock& clock;
  perception::Perception& perception;
  ControllerOptions options;

  enum class Phase { Idle, Explore, Servo, Done };
  Phase phase = Phase::Idle;
  std::vector<ConstraintSpec> constraints;
  int rows = 0;
  BroydenJacobian jacobian;
  bool reuse = false;
  bool jacobianValid = false;
  size_t exploreAxis = 0;
  Eigen::VectorXd ePrev;
  Eigen::Isometry3d posePrev = Eigen::Isometry3d::Identity();
  double startTime = 0, nextStepTime = 0;
  long lastSequence = -1;
  int converged = 0, diverging = 0, missing = 0;
  double bestNorm = 1e18;
  ControlReport report;
  std::string missingWhat;
  std::string missingObject;  ///< object of the missing feature ("" for fixed pixels)
  std::string searchTarget;   ///< an object of the constraints not in view
  Eigen::Isometry3d searchOrigin = Eigen::Isometry3d::Identity();
  int blocked = 0;
  Eigen::VectorXd accepted;  ///< the last error taken as real, and the pose it was seen at
  Eigen::Isometry3d acceptedPose = Eigen::Isometry3d::Identity();
  bool haveAccepted = false;
  int outliers = 0;  ///< consecutive frames rejected as outliers
  /// Velocity mode: the last commanded twist (tool frame) and when; zero after a stop.
  Eigen::Matrix<double, 6, 1> lastTwist = Eigen::Matrix<double, 6, 1>::Zero();
  double lastTwistTime = 0;
  std::vector<int> keptRows;  ///< rows the step uses (all but the pruned duplicates)
  /// Operand pixels of each constraint in the last evaluated frame (for snapshots).
  std::vector<std::pair<std::vector<Point2>, std::vector<Point2>>> operands;

  Impl(drivers::RobotDriver& r, drivers::Camera& c, drivers::Clock& k, perception::Perception& p,
       ControllerOptions o)
      : robot(r), camera(c), clock(k), perception(p), options(std::move(o)) {}

  std::optional<Eigen::VectorXd> evaluate() {
    Eigen::VectorXd e(rows);
    int r = 0;
    operands.clear();
    for (const ConstraintSpec& c : constraints) {
      const auto a = resolve(c.first, perception), b = resolve(c.second, perception);
      operands.emplace_back(a, b);
      if (a.empty() || b.empty()) {
        const Operand& o = a.empty() ? c.first : c.second;
        missingWhat = o.describe();
        missingObject = o.feature ? o.feature->object : "";
        return std::nullopt;
      }
      switch (c.type) {
        case ConstraintType::PointToPoint: {
          const auto v = pointToPointError(a[0], b[0]);
          e[r++] = c.weight * v[0];
          e[r++] = c.weight * v[1];
          break;
        }
        case ConstraintType::PointToLine:
          e[r++] = c.weight * pointToLineError(a[0], b[0], b[1]);
          break;
        case ConstraintType::LineToLine: {
          const auto v = lineToLineError(a[0], a[1], b[0], b[1]);
          e[r++] = c.weight * v[0];
          e[r++] = c.weight * v[1];
          break;
        }
        case ConstraintType::Parallel:
          e[r++] = c.weight * parallelError(a[0], a[1], b[0], b[1]);
          break;
      }
    }
    return e;
  }

  /// A fresh frame through perception; waits (on the clock) a little for one when needed.
  bool perceiveFresh(bool wait) {
    drivers::Frame f = camera.grab();
    for (int i = 0; wait && f.sequence == lastSequence && i < 20; ++i) {
      clock.sleepFor(0.01);
      f = camera.grab();
    }
    if (f.sequence == lastSequence) return false;
    lastSequence = f.sequence;
    perception.update(f);
    return true;
  }

  Eigen::Isometry3d toolPose() { return drivers::toIsometry(robot.toolPose()); }

  /// The motion between two tool poses on the controller's axes (tool frame of `from`).
  Eigen::VectorXd motorDelta(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) const {
    const Eigen::Isometry3d rel = from.inverse() * to;
    const Eigen::AngleAxisd aa(rel.linear());
    Eigen::Matrix<double, 6, 1> six;
    six.head<3>() = rel.translation();
    six.tail<3>() = aa.axis() * aa.angle();
    Eigen::VectorXd dq(options.axes.size());
    for (size_t i = 0; i < options.axes.size(); ++i) dq[i] = six[component(options.axes[i])];
    return dq;
  }

  /// True when every object the constraints refer to is segmented in this frame (not only
  /// predicted) and mostly in view; otherwise `searchTarget` names one that is not.
  bool allInView() {
    searchTarget.clear();
    for (const ConstraintSpec& c : constraints)
      for (const Operand* o : {&c.first, &c.second})
        if (o->feature && o->feature->object != perception::kGripper &&
            (perception.state(o->feature->object) != perception::TrackState::Tracked ||
             perception.mostlyOutOfView(o->feature->object))) {
          searchTarget = o->feature->object;
          return false;
        }
    return true;
  }

  /// The k-th search pose: sweeps about the tool axis at the origin's height, then further back.
  Eigen::Isometry3d searchPose(int k) const {
    // Level 0 (the origin's height): angle steps +1, -1, +2, -2, +3, -3; each further level
    // backs off by searchStep and sweeps 0, +1, -1, ... again.
    const int level = k < 6 ? 0 : 1 + (k - 6) / 7;
    const int i = k < 6 ? k + 1 : (k - 6) % 7;
    const int n = (i + 1) / 2;
    const double angle = (i == 0 ? 0 : (i % 2 ? 1 : -1) * n) * options.searchAngle;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(0, 0, -options.searchStep * level);
    t.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return searchOrigin * t;
  }

  drivers::Pose motorPose(const Eigen::VectorXd& dq) const {
    Eigen::Matrix<double, 6, 1> six = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < options.axes.size(); ++i) six[component(options.axes[i])] = dq[i];
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = six.head<3>();
    const double angle = six.tail<3>().norm();
    if (angle > 1e-12)
      t.linear() = Eigen::AngleAxisd(angle, six.tail<3>() / angle).toRotationMatrix();
    return drivers::toPose(t);
  }

  /// Scales a motor vector as a whole so no linear or angular axis exceeds its cap.
  Eigen::VectorXd capped(Eigen::VectorXd v, double linCap, double angCap) const {
    double s = 1.0;
    for (size_t i = 0; i < options.axes.size(); ++i) {
      const double cap = isLinear(options.axes[i]) ? linCap : angCap;
      if (std::abs(v[i]) > cap) s = std::min(s, cap / std::abs(v[i]));
    }
    return v * s;
  }

  /// Motor vectors are kept in units of one exploratory motion per axis, so the Broyden
  /// update and the damping treat metres and radians alike.
  Eigen::VectorXd scale() const {
    Eigen::VectorXd s(options.axes.size());
    for (size_t i = 0; i < options.axes.size(); ++i)
      s[i] = isLinear(options.axes[i]) ? options.exploreLinear : options.exploreAngular;
    return s;
  }

  /// The twist `want` within the acceleration caps from the last commanded one: the change is
  /// scaled as a whole so that neither its linear nor its angular part exceeds cap * dt.
  Eigen::Matrix<double, 6, 1> accelerationLimited(const Eigen::Matrix<double, 6, 1>& want) {
    const double now = clock.now();
    // From rest (after exploring, a stop or a skipped frame's stop) the ramp starts now.
    const double dt = lastTwist.isZero()
                          ? 1.0 / options.rate
                          : std::clamp(now - lastTwistTime, 1e-3, 2.0 / options.rate);
    lastTwistTime = now;
    const Eigen::Matrix<double, 6, 1> dv = want - lastTwist;
    double s = 1.0;
    const double lin = dv.head<3>().norm(), ang = dv.tail<3>().norm();
    if (lin > options.maxLinearAcceleration * dt)
      s = std::min(s, options.maxLinearAcceleration * dt / lin);
    if (ang > options.maxAngularAcceleration * dt)
      s = std::min(s, options.maxAngularAcceleration * dt / ang);
    lastTwist += s * dv;
    return lastTwist;
  }

  StepStatus finish(StepStatus s, std::string why) {
    stopQuietly(robot);
    lastTwist.setZero();
    phase = Phase::Done;
    report.status = s;
    report.reason = std::move(why);
    report.elapsed = clock.now() - startTime;
    return s;
  }

  StepStatus onMissing(bool stopArm) {
    ++missing;
    if (stopArm) {
      robot.stop();
      lastTwist.setZero();
    }
    if (missing > options.lostFrames)
      return finish(StepStatus::Failure, "lost feature " + missingWhat);
    return StepStatus::Running;
  }

  /// True when `e` departs from what the Jacobian predicts for the motion since the last
  /// accepted frame by more than `outlierPixels`: a single frame whose feature estimate jumps
  /// (an ellipse fitted to a briefly occluded outline) should neither move the arm nor corrupt
  /// the Broyden estimate. Two such frames in a row are taken as real.
  bool outlier(const Eigen::VectorXd& e, const Eigen::Isometry3d& pose) {
    if (!haveAccepted || outliers >= 2) return false;
    const Eigen::VectorXd dq = motorDelta(acceptedPose, pose).cwiseQuotient(scale());
    const Eigen::VectorXd change = jacobian.matrix() * dq;
    // The estimate is rough: allow half the predicted change on top of the fixed margin.
    return (e - accepted - change).cwiseAbs().maxCoeff() >
           options.outlierPixels + 0.5 * change.cwiseAbs().maxCoeff();
  }

  /// Row pruning (ControllerOptions::duplicateRowCosine) and the rank of the explored
  /// Jacobian, in motor units: decided once per run, when exploration ends. A row duplicates
  /// a kept one when their Jacobian rows are parallel AND their errors agree as the rows do
  /// (the same motion zeroes both): two parallel rows with unrelated errors are a conflict
  /// the least-squares step has to weigh, not redundancy.
  void pruneRows(const Eigen::VectorXd& e) {
    const Eigen::MatrixXd& j = jacobian.matrix();
    keptRows.clear();
    report.prunedRows.clear();
    for (int r = 0; r < j.rows(); ++r) {
      const double n = j.row(r).norm();
      bool duplicate = false;
      for (int k : keptRows) {
        const double nk = j.row(k).norm();
        if (n < 1e-9 || nk < 1e-9) continue;
        const double cosine = j.row(r).dot(j.row(k)) / (n * nk);
        if (std::abs(cosine) <= options.duplicateRowCosine) continue;
        // Row r predicted from row k: e_r = (n / nk) sign(cos) e_k for a duplicate.
        const double predicted = (cosine > 0 ? 1 : -1) * n / nk * e[k];
        const double slack =
            0.25 * std::max(std::abs(e[r]), std::abs(predicted)) + 2 * options.tolerance;
        if (std::abs(e[r] - predicted) <= slack) duplicate = true;
      }
      if (duplicate)
        report.prunedRows.push_back(r);
      else
        keptRows.push_back(r);
    }
    const Eigen::MatrixXd kept = rowsOf(j);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(kept);
    const Eigen::VectorXd sv = svd.singularValues();
    report.singularValues.assign(sv.data(), sv.data() + sv.size());
    report.rank = 0;
    for (int i = 0; i < sv.size(); ++i)
      if (sv[i] > 1e-3 * sv[0]) ++report.rank;
  }

  Eigen::MatrixXd rowsOf(const Eigen::MatrixXd& m) const {
    Eigen::MatrixXd out(static_cast<int>(keptRows.size()), m.cols());
    for (std::size_t i = 0; i < keptRows.size(); ++i)
      out.row(static_cast<int>(i)) = m.row(keptRows[i]);
    return out;
  }

  Eigen::VectorXd rowsOf(const Eigen::VectorXd& v) const {
    Eigen::VectorXd out(static_cast<int>(keptRows.size()));
    for (std::size_t i = 0; i < keptRows.size(); ++i) out[static_cast<int>(i)] = v[keptRows[i]];
    return out;
  }

  /// The motor step for error `e` on the kept rows.
  Eigen::VectorXd motorStep(const Eigen::VectorXd& e, double gain) const {
    if (report.prunedRows.empty()) return jacobian.step(e, gain, options.damping);
    BroydenJacobian kept;
    kept.set(rowsOf(jacobian.matrix()));
    return kept.step(rowsOf(e), gain, options.damping);
  }

  StepStatus explore();
  StepStatus servo();
};

StepStatus UibvsController::Impl::explore() {
  if (!perceiveFresh(true)) return StepStatus::Running;
  auto e = evaluate();
  const bool inView = allInView();
  if (exploreAxis == 0 && (!e || !inView)) {
    // Nothing explored yet and an object (not the gripper) is out of sight: look for it.
    if (!searchTarget.empty() && report.searchMoves < options.maxSearchMoves) {
      if (report.searchMoves == 0) searchOrigin = toolPose();
      robot.moveToPose(drivers::toPose(searchPose(report.searchMoves)));
      ++report.searchMoves;
      missing = 0;
      return StepStatus::Running;
    }
    if (e) return onMissing(false);
    return onMissing(false);
  }
  missing = 0;
  const Eigen::Isometry3d pose = toolPose();
  if (exploreAxis > 0) {
    // The previous exploratory move on axis exploreAxis-1 is complete: its column.
    const Eigen::VectorXd dq = motorDelta(posePrev, pose).cwiseQuotient(scale());
    const size_t k = exploreAxis - 1;
    if (std::abs(dq[k]) > 1e-3) jacobian.setColumn(static_cast<int>(k), (*e - ePrev) / dq[k]);
  }
  ePrev = *e;
  posePrev = pose;
  // The error of this frame for the report (and GET /robot/servo) while exploring too.
  report.error.assign(e->data(), e->data() + e->size());
  report.errorNorm = e->norm();
  if (exploreAxis == options.axes.size()) {
    phase = Phase::Servo;
    jacobianValid = true;
    pruneRows(*e);
    nextStepTime = clock.now();
    return StepStatus::Running;
  }
  Eigen::VectorXd move = Eigen::VectorXd::Zero(options.axes.size());
  move[exploreAxis] =
      isLinear(options.axes[exploreAxis]) ? options.exploreLinear : options.exploreAngular;
  robot.moveRelative(motorPose(move), drivers::ReferenceFrame::Tool);
  ++report.explorationMoves;
  ++exploreAxis;
  return StepStatus::Running;
}

StepStatus UibvsController::Impl::servo() {
  const bool velocity = options.mode == ControlMode::Velocity;
  if (velocity && clock.now() + 1e-9 < nextStepTime) return StepStatus::Running;
  if (!perceiveFresh(!velocity)) return StepStatus::Running;
  auto e = evaluate();
  if (!e) return onMissing(velocity);
  missing = 0;
  ++report.steps;
  const Eigen::Isometry3d pose = toolPose();
  if (outlier(*e, pose)) {
    ++outliers;
    ++report.outlierFrames;
    return StepStatus::Running;  // the previous command stands
  }
  outliers = 0;
  accepted = *e;
  acceptedPose = pose;
  haveAccepted = true;
  // Broyden over a baseline long enough to rise above feature noise: the reference moves on
  // once the arm has moved by half an exploratory motion since it was taken.
  const Eigen::VectorXd dq = motorDelta(posePrev, pose).cwiseQuotient(scale());
  if (dq.norm() >= jacobian.minDq) {
    if (jacobian.update(dq, *e - ePrev)) ++report.broydenUpdates;
    ePrev = *e;
    posePrev = pose;
  }
  report.error.assign(e->data(), e->data() + e->size());
  report.errorNorm = e->norm();
  report.elapsed = clock.now() - startTime;

  bool within = true;
  int r = 0;
  for (const ConstraintSpec& c : constraints) {
    const double tol = c.tolerance > 0 ? c.tolerance : options.tolerance;
    for (int i = 0; i < constraintRows(c.type); ++i, ++r)
      if (std::abs((*e)[r]) > tol) within = false;
  }
  converged = within ? converged + 1 : 0;
  const int needed = velocity ? options.convergedFrames : std::max(1, options.convergedFrames / 2);
  if (converged >= needed) return finish(StepStatus::Success, "converged");

  bestNorm = std::min(bestNorm, report.errorNorm);
  const bool worse = report.errorNorm > options.divergenceFactor * bestNorm &&
                     report.errorNorm > 5 * options.tolerance;
  diverging = worse ? diverging + 1 : 0;
  if (diverging > options.divergenceFrames) return finish(StepStatus::Failure, "diverging");
  if (report.elapsed > options.timeout) return finish(StepStatus::Failure, "timed out");

  if (velocity) {
    const Eigen::VectorXd v = capped(motorStep(*e, options.velocityGain).cwiseProduct(scale()),
                                     options.maxLinearSpeed, options.maxAngularSpeed);
    Eigen::Matrix<double, 6, 1> six = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < options.axes.size(); ++i) six[component(options.axes[i])] = v[i];
    six = accelerationLimited(six);
    robot.sendTwist(drivers::toTwist(six), drivers::ReferenceFrame::Tool);
    nextStepTime = std::max(nextStepTime + 1.0 / options.rate, clock.now());
  } else {
    const Eigen::VectorXd d = capped(motorStep(*e, options.waypointGain).cwiseProduct(scale()),
                                     options.maxLinearStep, options.maxAngularStep);
    try {
      robot.moveRelative(motorPose(d), drivers::ReferenceFrame::Tool);
      blocked = 0;
    } catch (const drivers::DriverError& err) {
      // At the edge of the workspace the move ends short of its target: keep what was gained
      // and servo on from the next image, unless the arm is stuck.
      if (err.fault() != drivers::Fault::Unreachable && err.fault() != drivers::Fault::Timeout)
        throw;
      ++report.blockedMoves;
      if (++blocked > options.maxBlockedMoves)
        return finish(StepStatus::Failure, std::string("driver: ") + err.what());
    }
  }
  return StepStatus::Running;
}

UibvsController::UibvsController(drivers::RobotDriver& robot, drivers::Camera& camera,
                                 drivers::Clock& clock, perception::Perception& perception,
                                 ControllerOptions options)
    : impl_(std::make_unique<Impl>(robot, camera, clock, perception, std::move(options))) {}

UibvsController::~UibvsController() = default;

void UibvsController::start(std::vector<ConstraintSpec> constraints) {
  Impl& m = *impl_;
  int rows = 0;
  for (const auto& c : constraints) {
    c.validate();
    rows += constraintRows(c.type);
  }
  const int cols = static_cast<int>(m.options.axes.size());
  const bool keep = m.reuse && m.jacobianValid && m.jacobian.matrix().rows() == rows &&
                    m.jacobian.matrix().cols() == cols;
  m.constraints = std::move(constraints);
  m.rows = rows;
  if (!keep) {
    m.jacobian.resize(rows, cols);
    m.jacobianValid = false;
  }
  m.jacobian.alpha = m.options.broydenAlpha;
  m.jacobian.minDq = 0.5;  // half an exploratory motion (motor units, see Impl::scale)
  m.jacobian.minDe = 2.0;  // px: above the features' frame-to-frame noise
  m.report = ControlReport();
  m.startTime = m.clock.now();
  m.nextStepTime = m.startTime;
  m.exploreAxis = 0;
  m.converged = m.diverging = m.missing = m.blocked = m.outliers = 0;
  m.haveAccepted = false;
  m.lastTwist.setZero();
  m.lastTwistTime = m.startTime;
  m.bestNorm = 1e18;
  m.keptRows.clear();
  for (int r = 0; r < rows; ++r) m.keptRows.push_back(r);
  m.posePrev = m.toolPose();
  m.phase = keep ? Impl::Phase::Servo : Impl::Phase::Explore;
  if (keep) {
    // Seed the previous error so the first Broyden update has a reference.
    m.perceiveFresh(true);
    if (auto e = m.evaluate()) {
      m.ePrev = *e;
      m.pruneRows(*e);
    } else {
      m.phase = Impl::Phase::Explore;
      m.jacobian.resize(rows, cols);
    }
  }
  if (rows == 0) m.finish(StepStatus::Success, "no constraints");
}

StepStatus UibvsController::step() {
  Impl& m = *impl_;
  if (m.phase == Impl::Phase::Done) return m.report.status;
  if (m.phase == Impl::Phase::Idle) return m.finish(StepStatus::Failure, "not started");
  try {
    if (m.clock.now() - m.startTime > m.options.timeout)
      return m.finish(StepStatus::Failure, "timed out");
    return m.phase == Impl::Phase::Explore ? m.explore() : m.servo();
  } catch (const drivers::DriverError& e) {
    return m.finish(StepStatus::Failure, std::string("driver: ") + e.what());
  }
}

void UibvsController::halt() {
  Impl& m = *impl_;
  if (m.phase == Impl::Phase::Done) return;
  m.finish(StepStatus::Failure, "halted");
}

StepStatus UibvsController::run() {
  Impl& m = *impl_;
  while (true) {
    const StepStatus s = step();
    if (s != StepStatus::Running) return s;
    if (m.options.mode == ControlMode::Velocity || m.phase == Impl::Phase::Explore)
      m.clock.sleepFor(m.phase == Impl::Phase::Servo ? 1.0 / m.options.rate : 0.0);
  }
}

const ControlReport& UibvsController::report() const { return impl_->report; }
const ControllerOptions& UibvsController::options() const { return impl_->options; }

std::vector<double> UibvsController::currentError() const {
  auto e = impl_->evaluate();
  if (!e) return {};
  return {e->data(), e->data() + e->size()};
}

std::vector<double> UibvsController::jacobian() const {
  const Eigen::MatrixXd j = impl_->jacobian.matrix() * impl_->scale().cwiseInverse().asDiagonal();
  std::vector<double> out;
  for (int r = 0; r < j.rows(); ++r)
    for (int c = 0; c < j.cols(); ++c) out.push_back(j(r, c));
  return out;
}

void UibvsController::setReuseJacobian(bool reuse) { impl_->reuse = reuse; }

ServoSnapshot UibvsController::snapshot() const {
  const Impl& m = *impl_;
  ServoSnapshot s;
  switch (m.phase) {
    case Impl::Phase::Idle:
      s.phase = "idle";
      break;
    case Impl::Phase::Explore:
      s.phase = "explore";
      break;
    case Impl::Phase::Servo:
      s.phase = "servo";
      break;
    case Impl::Phase::Done:
      s.phase = "done";
      break;
  }
  s.axes = m.options.axes;
  s.constraints = m.constraints;
  s.operands = m.operands;
  s.error = m.report.error;
  s.errorNorm = m.report.errorNorm;
  s.jacobian = jacobian();
  s.rows = static_cast<int>(m.jacobian.matrix().rows());
  s.cols = static_cast<int>(m.jacobian.matrix().cols());
  s.singularValues = m.report.singularValues;
  s.rank = m.report.rank;
  s.prunedRows = m.report.prunedRows;
  return s;
}

}  // namespace rkg::executor::control
