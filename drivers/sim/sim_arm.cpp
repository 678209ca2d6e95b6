// SPDX-License-Identifier: MIT
// Simulated Gen3 arm and gripper, integrated on the virtual clock.
#include "drivers/sim/sim_arm.h"

#include <algorithm>
#include <cmath>

#include "drivers/pose_eigen.h"

namespace rkg::drivers::sim {

namespace {
constexpr double kPoseGain = 4.0;   // 1/s, blocking pose moves
constexpr double kJointGain = 5.0;  // 1/s, blocking joint moves
constexpr double kSettledSpeed = 0.01;

Eigen::Matrix<double, 6, 1> clampTwist(Eigen::Matrix<double, 6, 1> v, double lin, double ang) {
  const double nl = v.head<3>().norm(), na = v.tail<3>().norm();
  if (nl > lin) v.head<3>() *= lin / nl;
  if (na > ang) v.tail<3>() *= ang / na;
  return v;
}
}  // namespace

SimArm::SimArm(SimClock& clock, Scene& scene, const ArmOptions& options)
    : clock_(clock), scene_(scene), options_(options) {
  q_ = Gen3Kinematics::homeJoints();
  qdot_.setZero();
  jointCommand_.setZero();
  twistCommand_.setZero();
  stepperId_ = clock_.addStepper([this](double dt) { step(dt); });
}

SimArm::~SimArm() { clock_.removeStepper(stepperId_); }

Eigen::Isometry3d SimArm::toolIsometry() const {
  const std::lock_guard lock(mutex_);
  return toolLocked();
}

Gen3Kinematics::Vector7 SimArm::joints() const {
  const std::lock_guard lock(mutex_);
  return q_;
}

double SimArm::gripperOpening() const {
  const std::lock_guard lock(mutex_);
  return openingLocked();
}

double SimArm::gripperPosition() {
  const std::lock_guard lock(mutex_);
  return gripper_;
}

std::string SimArm::heldObject() const {
  const std::lock_guard lock(mutex_);
  return held_;
}

Fault SimArm::fault() const {
  const std::lock_guard lock(mutex_);
  return fault_;
}

JointState SimArm::jointState() {
  const std::lock_guard lock(mutex_);
  JointState s;
  s.position.assign(q_.data(), q_.data() + q_.size());
  s.velocity.assign(qdot_.data(), qdot_.data() + qdot_.size());
  s.timestamp = clock_.now();
  return s;
}

Pose SimArm::toolPose() { return toPose(toolIsometry()); }

void SimArm::requireNoFault(const char* command) const {
  if (fault_ != Fault::None)
    throw DriverError(fault_, std::string(command) + ": arm is faulted (" + faultName(fault_) +
                                  (faultWhy_.empty() ? "" : ": " + faultWhy_) + ")");
}

void SimArm::latch(Fault f, const std::string& why) {
  fault_ = f;
  faultWhy_ = why;
  mode_ = Mode::Idle;
  qdot_.setZero();
}

void SimArm::sendJointVelocities(std::span<const double> v) {
  const std::lock_guard lock(mutex_);
  requireNoFault("sendJointVelocities");
  if (static_cast<int>(v.size()) != dof())
    throw DriverError(Fault::InvalidCommand, "sendJointVelocities: expected 7 speeds");
  for (int i = 0; i < dof(); ++i) {
    if (!std::isfinite(v[i])) throw DriverError(Fault::InvalidCommand, "non-finite joint speed");
    jointCommand_[i] = v[i];
  }
  jointCommand_ = Gen3Kinematics::limitSpeeds(jointCommand_);
  mode_ = Mode::JointVelocity;
}

void SimArm::sendTwist(const Twist& twist, ReferenceFrame frame) {
  const std::lock_guard lock(mutex_);
  requireNoFault("sendTwist");
  Eigen::Matrix<double, 6, 1> v = toVector(twist);
  if (!v.allFinite()) throw DriverError(Fault::InvalidCommand, "non-finite twist");
  twistCommand_ = clampTwist(v, options_.maxLinearSpeed, options_.maxAngularSpeed);
  twistFrame_ = frame;
  mode_ = Mode::Twist;
}

void SimArm::runBlocking(std::unique_lock<std::mutex>& lock, double timeout, const char* what) {
  const double limit = clock_.now() + (timeout > 0 ? timeout : options_.moveTimeout);
  targetReached_ = false;
  bestError_ = 1e9;
  bestErrorTime_ = clock_.now();
  while (true) {
    lock.unlock();
    clock_.step();
    lock.lock();
    requireNoFault(what);
    if (targetReached_ && qdot_.cwiseAbs().maxCoeff() < kSettledSpeed) break;
    if (clock_.now() > limit) {
      mode_ = Mode::Idle;
      throw DriverError(Fault::Timeout, std::string(what) + ": target not reached in time");
    }
    if (clock_.now() - bestErrorTime_ > 1.5) {
      mode_ = Mode::Idle;
      throw DriverError(Fault::Unreachable, std::string(what) + ": no progress towards target");
    }
  }
  mode_ = Mode::Idle;
}

void SimArm::moveToPose(const Pose& target, const MoveOptions& o) {
  std::unique_lock lock(mutex_);
  requireNoFault("moveToPose");
  poseTarget_ = toIsometry(target);
  if (!poseTarget_.matrix().allFinite())
    throw DriverError(Fault::InvalidCommand, "non-finite pose");
  linearCap_ = o.maxLinearSpeed > 0 ? std::min(o.maxLinearSpeed, options_.maxLinearSpeed)
                                    : options_.maxLinearSpeed;
  angularCap_ = o.maxAngularSpeed > 0 ? std::min(o.maxAngularSpeed, options_.maxAngularSpeed)
                                      : options_.maxAngularSpeed;
  tolerance_ = o.positionTolerance > 0 ? o.positionTolerance : 3e-4;
  mode_ = Mode::PoseTarget;
  runBlocking(lock, o.timeout, "moveToPose");
}

void SimArm::moveRelative(const Pose& delta, ReferenceFrame frame, const MoveOptions& o) {
  Eigen::Isometry3d tool;
  {
    const std::lock_guard lock(mutex_);
    requireNoFault("moveRelative");
    tool = toolLocked();
  }
  moveToPose(toPose(relativeTarget(tool, toIsometry(delta), frame)), o);
}

void SimArm::moveToJoints(std::span<const double> target, const MoveOptions& o) {
  std::unique_lock lock(mutex_);
  requireNoFault("moveToJoints");
  if (static_cast<int>(target.size()) != dof())
    throw DriverError(Fault::InvalidCommand, "moveToJoints: expected 7 angles");
  for (int i = 0; i < dof(); ++i) jointCommand_[i] = target[i];
  if (!jointCommand_.allFinite() || !Gen3Kinematics::withinLimits(jointCommand_))
    throw DriverError(Fault::InvalidCommand, "moveToJoints: target outside the joint limits");
  tolerance_ = o.positionTolerance > 0 ? o.positionTolerance : 1e-3;
  mode_ = Mode::JointTarget;
  runBlocking(lock, o.timeout, "moveToJoints");
}

void SimArm::setGripper(double position) {
  std::unique_lock lock(mutex_);
  requireNoFault("setGripper");
  if (!std::isfinite(position)) throw DriverError(Fault::InvalidCommand, "non-finite gripper");
  gripperTarget_ = std::clamp(position, 0.0, 1.0);
  gripperMoving_ = true;
  closeStartOpening_ = openingLocked();
  const double limit = clock_.now() + 3.0;
  while (gripperMoving_) {
    lock.unlock();
    clock_.step();
    lock.lock();
    requireNoFault("setGripper");
    if (clock_.now() > limit) throw DriverError(Fault::Timeout, "setGripper: fingers stuck");
  }
}

void SimArm::stop() {
  const std::lock_guard lock(mutex_);
  mode_ = Mode::Idle;
  jointCommand_.setZero();
  twistCommand_.setZero();
}

void SimArm::emergencyStop() {
  const std::lock_guard lock(mutex_);
  latch(Fault::EmergencyStop, "emergency stop");
}

void SimArm::clearFaults() {
  const std::lock_guard lock(mutex_);
  fault_ = Fault::None;
  faultWhy_.clear();
  mode_ = Mode::Idle;
}

void SimArm::resetJoints(const Gen3Kinematics::Vector7& q) {
  const std::lock_guard lock(mutex_);
  q_ = q;
  qdot_.setZero();
  mode_ = Mode::Idle;
  carryHeld();
}

void SimArm::step(double dt) {
  const std::lock_guard lock(mutex_);
  if (fault_ != Fault::None) {
    qdot_.setZero();
    return;
  }
  Gen3Kinematics::Vector7 cmd = Gen3Kinematics::Vector7::Zero();
  switch (mode_) {
    case Mode::Idle:
      break;
    case Mode::JointVelocity:
      cmd = jointCommand_;
      break;
    case Mode::Twist: {
      Eigen::Matrix<double, 6, 1> v = twistCommand_;
      if (twistFrame_ == ReferenceFrame::Tool) {
        const Eigen::Matrix3d r = toolLocked().linear();
        v.head<3>() = r * twistCommand_.head<3>();
        v.tail<3>() = r * twistCommand_.tail<3>();
      }
      cmd = kin_.twistToJointVelocities(q_, v, options_.damping);
      break;
    }
    case Mode::PoseTarget: {
      const Eigen::Matrix<double, 6, 1> e = poseError(toolLocked(), poseTarget_);
      const double ep = e.head<3>().norm(), er = e.tail<3>().norm();
      const double score = ep + 0.1 * er;
      if (score < bestError_ - 1e-5) {
        bestError_ = score;
        bestErrorTime_ = clock_.now();
      }
      if (ep < tolerance_ && er < 5e-3) {
        targetReached_ = true;
        bestErrorTime_ = clock_.now();
        break;
      }
      targetReached_ = false;
      cmd = kin_.twistToJointVelocities(q_, clampTwist(kPoseGain * e, linearCap_, angularCap_),
                                        options_.damping);
      break;
    }
    case Mode::JointTarget: {
      const Gen3Kinematics::Vector7 d = jointCommand_ - q_;
      const double score = d.cwiseAbs().maxCoeff();
      if (score < bestError_ - 1e-5) {
        bestError_ = score;
        bestErrorTime_ = clock_.now();
      }
      if (score < tolerance_) {
        targetReached_ = true;
        bestErrorTime_ = clock_.now();
        break;
      }
      targetReached_ = false;
      cmd = Gen3Kinematics::limitSpeeds(kJointGain * d, 0.8);
      break;
    }
  }
  const double dv = options_.maxAcceleration * dt;
  for (int i = 0; i < dof(); ++i) qdot_[i] += std::clamp(cmd[i] - qdot_[i], -dv, dv);
  q_ += qdot_ * dt;
  for (int i = 0; i < dof(); ++i) {
    const JointLimit& l = Gen3Kinematics::limits()[i];
    if (l.continuous) continue;
    if (q_[i] > l.upper || q_[i] < l.lower) {
      q_[i] = std::clamp(q_[i], l.lower, l.upper);
      qdot_[i] = 0;
    }
  }
  checkCollision();
  stepGripper(dt);
  carryHeld();
}

void SimArm::checkCollision() {
  const Eigen::Isometry3d tool = toolLocked();
  const double half = openingLocked() / 2 + gripperGeometry_.fingerThickness;
  for (double x : {-half, half})
    for (double y : {-gripperGeometry_.padHalfWidth, gripperGeometry_.padHalfWidth}) {
      const Eigen::Vector3d tip = tool * Eigen::Vector3d(x, y, gripperGeometry_.padHalfLength);
      const bool overTable =
          std::abs(tip.x() - scene_.tableCenter.x()) < scene_.tableSize.x() / 2 &&
          std::abs(tip.y() - scene_.tableCenter.y()) < scene_.tableSize.y() / 2;
      if (overTable && tip.z() < options_.tableClearance) {
        latch(Fault::Collision, "finger tip hit the table");
        return;
      }
    }
}

void SimArm::stepGripper(double dt) {
  if (!gripperMoving_) return;
  const double rate = gripperGeometry_.speed / gripperGeometry_.stroke;  // position units / s
  const double dir = gripperTarget_ > gripper_ ? 1.0 : -1.0;
  double next = gripper_ + dir * rate * dt;
  bool arrived = false;
  if ((dir > 0 && next >= gripperTarget_) || (dir < 0 && next <= gripperTarget_)) {
    next = gripperTarget_;
    arrived = true;
  }
  const Eigen::Isometry3d tool = toolLocked();
  if (dir > 0 && held_.empty()) {
    const double openingNow = closeStartOpening_;
    const double openingNext = gripperGeometry_.opening(next);
    for (SceneObject& o : scene_.objects) {
      if (!o.graspable) continue;
      const Eigen::Isometry3d inTool = tool.inverse() * o.pose;
      const auto contact = gripperGeometry_.enclose(o.graspMesh, inTool, openingNow);
      if (!contact || openingNext > contact->width) continue;
      gripper_ = gripperGeometry_.position(contact->width);
      gripperMoving_ = false;
      held_ = o.name;
      heldWidth_ = contact->width;
      if (o.joint) {
        graspToolStart_ = tool.translation();
        graspJointStart_ = o.joint->position;
      } else {
        // The closing fingers centre the object between them.
        heldInTool_ = inTool;
        heldInTool_.translation().x() -= contact->offsetX;
        o.restingIn.clear();
      }
      return;
    }
  }
  if (dir < 0 && !held_.empty()) {
    SceneObject& o = scene_.at(held_);
    if (gripperGeometry_.opening(next) > heldWidth_ + 0.002) {
      held_.clear();
      if (!o.joint) scene_.settle(o);
    }
  }
  gripper_ = next;
  if (arrived) gripperMoving_ = false;
}

void SimArm::carryHeld() {
  if (held_.empty()) return;
  SceneObject& o = scene_.at(held_);
  const Eigen::Isometry3d tool = toolLocked();
  if (o.joint) {
    const Eigen::Vector3d moved = tool.translation() - graspToolStart_;
    const double along = o.joint->axis.dot(moved);
    const double off = (moved - o.joint->axis * along).norm();
    const double s = graspJointStart_ + along;
    scene_.setJointPosition(o, s);
    // Pulled sideways or past the joint's travel, the fingers slip off the handle.
    if (off > 0.03 || s < -0.02 || s > o.joint->limit + 0.02) held_.clear();
    return;
  }
  o.pose = tool * heldInTool_;
  scene_.carryContents(o);
}

}  // namespace rkg::drivers::sim
