// SPDX-License-Identifier: MIT
// Servo, grasp, release, approach and retreat actions.
#include "executor/control/actions.h"

#include <algorithm>
#include <cmath>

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

void stopQuietly(drivers::RobotDriver& robot) {
  try {
    robot.stop();
  } catch (const drivers::DriverError&) {
    // A faulted arm is already stopped.
  }
}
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

StepStatus ApproachAction::step() {
  try {
    drivers::Frame f = ctx_.camera.grab();
    ctx_.perception.update(f);
    if (f.depth.empty()) {
      reason_ = "camera has no depth";
      return StepStatus::Failure;
    }
    const auto grasp = ctx_.perception.point({perception::kGripper, "grasp_point"});
    const auto left = ctx_.perception.point({perception::kGripper, "left_tip"});
    const auto right = ctx_.perception.point({perception::kGripper, "right_tip"});
    if (!grasp || !left || !right) {
      reason_ = "gripper not seen";
      return StepStatus::Failure;
    }
    const auto top = ctx_.perception.depth(options_.object, 0.1);
    if (!top) {
      reason_ = options_.object + " not seen";
      return StepStatus::Failure;
    }
    const auto zl = fingerTipDepth(f.depth, *left), zr = fingerTipDepth(f.depth, *right);
    if (!zl || !zr) {
      reason_ = "finger tips have no depth";
      return StepStatus::Failure;
    }
    const drivers::Intrinsics k = ctx_.camera.intrinsics();
    // The point between the finger tips, in the camera frame.
    const double tip = (*zl + *zr) / 2;
    const double tx = (grasp->u - k.cx) / k.fx * tip, ty = (grasp->v - k.cy) / k.fy * tip;
    double dx = 0, dy = 0, t = *top + options_.reach - tip;
    if (options_.path == ApproachOptions::Path::Grasp) {
      const auto surface = ctx_.perception.nearestSurfacePoint(options_.object, k);
      if (!surface) {
        reason_ = options_.object + " has no depth";
        return StepStatus::Failure;
      }
      dx = (*surface)[0] - tx;
      dy = (*surface)[1] - ty;
      t = (*surface)[2] + options_.reach - tip;
    }
    // The floor around the object (its far surroundings), not the rims of walls next to it.
    if (const auto around = ctx_.perception.surroundDepth(options_.object, 0.8))
      t = std::min(t, *around - tip - options_.clearance);
    if (t <= 0 && std::hypot(dx, dy) < 1e-3) {
      reason_ = "already there";
      return StepStatus::Success;
    }
    drivers::MoveOptions mo;
    mo.maxLinearSpeed = options_.speed;
    ctx_.robot.moveRelative(translation(dx, dy, std::max(t, 0.0)), drivers::ReferenceFrame::Tool,
                            mo);
  } catch (const drivers::DriverError& e) {
    reason_ = e.what();
    return StepStatus::Failure;
  }
  reason_ = "reached";
  return StepStatus::Success;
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
