// SPDX-License-Identifier: MIT
// Control actions in the stateful-action shape a behaviour tree wraps (start / step / halt):
// servoing a set of constraints, and the grasp, release, approach and retreat primitives.
#pragma once

#include <array>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "executor/control/uibvs_controller.h"

namespace rkg::executor::control {

/// What every action works with.
struct ActionContext {
  drivers::RobotDriver& robot;
  drivers::Camera& camera;
  drivers::Clock& clock;
  perception::Perception& perception;
};

class Action {
 public:
  virtual ~Action() = default;
  virtual void start() = 0;
  /// Running until done; driver faults end in Failure with a reason, never an exception.
  virtual StepStatus step() = 0;
  virtual void halt() = 0;
  virtual std::string name() const = 0;
  const std::string& reason() const { return reason_; }

 protected:
  std::string reason_;
};

/// Whether the gripper is closed on something: its fingers stopped between open and closed.
bool holdingSomething(drivers::RobotDriver& robot);

/// The gripper's image features remembered while it held nothing. Eye-in-hand, the gripper does
/// not move in the image; once it holds an object, the object hides the fingers and their
/// perceived features jitter (a finger tip's row can jump by 30 px), so constraints run while
/// holding use the remembered pixels as fixed operands: the grasp point where the gripper axis
/// meets the target object's depth, lines through it in their remembered direction. The
/// executor's robot session and the scenario runner both use it, so both run the same servo.
class GripperMemory {
 public:
  /// Perceives the current frame and remembers the gripper's feature pixels and, when the
  /// finger tips have depth, the camera-frame x, y of their midpoint (the gripper axis).
  void capture(drivers::Camera& camera, perception::Perception& perception);
  /// Replaces the gripper operands of `constraints` by remembered pixels. Each constraint's
  /// first object operand gives the depth (median, perceived now) the grasp point is moved to;
  /// without it, or before any capture, the remembered pixels or the operands stay as they are.
  void fixHeld(std::vector<ConstraintSpec>& constraints, drivers::Camera& camera,
               perception::Perception& perception) const;
  void clear();

 private:
  std::map<std::string, std::vector<perception::Point2>> pixels_;
  std::optional<std::array<double, 2>> axis_;
};

/// Servo concurrent constraints (one is a single constraint node; several are a parallel).
class ServoAction final : public Action {
 public:
  ServoAction(ActionContext ctx, std::vector<ConstraintSpec> constraints,
              ControllerOptions options);
  void start() override;
  StepStatus step() override;
  void halt() override;
  std::string name() const override;
  const ControlReport& report() const { return controller_.report(); }
  ServoSnapshot snapshot() const { return controller_.snapshot(); }

 private:
  std::vector<ConstraintSpec> constraints_;
  UibvsController controller_;
};

/// Close the gripper; Success when the fingers stop on an object before closing fully.
class GraspAction final : public Action {
 public:
  explicit GraspAction(ActionContext ctx) : ctx_(ctx) {}
  void start() override {}
  StepStatus step() override;
  void halt() override;
  std::string name() const override { return "grasp"; }

 private:
  ActionContext ctx_;
};

/// Open the gripper fully.
class ReleaseAction final : public Action {
 public:
  explicit ReleaseAction(ActionContext ctx) : ctx_(ctx) {}
  void start() override {}
  StepStatus step() override;
  void halt() override;
  std::string name() const override { return "release"; }

 private:
  ActionContext ctx_;
};

/// Depth (m) of a finger tip in a depth image: the farthest finger pixel just below its top
/// edge in the image (the tip end); none when fewer than three finger pixels are seen there.
std::optional<double> fingerTipDepth(const cv::Mat& depth, const perception::Point2& tip);

struct ApproachOptions {
  std::string object;
  enum class Path { Grasp, Down } path = Path::Grasp;
  double reach = 0.01;
  double clearance = 0.006;
  double speed = 0.08;        ///< m/s, the cap of the commanded tool speed
  double acceleration = 0.4;  ///< m/s^2, the cap of its change (and of the braking)
  double gain = 4.0;          ///< 1/s: fraction of the remaining distance commanded per second
  double tolerance = 0.001;   ///< m from the goal for Success
  /// Under this remaining distance (m) the goal is no longer corrected from the image: the
  /// object fills the view and the fingers hide its top; the tool finishes on odometry.
  double blindDistance = 0.01;
  /// A measurement this far (m) from the filtered goal is an outlier (a depth hole, a flipped
  /// segmentation), unless three in a row agree.
  double outlierDistance = 0.02;
  double smoothing = 0.35;  ///< weight of a new measurement in the filtered goal
  /// The goal across the tool axis is taken from the first frames (averaged over this many);
  /// after them a frame measures only the depth along the axis.
  int lateralFrames = 4;
  double timeout = 20;  ///< s on the clock
  int lostFrames = 8;   ///< frames without a measurement before the goal is known: Failure
};

/// Move towards a perceived object, closed-loop on the depth image. `Grasp`: the finger tips
/// (seen in the image, located by depth) go to the middle of the object's top surface, `reach`
/// metres further along the tool axis; servoing beforehand has aligned the object with the
/// fingers, so this last move is short. `Down`: straight along the tool axis until the finger
/// tips are `reach` metres past the object's nearest surface (negative: above it; for placing
/// over a container aligned by servoing). The tips never go closer than `clearance` to the
/// surface around the object. Every new frame measures the goal again (depth is noisy and has
/// holes: a missing or outlying measurement is skipped and the goal, kept in the base frame,
/// carries over on the arm's odometry); each step commands a tool twist towards the filtered
/// goal within the speed and acceleration caps, braking so it stops there. Assumes the
/// camera's axes are parallel to the tool's (eye-in-hand mount).
class ApproachAction final : public Action {
 public:
  ApproachAction(ActionContext ctx, ApproachOptions options)
      : ctx_(ctx), options_(std::move(options)) {}
  void start() override;
  StepStatus step() override;
  void halt() override;
  std::string name() const override { return "approach(" + options_.object + ")"; }
  /// Frames that measured the goal, and those skipped (no depth there, or an outlier).
  int measurements() const { return measurements_; }
  int skippedFrames() const { return skipped_; }

 private:
  /// The goal's offset from the tool in the tool frame, from the current frame; empty (with
  /// `reason_` saying why) when this frame cannot tell.
  std::optional<std::array<double, 3>> measure(const drivers::Frame& f);
  StepStatus fail(std::string why);

  ActionContext ctx_;
  ApproachOptions options_;
  bool started_ = false, haveGoal_ = false, blind_ = false;
  std::array<double, 3> goal_{0, 0, 0};       ///< base frame
  std::array<double, 3> candidate_{0, 0, 0};  ///< base frame, of rejected measurements
  std::array<double, 3> velocity_{0, 0, 0};   ///< last commanded, tool frame
  std::optional<double> tipDepth_;            ///< finger tips' depth (fixed in the camera frame)
  /// Recent tool poses (base frame) by clock time, to place a lagging frame's measurement.
  std::deque<std::pair<double, drivers::Pose>> history_;
  double startTime_ = 0, lastCommand_ = 0;
  long lastSequence_ = -1;
  int measurements_ = 0, skipped_ = 0, lost_ = 0, rejected_ = 0, tipFrames_ = 0;
};

/// Move back along the tool axis by `distance` metres; or, with a direction, move `distance`
/// metres along that unit vector in the given frame (e.g. pulling a drawer open along its
/// slide, which the task knows in the robot's base frame).
class RetreatAction final : public Action {
 public:
  RetreatAction(ActionContext ctx, double distance, double speed = 0.1)
      : ctx_(ctx), distance_(distance), speed_(speed) {}
  RetreatAction(ActionContext ctx, double distance, std::array<double, 3> direction,
                drivers::ReferenceFrame frame, double speed = 0.1)
      : ctx_(ctx), distance_(distance), speed_(speed), direction_(direction), frame_(frame) {}
  void start() override {}
  StepStatus step() override;
  void halt() override;
  std::string name() const override { return "retreat"; }

 private:
  ActionContext ctx_;
  double distance_, speed_;
  std::array<double, 3> direction_{0, 0, -1};
  drivers::ReferenceFrame frame_ = drivers::ReferenceFrame::Tool;
};

}  // namespace rkg::executor::control
