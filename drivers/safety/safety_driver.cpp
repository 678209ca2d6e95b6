// SPDX-License-Identifier: MIT
// The safety envelope around a RobotDriver: caps and ramps, the workspace box, the watchdog,
// joint-limit margins and hits, and the emergency stop.
#include "drivers/safety/safety_driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drivers/pose_eigen.h"

namespace rkg::drivers::safety {

namespace {

constexpr double kStoppedSpeed = 1e-3;  // rad/s: under this on every joint the arm is at rest

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

/// Scales `v[from, from + n)` so its largest magnitude (or its norm) is at most `cap`.
bool capPart(std::vector<double>& v, std::size_t from, std::size_t n, double cap, bool norm) {
  if (cap <= 0) return false;
  double size = 0;
  for (std::size_t i = from; i < from + n; ++i)
    size = norm ? size + v[i] * v[i] : std::max(size, std::abs(v[i]));
  if (norm) size = std::sqrt(size);
  if (size <= cap) return false;
  for (std::size_t i = from; i < from + n; ++i) v[i] *= cap / size;
  return true;
}

}  // namespace

bool WorkspaceBox::contains(const std::array<double, 3>& p) const {
  for (int k = 0; k < 3; ++k)
    if (p[k] < min[k] || p[k] > max[k]) return false;
  return true;
}

SafetyLimits SafetyLimits::gen3() {
  SafetyLimits l;
  constexpr double kDeg = M_PI / 180.0;
  l.joints.resize(7);
  for (auto [joint, limit] : {std::pair{1, 128.9}, std::pair{3, 147.8}, std::pair{5, 120.3}})
    l.joints[joint] = JointRange{false, -limit * kDeg, limit * kDeg};
  return l;
}

SafetyDriver::SafetyDriver(RobotDriver& inner, Clock& clock, SafetyLimits limits,
                           bool stopImmediately)
    : inner_(inner), clock_(clock), limits_(std::move(limits)), stopImmediately_(stopImmediately) {}

void SafetyDriver::requestEmergencyStop() {
  releaseRequested_ = false;
  estopRequested_ = true;
  if (stopImmediately_) {
    const std::lock_guard lock(immediateMutex_);
    inner_.emergencyStop();
  }
}

void SafetyDriver::requestRelease() {
  estopRequested_ = false;
  releaseRequested_ = true;
}

void SafetyDriver::applyRequests() {
  if (releaseRequested_.exchange(false) && !estopRequested_ && estopApplied_) {
    estopApplied_ = false;
    if (fault_ == Fault::EmergencyStop) {
      fault_ = Fault::None;
      faultWhy_.clear();
    }
    const std::lock_guard lock(immediateMutex_);
    inner_.clearFaults();
  }
  if (estopRequested_ && !estopApplied_) {
    estopApplied_ = true;
    {
      const std::lock_guard lock(immediateMutex_);
      inner_.emergencyStop();
    }
    active_ = Active::None;
    fault_ = Fault::EmergencyStop;
    faultWhy_ = "emergency stop";
    stats_.estopAt = clock_.now();
    stats_.stoppedAt = -1;
    noteStopped(stats_.estopAt);
  }
}

void SafetyDriver::require(const char* command) {
  applyRequests();
  if (fault_ != Fault::None) throw DriverError(fault_, std::string(command) + ": " + faultWhy_);
}

void SafetyDriver::latch(Fault f, std::string why) {
  fault_ = f;
  faultWhy_ = std::move(why);
  active_ = Active::None;
  // The wrapped driver's own stop latch makes a blocking move in progress end at once.
  inner_.emergencyStop();
}

void SafetyDriver::injectFault(Fault f, std::string why) {
  const std::lock_guard lock(mutex_);
  latch(f, std::move(why));
}

Fault SafetyDriver::fault() const {
  const std::lock_guard lock(mutex_);
  return faultLocked();
}

Fault SafetyDriver::faultLocked() const {
  if (fault_ != Fault::None) return fault_;
  if (estopRequested_) return Fault::EmergencyStop;
  return inner_.fault();
}

void SafetyDriver::clearFaults() {
  const std::lock_guard lock(mutex_);
  applyRequests();
  if (estopRequested_) return;  // only requestRelease() releases an emergency stop
  fault_ = Fault::None;
  faultWhy_.clear();
  inner_.clearFaults();
}

void SafetyDriver::stopInner() {
  active_ = Active::None;
  std::fill(target_.begin(), target_.end(), 0.0);
  std::fill(sent_.begin(), sent_.end(), 0.0);
  inner_.stop();
}

void SafetyDriver::stop() {
  const std::lock_guard lock(mutex_);
  applyRequests();
  stopInner();
}

void SafetyDriver::emergencyStop() {
  requestEmergencyStop();
  const std::lock_guard lock(mutex_);
  applyRequests();
}

void SafetyDriver::sendJointVelocities(std::span<const double> velocities) {
  const std::lock_guard lock(mutex_);
  require("sendJointVelocities");
  const std::size_t n = static_cast<std::size_t>(dof());
  if (velocities.size() != n)
    throw DriverError(Fault::InvalidCommand,
                      "sendJointVelocities: expected " + std::to_string(n) + " speeds");
  std::vector<double> v(velocities.begin(), velocities.end());
  for (double x : v)
    if (!std::isfinite(x)) throw DriverError(Fault::InvalidCommand, "non-finite joint speed");
  if (!limits_.joints.empty()) {
    const JointState s = inner_.jointState();
    for (std::size_t i = 0; i < n && i < limits_.joints.size(); ++i) {
      const JointRange& r = limits_.joints[i];
      if (r.continuous) continue;
      if ((v[i] > 0 && s.position[i] >= r.upper - limits_.jointMargin) ||
          (v[i] < 0 && s.position[i] <= r.lower + limits_.jointMargin))
        v[i] = 0;
    }
  }
  if (capPart(v, 0, n, limits_.maxJointSpeed, false)) ++stats_.cappedCommands;
  const double now = clock_.now();
  if (active_ != Active::Joints) {
    sent_ = inner_.jointState().velocity;
    sent_.resize(n, 0.0);
    rampTime_ = now;
  }
  active_ = Active::Joints;
  target_ = std::move(v);
  commandTime_ = now;
  expired_ = false;
  ramp(now);
}

void SafetyDriver::sendTwist(const Twist& twist, ReferenceFrame frame) {
  const std::lock_guard lock(mutex_);
  require("sendTwist");
  std::vector<double> v{twist.linear[0],  twist.linear[1],  twist.linear[2],
                        twist.angular[0], twist.angular[1], twist.angular[2]};
  for (double x : v)
    if (!std::isfinite(x)) throw DriverError(Fault::InvalidCommand, "non-finite twist");
  const bool a = capPart(v, 0, 3, limits_.maxLinearSpeed, true);
  const bool b = capPart(v, 3, 3, limits_.maxAngularSpeed, true);
  if (a || b) ++stats_.cappedCommands;
  const double now = clock_.now();
  if (active_ != Active::Twist || frame != frame_) {
    sent_.assign(6, 0.0);
    rampTime_ = now;
  }
  active_ = Active::Twist;
  frame_ = frame;
  target_ = std::move(v);
  commandTime_ = now;
  expired_ = false;
  ramp(now);
}

void SafetyDriver::ramp(double now) {
  const double dt = std::max(0.0, now - rampTime_);
  rampTime_ = now;
  if (active_ == Active::Joints && !limits_.joints.empty()) {
    // Brake in time: a joint whose stopping distance reaches into its margin gets a zero
    // target, so the ramp (not the limit) stops it.
    const double a = limits_.maxJointAcceleration > 0 ? limits_.maxJointAcceleration : 8.0;
    const std::vector<double> q = inner_.jointState().position;
    for (std::size_t i = 0; i < sent_.size() && i < limits_.joints.size(); ++i) {
      const JointRange& r = limits_.joints[i];
      if (r.continuous) continue;
      const double v = target_[i] != 0 ? (std::abs(sent_[i]) > 0 ? sent_[i] : target_[i]) : 0;
      const double reach = q[i] + v * (std::abs(v) / (2 * a) + 2 * dt);
      if ((v > 0 && reach >= r.upper - limits_.jointMargin) ||
          (v < 0 && reach <= r.lower + limits_.jointMargin))
        target_[i] = 0;
    }
  }
  std::vector<double> delta(target_.size());
  for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = target_[i] - sent_[i];
  if (active_ == Active::Joints) {
    capPart(delta, 0, delta.size(),
            limits_.maxJointAcceleration > 0 ? limits_.maxJointAcceleration * dt : 0, false);
  } else {
    capPart(delta, 0, 3, limits_.maxLinearAcceleration > 0 ? limits_.maxLinearAcceleration * dt : 0,
            true);
    capPart(delta, 3, 3,
            limits_.maxAngularAcceleration > 0 ? limits_.maxAngularAcceleration * dt : 0, true);
  }
  // A zero cap (disabled acceleration limit) leaves delta as it was: the command at once.
  for (std::size_t i = 0; i < delta.size(); ++i) sent_[i] += delta[i];
  if (active_ == Active::Joints) {
    inner_.sendJointVelocities(sent_);
    return;
  }
  // The workspace box: no linear motion (base frame) that leaves it within the watchdog period.
  Eigen::Vector3d lin(sent_[0], sent_[1], sent_[2]);
  const Eigen::Isometry3d pose = toIsometry(inner_.toolPose());
  if (frame_ == ReferenceFrame::Tool) lin = pose.linear() * lin;
  const double horizon = limits_.watchdog > 0 ? limits_.watchdog : 0.1;
  bool clipped = false;
  for (int k = 0; k < 3; ++k) {
    const double p = pose.translation()[k];
    const double next = p + lin[k] * horizon;
    if (lin[k] > 0 && next > limits_.workspace.max[k]) {
      lin[k] = std::max(0.0, (limits_.workspace.max[k] - p) / horizon);
      clipped = true;
    } else if (lin[k] < 0 && next < limits_.workspace.min[k]) {
      lin[k] = std::min(0.0, (limits_.workspace.min[k] - p) / horizon);
      clipped = true;
    }
  }
  if (clipped) {
    ++stats_.clippedCommands;
    if (frame_ == ReferenceFrame::Tool) lin = pose.linear().transpose() * lin;
    for (int k = 0; k < 3; ++k) sent_[k] = lin[k];
  }
  inner_.sendTwist(Twist{{sent_[0], sent_[1], sent_[2]}, {sent_[3], sent_[4], sent_[5]}}, frame_);
}

void SafetyDriver::checkJointHit() {
  if (limits_.joints.empty() || limits_.jointHit <= 0) return;
  const JointState s = inner_.jointState();
  for (std::size_t i = 0; i < s.position.size() && i < limits_.joints.size(); ++i) {
    const JointRange& r = limits_.joints[i];
    if (r.continuous) continue;
    const double q = s.position[i];
    if (q >= r.upper - limits_.jointHit || q <= r.lower + limits_.jointHit) {
      latch(Fault::JointLimit, format("joint %.0f hit its position limit (%.3f rad, range %.3f)",
                                      double(i + 1), q, q > 0 ? r.upper : r.lower));
      return;
    }
  }
}

void SafetyDriver::noteStopped(double now) {
  if (stats_.stoppedAt >= 0) return;
  for (double v : inner_.jointState().velocity)
    if (std::abs(v) >= kStoppedSpeed) return;
  stats_.stoppedAt = now;
}

void SafetyDriver::watch() {
  const std::lock_guard lock(mutex_);
  applyRequests();
  const double now = clock_.now();
  if (estopApplied_) {
    noteStopped(now);
    return;
  }
  if (fault_ != Fault::None) return;
  if (stats_.watchdogAt >= 0 && stats_.restAt < 0) {
    const std::vector<double> v = inner_.jointState().velocity;
    if (std::all_of(v.begin(), v.end(), [](double x) { return std::abs(x) < kStoppedSpeed; }))
      stats_.restAt = now;
  }
  // Blocking moves are the driver's own trajectories, which keep to the limits (the simulators
  // freeze a joint at its limit and go on with the others): only velocity commands, which
  // would push on, are watched for joint-limit hits.
  if (active_ == Active::None) return;
  if (limits_.watchdog > 0 && !expired_ && now - commandTime_ > limits_.watchdog) {
    expired_ = true;
    ++stats_.watchdogTrips;
    stats_.watchdogAt = now;
    stats_.restAt = -1;
    std::fill(target_.begin(), target_.end(), 0.0);
  }
  try {
    ramp(now);
    if (expired_ && std::all_of(sent_.begin(), sent_.end(), [](double x) { return x == 0; }))
      stopInner();
    checkJointHit();
  } catch (const DriverError&) {
    // The wrapped driver faulted on its own: it has stopped; its fault() tells why.
    active_ = Active::None;
  }
}

void SafetyDriver::moveToPose(const Pose& target, const MoveOptions& options) {
  std::unique_lock lock(mutex_);
  require("moveToPose");
  if (!limits_.workspace.contains(target.position)) {
    ++stats_.rejectedMoves;
    throw DriverError(Fault::Unreachable,
                      format("moveToPose: target (%.3f, %.3f, %.3f) m is outside the workspace box",
                             target.position[0], target.position[1], target.position[2]));
  }
  MoveOptions o = options;
  if (limits_.maxLinearSpeed > 0)
    o.maxLinearSpeed = o.maxLinearSpeed > 0 ? std::min(o.maxLinearSpeed, limits_.maxLinearSpeed)
                                            : limits_.maxLinearSpeed;
  if (limits_.maxAngularSpeed > 0)
    o.maxAngularSpeed = o.maxAngularSpeed > 0 ? std::min(o.maxAngularSpeed, limits_.maxAngularSpeed)
                                              : limits_.maxAngularSpeed;
  active_ = Active::None;
  // The move steps the clock, whose steps watch() this layer: unlocked meanwhile.
  lock.unlock();
  try {
    inner_.moveToPose(target, o);
  } catch (const DriverError&) {
    // A stop of the layer's own (joint-limit hit, emergency stop) says why better than the
    // wrapped driver's latch it used to end the move.
    lock.lock();
    if (fault_ != Fault::None) throw DriverError(fault_, "moveToPose: " + faultWhy_);
    throw;
  }
}

void SafetyDriver::moveRelative(const Pose& delta, ReferenceFrame frame,
                                const MoveOptions& options) {
  {
    const std::lock_guard lock(mutex_);
    require("moveRelative");
  }
  moveToPose(toPose(relativeTarget(toIsometry(inner_.toolPose()), toIsometry(delta), frame)),
             options);
}

void SafetyDriver::moveToJoints(std::span<const double> target, const MoveOptions& options) {
  std::unique_lock lock(mutex_);
  require("moveToJoints");
  for (std::size_t i = 0; i < target.size() && i < limits_.joints.size(); ++i) {
    const JointRange& r = limits_.joints[i];
    if (r.continuous) continue;
    if (target[i] > r.upper - limits_.jointMargin || target[i] < r.lower + limits_.jointMargin) {
      ++stats_.rejectedMoves;
      throw DriverError(Fault::JointLimit,
                        format("moveToJoints: joint %.0f target %.3f rad is within the %.3f rad "
                               "margin of its limits",
                               double(i + 1), target[i], limits_.jointMargin));
    }
  }
  active_ = Active::None;
  lock.unlock();
  try {
    inner_.moveToJoints(target, options);
  } catch (const DriverError&) {
    lock.lock();
    if (fault_ != Fault::None) throw DriverError(fault_, "moveToJoints: " + faultWhy_);
    throw;
  }
}

void SafetyDriver::setGripper(double position) {
  std::unique_lock lock(mutex_);
  require("setGripper");
  lock.unlock();
  try {
    inner_.setGripper(position);
  } catch (const DriverError&) {
    lock.lock();
    if (fault_ != Fault::None) throw DriverError(fault_, "setGripper: " + faultWhy_);
    throw;
  }
}

SafetyStatus SafetyDriver::status() const {
  const std::lock_guard lock(mutex_);
  SafetyStatus s = stats_;
  s.estop = estopRequested_ || estopApplied_;
  s.fault = faultLocked();
  s.faultReason = fault_ != Fault::None ? faultWhy_ : std::string();
  s.moving = active_ != Active::None;
  return s;
}

}  // namespace rkg::drivers::safety
