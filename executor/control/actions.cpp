// SPDX-License-Identifier: MIT
// Servo, grasp, release, approach and retreat actions.
#include "executor/control/actions.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "drivers/pose_eigen.h"

namespace rkg::executor::control {

std::optional<double> fingerTipDepth(const cv::Mat& depth, const perception::Point2& tip) {
  std::optional<double> farthest;
  int n = 0;
  for (int dv = 1; dv <= 4; ++dv)
    for (int du = -2; du <= 2; ++du) {
      const int u = static_cast<int>(std::lround(tip.u)) + du;
      const int v = static_cast<int>(std::lround(tip.v)) + dv;
      if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
      const float z = depth.at<float>(v, u);
      if (z <= 0 || z >= 0.3f) continue;  // the finger, not the scene behind it
      ++n;
      if (!farthest || z > *farthest) farthest = z;
    }
  return n >= 3 ? farthest : std::nullopt;
}

namespace {
drivers::Pose translation(double x, double y, double z) { return {{x, y, z}, {1, 0, 0, 0}}; }

}  // namespace

bool holdingSomething(drivers::RobotDriver& robot) {
  const double g = robot.gripperPosition();
  return g > 0.05 && g < 0.97;
}

void GripperMemory::capture(drivers::Camera& camera, perception::Perception& perception) {
  const drivers::Frame f = camera.grab();
  perception.update(f);
  const perception::FeatureRef grasp{perception::kGripper, "grasp_point"};
  for (const char* p : {"grasp_point", "left_tip", "right_tip"})
    if (auto pt = perception.point({perception::kGripper, p})) pixels_[p] = {*pt};
  for (const char* l : {"finger_line", "slot"})
    if (auto ln = perception.line({perception::kGripper, l})) pixels_[l] = {ln->a, ln->b};
  const auto mid = perception.point(grasp);
  const auto left = perception.point({perception::kGripper, "left_tip"});
  const auto right = perception.point({perception::kGripper, "right_tip"});
  if (!mid || !left || !right || f.depth.empty()) return;
  const auto zl = fingerTipDepth(f.depth, *left), zr = fingerTipDepth(f.depth, *right);
  if (!zl || !zr) return;
  const drivers::Intrinsics k = camera.intrinsics();
  const double z = (*zl + *zr) / 2;
  axis_ = {(mid->u - k.cx) / k.fx * z, (mid->v - k.cy) / k.fy * z};
}

void GripperMemory::fixHeld(std::vector<ConstraintSpec>& constraints, drivers::Camera& camera,
                            perception::Perception& perception) const {
  const drivers::Intrinsics k = camera.intrinsics();
  for (ConstraintSpec& c : constraints) {
    // The depth of the constraint's object, where the held object is to go.
    std::optional<double> depth;
    for (const Operand* op : {&c.first, &c.second})
      if (op->feature && op->feature->object != perception::kGripper) {
        perception.update(camera.grab());
        depth = perception.depth(op->feature->object, 0.5);
        break;
      }
    for (Operand* op : {&c.first, &c.second}) {
      if (!op->feature || op->feature->object != perception::kGripper) continue;
      const auto it = pixels_.find(op->feature->feature);
      if (it == pixels_.end() || it->second.size() != (op->isLine ? 2u : 1u)) continue;
      std::vector<perception::Point2> px = it->second;
      const auto grasp = pixels_.find("grasp_point");
      if (axis_ && depth && *depth > 0 && grasp != pixels_.end()) {
        const double u = k.cx + k.fx * (*axis_)[0] / *depth;
        const double v = k.cy + k.fy * (*axis_)[1] / *depth;
        const double du = u - grasp->second[0].u, dv = v - grasp->second[0].v;
        for (perception::Point2& p : px) p = {p.u + du, p.v + dv};
      }
      op->pixels = std::move(px);
      op->feature.reset();
    }
  }
}

void GripperMemory::clear() {
  pixels_.clear();
  axis_.reset();
}

ServoAction::ServoAction(ActionContext ctx, std::vector<ConstraintSpec> constraints,
                         ControllerOptions options)
    : constraints_(std::move(constraints)),
      controller_(ctx.robot, ctx.camera, ctx.clock, ctx.perception, std::move(options)) {}

void ServoAction::start() {
  reason_.clear();
  controller_.start(constraints_);
}

StepStatus ServoAction::step() {
  const StepStatus s = controller_.step();
  if (s != StepStatus::Running) reason_ = controller_.report().reason;
  return s;
}

void ServoAction::halt() { controller_.halt(); }

std::string ServoAction::name() const {
  std::string n;
  for (const auto& c : constraints_) n += (n.empty() ? "" : " || ") + c.describe();
  return n;
}

StepStatus GraspAction::step() {
  try {
    ctx_.robot.setGripper(1.0);
  } catch (const drivers::DriverError& e) {
    reason_ = e.what();
    return StepStatus::Failure;
  }
  if (ctx_.robot.gripperPosition() > 0.97) {
    reason_ = "nothing between the fingers";
    return StepStatus::Failure;
  }
  reason_ = "holding";
  return StepStatus::Success;
}

void GraspAction::halt() { stopQuietly(ctx_.robot); }

StepStatus ReleaseAction::step() {
  try {
    ctx_.robot.setGripper(0.0);
  } catch (const drivers::DriverError& e) {
    reason_ = e.what();
    return StepStatus::Failure;
  }
  return StepStatus::Success;
}

void ReleaseAction::halt() { stopQuietly(ctx_.robot); }

void ApproachAction::start() {
  reason_.clear();
  started_ = true;
  haveGoal_ = blind_ = false;
  velocity_ = {0, 0, 0};
  tipDepth_.reset();
  history_.clear();
  startTime_ = lastCommand_ = ctx_.clock.now();
  lastSequence_ = -1;
  measurements_ = skipped_ = lost_ = rejected_ = tipFrames_ = 0;
}

std::optional<std::array<double, 3>> ApproachAction::measure(const drivers::Frame& f) {
  const auto grasp = ctx_.perception.point({perception::kGripper, "grasp_point"});
  const auto left = ctx_.perception.point({perception::kGripper, "left_tip"});
  const auto right = ctx_.perception.point({perception::kGripper, "right_tip"});
  if (!grasp || !left || !right) {
    reason_ = "gripper not seen";
    return std::nullopt;
  }
  const auto top = ctx_.perception.depth(options_.object, 0.1);
  if (!top) {
    reason_ = options_.object + " not seen";
    return std::nullopt;
  }
  // The finger tips do not move in the camera frame: their depth is averaged over the first
  // frames that show it and then kept (close up, the scene behind the tips comes nearer than
  // fingerTipDepth's cut and would pass for a finger).
  if (tipFrames_ < options_.lateralFrames) {
    const auto zl = fingerTipDepth(f.depth, *left), zr = fingerTipDepth(f.depth, *right);
    if (zl && zr) {
      const double z = (*zl + *zr) / 2;
      tipDepth_ = tipDepth_ ? *tipDepth_ + (z - *tipDepth_) / (tipFrames_ + 1) : z;
      ++tipFrames_;
    }
  }
  if (!tipDepth_) {
    reason_ = "finger tips have no depth";
    return std::nullopt;
  }
  const drivers::Intrinsics k = ctx_.camera.intrinsics();
  // The point between the finger tips, in the camera frame.
  const double tip = *tipDepth_;
  const double tx = (grasp->u - k.cx) / k.fx * tip, ty = (grasp->v - k.cy) / k.fy * tip;
  double dx = 0, dy = 0, t = *top + options_.reach - tip;
  if (options_.path == ApproachOptions::Path::Grasp) {
    const auto surface = ctx_.perception.nearestSurfacePoint(options_.object, k);
    if (!surface) {
      reason_ = options_.object + " has no depth";
      return std::nullopt;
    }
    dx = (*surface)[0] - tx;
    dy = (*surface)[1] - ty;
    t = (*surface)[2] + options_.reach - tip;
  }
  // The floor around the object (its far surroundings), not the rims of walls next to it.
  if (const auto around = ctx_.perception.surroundDepth(options_.object, 0.8))
    t = std::min(t, *around - tip - options_.clearance);
  return std::array<double, 3>{dx, dy, std::max(t, 0.0)};  // never back along the tool axis
}

StepStatus ApproachAction::fail(std::string why) {
  reason_ = std::move(why);
  stopQuietly(ctx_.robot);
  return StepStatus::Failure;
}

StepStatus ApproachAction::step() {
  if (!started_) start();
  try {
    const double now = ctx_.clock.now();
    if (now - startTime_ > options_.timeout) return fail("timed out");
    const Eigen::Isometry3d tool = drivers::toIsometry(ctx_.robot.toolPose());
    history_.emplace_back(now, drivers::toPose(tool));
    if (history_.size() > 64) history_.pop_front();
    const drivers::Frame f = ctx_.camera.grab();
    if (!blind_ && f.sequence != lastSequence_) {
      lastSequence_ = f.sequence;
      ctx_.perception.update(f);
      if (f.depth.empty()) return fail("camera has no depth");
      if (const auto m = measure(f)) {
        // The offset is from where the tool was when the frame was taken (frames lag).
        drivers::Pose seenAt = history_.front().second;
        for (const auto& [t, pose] : history_)
          if (t <= f.timestamp + 1e-9) seenAt = pose;
        const Eigen::Isometry3d seen = drivers::toIsometry(seenAt);
        const Eigen::Vector3d goal(goal_[0], goal_[1], goal_[2]);
        Eigen::Vector3d g = seen * Eigen::Vector3d((*m)[0], (*m)[1], (*m)[2]);
        if (measurements_ >= options_.lateralFrames) {
          // Close up, the object's outline (and so its surface point) slides as it fills the
          // view and the fingers cover it: from now on only the depth is measured.
          const Eigen::Vector3d axis = seen.linear().col(2);
          g = goal + (g - goal).dot(axis) * axis;
        }
        const Eigen::Vector3d cand(candidate_[0], candidate_[1], candidate_[2]);
        Eigen::Vector3d next = goal;
        if (!haveGoal_) {
          next = g;
          haveGoal_ = true;
          ++measurements_;
        } else if ((g - goal).norm() > options_.outlierDistance) {
          // A hole or a flipped segmentation, unless the next frames say the same.
          rejected_ =
              rejected_ > 0 && (g - cand).norm() < options_.outlierDistance ? rejected_ + 1 : 1;
          candidate_ = {g.x(), g.y(), g.z()};
          ++skipped_;
          if (rejected_ >= 3) {
            next = g;
            rejected_ = 0;
          }
        } else {
          // The first frames are averaged; later ones filtered.
          const double w = measurements_ < options_.lateralFrames ? 1.0 / (measurements_ + 1)
                                                                  : options_.smoothing;
          next = goal + w * (g - goal);
          rejected_ = 0;
          ++measurements_;
        }
        goal_ = {next.x(), next.y(), next.z()};
        lost_ = 0;
      } else {
        ++skipped_;
        if (!haveGoal_ && ++lost_ > options_.lostFrames) return fail(reason_);
      }
    }
    if (!haveGoal_) {
      ctx_.robot.stop();
      return StepStatus::Running;
    }
    // What is left, in the tool frame; the twist brakes so it can stop at the goal.
    const Eigen::Vector3d r = tool.inverse() * Eigen::Vector3d(goal_[0], goal_[1], goal_[2]);
    const double dist = r.norm();
    if (dist < options_.blindDistance) blind_ = true;
    if (dist < options_.tolerance) {
      ctx_.robot.stop();
      velocity_ = {0, 0, 0};
      reason_ = measurements_ <= 1 && history_.size() <= 1 ? "already there" : "reached";
      return StepStatus::Success;
    }
    const double dt = std::clamp(now - lastCommand_, 1e-3, 0.2);
    lastCommand_ = now;
    const double speed = std::min(
        {options_.speed, options_.gain * dist, std::sqrt(2 * options_.acceleration * dist)});
    Eigen::Vector3d v(velocity_[0], velocity_[1], velocity_[2]);
    Eigen::Vector3d dv = r / dist * speed - v;
    const double maxDv = options_.acceleration * dt;
    if (dv.norm() > maxDv) dv *= maxDv / dv.norm();
    v += dv;
    velocity_ = {v.x(), v.y(), v.z()};
    drivers::Twist twist;
    twist.linear = velocity_;
    try {
      ctx_.robot.sendTwist(twist, drivers::ReferenceFrame::Tool);
    } catch (const drivers::DriverError& e) {
      if (e.fault() != drivers::Fault::JointLimit) throw;
      // A joint reached its limit under the twists (the safety layer faults velocity commands
      // there): the rest is one move planned by the driver, which keeps to the limits and
      // ends short, as the open-loop approach did.
      ctx_.robot.clearFaults();
      velocity_ = {0, 0, 0};
      drivers::MoveOptions mo;
      mo.maxLinearSpeed = options_.speed;
      try {
        ctx_.robot.moveRelative(translation(r.x(), r.y(), r.z()), drivers::ReferenceFrame::Tool,
                                mo);
      } catch (const drivers::DriverError& m) {
        if (m.fault() != drivers::Fault::Unreachable && m.fault() != drivers::Fault::Timeout) throw;
      }
      reason_ = "reached (a joint at its limit: the last part planned by the driver)";
      return StepStatus::Success;
    }
  } catch (const drivers::DriverError& e) {
    return fail(e.what());
  }
  return StepStatus::Running;
}

void ApproachAction::halt() { stopQuietly(ctx_.robot); }

StepStatus RetreatAction::step() {
  try {
    drivers::MoveOptions mo;
    mo.maxLinearSpeed = speed_;
    const double n = std::hypot(direction_[0], direction_[1], direction_[2]);
    if (!(n > 0)) {
      reason_ = "retreat direction is zero";
      return StepStatus::Failure;
    }
    const double k = distance_ / n;
    ctx_.robot.moveRelative(translation(k * direction_[0], k * direction_[1], k * direction_[2]),
                            frame_, mo);
  } catch (const drivers::DriverError& e) {
    reason_ = e.what();
    return StepStatus::Failure;
  }
  return StepStatus::Success;
}

void RetreatAction::halt() { stopQuietly(ctx_.robot); }

}  // namespace rkg::executor::control
