// SPDX-License-Identifier: MIT
// The Gen3 on MuJoCo: a limited joint reference tracked by torque control, and the gripper.
#include "drivers/mujoco/mujoco_arm.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <mujoco/mujoco.h>

#include "drivers/mujoco/mujoco_world.h"
#include "drivers/pose_eigen.h"

namespace rkg::drivers::mujoco {

namespace {
using Vector7 = sim::Gen3Kinematics::Vector7;
constexpr double kPoseGain = 4.0;   // 1/s, blocking pose moves
constexpr double kJointGain = 5.0;  // 1/s, blocking joint moves
constexpr double kSettledSpeed = 0.01;
/// rad: twist commands stop a joint this far before its position limit (the safety layer
/// latches a joint-limit hit at 1e-3 rad from it).
constexpr double kTwistLimitMargin = 0.02;
/// rad: the joint reference never comes closer to a position limit than this.
constexpr double kReferenceLimitMargin = 0.005;

Eigen::Matrix<double, 6, 1> clampTwist(Eigen::Matrix<double, 6, 1> v, double lin, double ang) {
  const double nl = v.head<3>().norm(), na = v.tail<3>().norm();
  if (nl > lin) v.head<3>() *= lin / nl;
  if (na > ang) v.tail<3>() *= ang / na;
  return v;
}

int requireId(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw DriverError(Fault::Communication, "MuJoCo model has no " + name);
  return id;
}
}  // namespace

MujocoArm::MujocoArm(MujocoWorld& world, SimClock& clock, const ArmOptions& options)
    : world_(world), clock_(clock), options_(options) {
  const mjModel* m = world_.model();
  for (int j = 0; j < 7; ++j) {
    const int joint = requireId(m, mjOBJ_JOINT, ModelNames::arm(j));
    qpos_[j] = m->jnt_qposadr[joint];
    dof_[j] = m->jnt_dofadr[joint];
    act_[j] = requireId(m, mjOBJ_ACTUATOR, "gen3_motor" + std::to_string(j + 1));
  }
  const char* fingers[2] = {ModelNames::kLeftFinger, ModelNames::kRightFinger};
  const char* pads[2] = {ModelNames::kLeftPad, ModelNames::kRightPad};
  for (int f = 0; f < 2; ++f) {
    const int joint = requireId(m, mjOBJ_JOINT, fingers[f]);
    fingerQpos_[f] = m->jnt_qposadr[joint];
    fingerDof_[f] = m->jnt_dofadr[joint];
    fingerAct_[f] = requireId(m, mjOBJ_ACTUATOR, fingers[f]);
    padGeom_[f] = requireId(m, mjOBJ_GEOM, pads[f]);
    stroke_ = 2 * m->jnt_range[2 * joint + 1];
  }
  tableGeom_ = requireId(m, mjOBJ_GEOM, ModelNames::kTable);
  qRef_ = liveJoints();
  qdRef_.setZero();
  jointCommand_.setZero();
  twistCommand_.setZero();
  publish();
}

Vector7 MujocoArm::liveJoints() const {
  Vector7 q;
  for (int j = 0; j < 7; ++j) q[j] = world_.data()->qpos[qpos_[j]];
  return q;
}

Vector7 MujocoArm::liveVelocities() const {
  Vector7 v;
  for (int j = 0; j < 7; ++j) v[j] = world_.data()->qvel[dof_[j]];
  return v;
}

double MujocoArm::liveOpening() const {
  const mjData* d = world_.data();
  return stroke_ - d->qpos[fingerQpos_[0]] - d->qpos[fingerQpos_[1]];
}

int MujocoArm::heldBodyLocked() const {
  const mjModel* m = world_.model();
  const mjData* d = world_.data();
  // The object bodies each pad touches (a few at most); one touched by both is held.
  constexpr int kMax = 8;
  int touching[2][kMax];
  int count[2] = {0, 0};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    for (int f = 0; f < 2; ++f) {
      const int other = c.geom1 == padGeom_[f] ? c.geom2 : c.geom2 == padGeom_[f] ? c.geom1 : -1;
      if (other >= 0 && count[f] < kMax) touching[f][count[f]++] = m->geom_bodyid[other];
    }
  }
  for (int a = 0; a < count[0]; ++a)
    for (int b = 0; b < count[1]; ++b)
      if (touching[0][a] == touching[1][b] && !world_.objectOfBody(touching[0][a]).empty())
        return touching[0][a];
  return -1;
}

void MujocoArm::publish() {
  State s;
  s.q = liveJoints();
  s.qd = liveVelocities();
  s.tool = kin_.forward(s.q);
  s.opening = liveOpening();
  s.time = clock_.now();
  s.fault = fault_;
  s.faultWhy = faultWhy_;
  s.heldBody = heldBodyLocked();
  const std::lock_guard lock(stateMutex_);
  state_ = std::move(s);
}

Vector7 MujocoArm::joints() const {
  const std::lock_guard lock(stateMutex_);
  return state_.q;
}

Vector7 MujocoArm::jointVelocities() const {
  const std::lock_guard lock(stateMutex_);
  return state_.qd;
}

Eigen::Isometry3d MujocoArm::toolIsometry() const {
  const std::lock_guard lock(stateMutex_);
  return state_.tool;
}

JointState MujocoArm::jointState() {
  JointState s;
  const std::lock_guard lock(stateMutex_);
  s.position.assign(state_.q.data(), state_.q.data() + 7);
  s.velocity.assign(state_.qd.data(), state_.qd.data() + 7);
  s.timestamp = state_.time;
  return s;
}

Pose MujocoArm::toolPose() { return toPose(toolIsometry()); }

double MujocoArm::gripperOpening() const {
  const std::lock_guard lock(stateMutex_);
  return state_.opening;
}

double MujocoArm::gripperPosition() {
  return std::clamp(1.0 - gripperOpening() / stroke_, 0.0, 1.0);
}

std::string MujocoArm::heldObject() const {
  int body = -1;
  {
    const std::lock_guard lock(stateMutex_);
    body = state_.heldBody;
  }
  return body < 0 ? std::string() : world_.objectOfBody(body);
}

Fault MujocoArm::fault() const {
  const std::lock_guard lock(stateMutex_);
  return state_.fault;
}

std::string MujocoArm::faultReason() const {
  const std::lock_guard lock(stateMutex_);
  return state_.faultWhy;
}

void MujocoArm::requireNoFaultLocked(const char* command) const {
  if (fault_ != Fault::None)
    throw DriverError(fault_, std::string(command) + ": arm is faulted (" + faultName(fault_) +
                                  (faultWhy_.empty() ? "" : ": " + faultWhy_) + ")");
}

void MujocoArm::latch(Fault f, const std::string& why) {
  if (fault_ != Fault::None) return;
  fault_ = f;
  faultWhy_ = why;
  mode_ = Mode::Idle;
  braking_ = true;
}

void MujocoArm::sendJointVelocities(std::span<const double> v) {
  const std::lock_guard lock(world_.physicsMutex());
  requireNoFaultLocked("sendJointVelocities");
  if (static_cast<int>(v.size()) != dof())
    throw DriverError(Fault::InvalidCommand, "sendJointVelocities: expected 7 speeds");
  for (int i = 0; i < dof(); ++i) {
    if (!std::isfinite(v[i])) throw DriverError(Fault::InvalidCommand, "non-finite joint speed");
    jointCommand_[i] = v[i];
  }
  jointCommand_ = sim::Gen3Kinematics::limitSpeeds(jointCommand_);
  mode_ = Mode::JointVelocity;
}

void MujocoArm::sendTwist(const Twist& twist, ReferenceFrame frame) {
  const std::lock_guard lock(world_.physicsMutex());
  requireNoFaultLocked("sendTwist");
  const Eigen::Matrix<double, 6, 1> v = toVector(twist);
  if (!v.allFinite()) throw DriverError(Fault::InvalidCommand, "non-finite twist");
  twistCommand_ = clampTwist(v, options_.maxLinearSpeed, options_.maxAngularSpeed);
  twistFrame_ = frame;
  mode_ = Mode::Twist;
}

void MujocoArm::runBlocking(double timeout, const char* what) {
  // Called holding the physics mutex (the target is set); released while the clock steps.
  std::unique_lock lock(world_.physicsMutex(), std::adopt_lock);
  const double limit = clock_.now() + (timeout > 0 ? timeout : options_.moveTimeout);
  targetReached_ = false;
  bestError_ = 1e9;
  bestErrorTime_ = clock_.now();
  while (true) {
    lock.unlock();
    clock_.step();
    lock.lock();
    requireNoFaultLocked(what);
    if (targetReached_ && liveVelocities().cwiseAbs().maxCoeff() < kSettledSpeed &&
        qdRef_.cwiseAbs().maxCoeff() < kSettledSpeed)
      break;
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

void MujocoArm::moveToPose(const Pose& target, const MoveOptions& o) {
  std::unique_lock lock(world_.physicsMutex());
  requireNoFaultLocked("moveToPose");
  const Eigen::Isometry3d goal = toIsometry(target);
  if (!goal.matrix().allFinite()) throw DriverError(Fault::InvalidCommand, "non-finite pose");
  poseTarget_ = goal;
  linearCap_ = o.maxLinearSpeed > 0 ? std::min(o.maxLinearSpeed, options_.maxLinearSpeed)
                                    : options_.maxLinearSpeed;
  angularCap_ = o.maxAngularSpeed > 0 ? std::min(o.maxAngularSpeed, options_.maxAngularSpeed)
                                      : options_.maxAngularSpeed;
  tolerance_ = o.positionTolerance > 0 ? o.positionTolerance : 5e-4;
  mode_ = Mode::PoseTarget;
  lock.release();  // runBlocking adopts it
  runBlocking(o.timeout, "moveToPose");
}

void MujocoArm::moveRelative(const Pose& delta, ReferenceFrame frame, const MoveOptions& o) {
  Eigen::Isometry3d tool;
  {
    const std::lock_guard lock(world_.physicsMutex());
    requireNoFaultLocked("moveRelative");
    tool = kin_.forward(liveJoints());
  }
  moveToPose(toPose(relativeTarget(tool, toIsometry(delta), frame)), o);
}

void MujocoArm::moveToJoints(std::span<const double> target, const MoveOptions& o) {
  std::unique_lock lock(world_.physicsMutex());
  requireNoFaultLocked("moveToJoints");
  if (static_cast<int>(target.size()) != dof())
    throw DriverError(Fault::InvalidCommand, "moveToJoints: expected 7 angles");
  Vector7 goal;
  for (int i = 0; i < dof(); ++i) goal[i] = target[i];
  if (!goal.allFinite() || !sim::Gen3Kinematics::withinLimits(goal))
    throw DriverError(Fault::InvalidCommand, "moveToJoints: target outside the joint limits");
  jointCommand_ = goal;
  tolerance_ = o.positionTolerance > 0 ? o.positionTolerance : 2e-3;
  mode_ = Mode::JointTarget;
  lock.release();  // runBlocking adopts it
  runBlocking(o.timeout, "moveToJoints");
}

void MujocoArm::setGripper(double position) {
  std::unique_lock lock(world_.physicsMutex());
  requireNoFaultLocked("setGripper");
  if (!std::isfinite(position)) throw DriverError(Fault::InvalidCommand, "non-finite gripper");
  fingerTarget_ = std::clamp(position, 0.0, 1.0) * stroke_ / 2;
  const double limit = clock_.now() + options_.gripperTimeout;
  // The fingers have stopped when their closure moved less than 0.3 mm in 60 ms: at the
  // target, or on an object that holds them apart (contact chatter is far below that).
  const auto closure = [this] {
    const mjData* d = world_.data();
    return (d->qpos[fingerQpos_[0]] + d->qpos[fingerQpos_[1]]) / 2;
  };
  double windowStart = clock_.now(), windowClosure = closure();
  while (true) {
    lock.unlock();
    clock_.step();
    lock.lock();
    requireNoFaultLocked("setGripper");
    if (clock_.now() > limit) throw DriverError(Fault::Timeout, "setGripper: fingers stuck");
    if (clock_.now() - windowStart < 0.06) continue;
    const double c = closure();
    const bool still = std::abs(c - windowClosure) < 3e-4;
    windowStart = clock_.now();
    windowClosure = c;
    if (!still) continue;
    if (std::abs(fingerRef_ - fingerTarget_) < 1e-9) return;
    // Blocked before the reference arrived: the servo pushes to the target from here on.
    if (std::abs(fingerRef_ - c) > 0.004) fingerRef_ = fingerTarget_;
  }
}

void MujocoArm::stop() {
  const std::lock_guard lock(world_.physicsMutex());
  mode_ = Mode::Idle;
  jointCommand_.setZero();
  twistCommand_.setZero();
}

void MujocoArm::emergencyStop() {
  const std::lock_guard lock(world_.physicsMutex());
  latch(Fault::EmergencyStop, "emergency stop");
  publish();
}

void MujocoArm::clearFaults() {
  const std::lock_guard lock(world_.physicsMutex());
  fault_ = Fault::None;
  faultWhy_.clear();
  mode_ = Mode::Idle;
  braking_ = false;
  qRef_ = liveJoints();
  qdRef_.setZero();
  publish();
}

void MujocoArm::resetJoints(const Vector7& q) {
  const std::lock_guard lock(world_.physicsMutex());
  mjData* d = world_.data();
  for (int j = 0; j < 7; ++j) {
    d->qpos[qpos_[j]] = q[j];
    d->qvel[dof_[j]] = 0;
  }
  qRef_ = q;
  qdRef_.setZero();
  mode_ = Mode::Idle;
  mj_forward(world_.model(), d);
  publish();
}

Vector7 MujocoArm::limitMargins() const {
  // A joint is frozen where it can still brake (at the reference's acceleration) before the
  // safety layer's hit zone; the other six joints carry the motion on.
  Vector7 margins;
  for (int i = 0; i < 7; ++i)
    margins[i] = kTwistLimitMargin + qdRef_[i] * qdRef_[i] / (2 * options_.maxAcceleration);
  return margins;
}

Vector7 MujocoArm::command(const Vector7& q) {
  Vector7 cmd = Vector7::Zero();
  switch (mode_) {
    case Mode::Idle:
      break;
    case Mode::JointVelocity:
      cmd = jointCommand_;
      break;
    case Mode::Twist: {
      Eigen::Matrix<double, 6, 1> v = twistCommand_;
      if (twistFrame_ == ReferenceFrame::Tool) {
        const Eigen::Matrix3d r = kin_.forward(q).linear();
        v.head<3>() = r * twistCommand_.head<3>();
        v.tail<3>() = r * twistCommand_.tail<3>();
      }
      const Vector7 margins = limitMargins();
      cmd = kin_.twistToJointVelocities(q, v, options_.damping, &margins);
      break;
    }
    case Mode::PoseTarget: {
      const Eigen::Matrix<double, 6, 1> e = poseError(kin_.forward(q), poseTarget_);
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
      // Blocking moves keep off the limits too: a move that left a joint at its limit made the
      // next velocity command a joint-limit hit (composition_1, joint 6 after a retreat).
      const Vector7 margins = limitMargins();
      cmd = kin_.twistToJointVelocities(q, clampTwist(kPoseGain * e, linearCap_, angularCap_),
                                        options_.damping, &margins);
      break;
    }
    case Mode::JointTarget: {
      const Vector7 d = jointCommand_ - q;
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
      cmd = sim::Gen3Kinematics::limitSpeeds(kJointGain * d, 0.8);
      break;
    }
  }
  return cmd;
}

void MujocoArm::control(double dt) {
  const mjModel* m = world_.model();
  mjData* d = world_.data();
  const Vector7 q = liveJoints(), qd = liveVelocities();
  // The reference: the commanded speed reached within the acceleration limit (a hard stop at
  // the stop deceleration when faulted), integrated, and held inside the position limits.
  const Vector7 cmd = fault_ == Fault::None ? command(q) : Vector7::Zero();
  const double a = options_.maxAcceleration;
  // Braking after a fault: the reference is where the arm is, at rest, so the servo only damps
  // (twice its damping) until the arm stands still; then it holds there.
  if (braking_) {
    qRef_ = q;
    qdRef_.setZero();
    if (qd.cwiseAbs().maxCoeff() < 1e-4) braking_ = false;
  }
  for (int j = 0; j < 7 && !braking_; ++j) {
    qdRef_[j] += std::clamp(cmd[j] - qdRef_[j], -a * dt, a * dt);
    qRef_[j] += qdRef_[j] * dt;
    const sim::JointLimit& l = sim::Gen3Kinematics::limits()[j];
    // The reference stays 5 mrad inside the limits, out of the safety layer's hit zone.
    const double lower = l.lower + kReferenceLimitMargin, upper = l.upper - kReferenceLimitMargin;
    if (!l.continuous && (qRef_[j] > upper || qRef_[j] < lower)) {
      qRef_[j] = std::clamp(qRef_[j], lower, upper);
      qdRef_[j] = 0;
    }
  }
  // Torque: PD on the reference plus the model's gravity and Coriolis forces (qfrc_bias, from
  // mj_step1), as the arm's own low-level controller compensates them.
  for (int j = 0; j < 7; ++j) {
    const bool large = j < 4;
    const double kp = large ? options_.kpLarge : options_.kpSmall;
    const double kd = (large ? options_.kdLarge : options_.kdSmall) * (braking_ ? 2 : 1);
    d->ctrl[act_[j]] = kp * (qRef_[j] - q[j]) + kd * (qdRef_[j] - qd[j]) + d->qfrc_bias[dof_[j]];
  }
  // Gripper: the fingers' reference runs to the target at the gripper's speed; their servos
  // push with at most the gripper's force once an object stops them. Gravity on the fingers is
  // compensated like the arm's.
  const double step = fingerSpeed_ * dt;
  fingerRef_ += std::clamp(fingerTarget_ - fingerRef_, -step, step);
  for (int f = 0; f < 2; ++f) {
    d->ctrl[fingerAct_[f]] = fingerRef_;
    d->qfrc_applied[fingerDof_[f]] = d->qfrc_bias[fingerDof_[f]];
  }
  (void)m;
}

void MujocoArm::check() {
  if (fault_ != Fault::None) return;
  const mjModel* m = world_.model();
  const mjData* d = world_.data();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom1 != tableGeom_ && c.geom2 != tableGeom_) continue;
    const int other = c.geom1 == tableGeom_ ? c.geom2 : c.geom1;
    // Gripper geoms hang off the flange or the finger bodies.
    const int body = m->geom_bodyid[other];
    const char* name = mj_id2name(m, mjOBJ_BODY, body);
    if (name == nullptr) continue;
    const std::string n(name);
    if (n != ModelNames::kFlangeBody && n != ModelNames::kLeftFinger &&
        n != ModelNames::kRightFinger)
      continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    if (f[0] > options_.tableForceLimit) {
      latch(Fault::Collision, "the gripper hit the table");
      return;
    }
  }
  const Vector7 err = qRef_ - liveJoints();
  if (err.cwiseAbs().maxCoeff() > options_.maxFollowingError)
    latch(Fault::Collision, "the arm is held back (following error over " +
                                std::to_string(options_.maxFollowingError) + " rad)");
}

}  // namespace rkg::drivers::mujoco
