// SPDX-License-Identifier: MIT
// Uncalibrated image-based visual servoing: stacked constraint errors, an estimated Jacobian
// (exploration + Broyden), damped least squares, velocity and waypoint modes, and the
// convergence / divergence / time-out verdicts, one control step at a time.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "drivers/camera.h"
#include "drivers/clock.h"
#include "drivers/robot_driver.h"
#include "executor/control/constraints.h"
#include "executor/perception/perception.h"

namespace rkg::executor::control {

/// Stops the arm, ignoring a driver that cannot (a faulted arm is already stopped): for halt
/// and clean-up paths, which have nobody to report a failure to.
void stopQuietly(drivers::RobotDriver& robot);

/// The result of one step, as a behaviour-tree action node reports it.
enum class StepStatus { Running, Success, Failure };
const char* stepStatusName(StepStatus s);

/// Velocity: non-blocking tool twists at the control rate. Waypoint: blocking incremental moves.
enum class ControlMode { Velocity, Waypoint };
const char* controlModeName(ControlMode m);
std::optional<ControlMode> parseControlMode(std::string_view name);

/// Tool-frame motion axes the controller may use (its "joints").
enum class MotorAxis { Vx, Vy, Vz, Wx, Wy, Wz };
std::optional<MotorAxis> parseMotorAxis(std::string_view name);
/// "vx" ... "wz".
const char* motorAxisName(MotorAxis a);

struct ControllerOptions {
  ControlMode mode = ControlMode::Velocity;
  std::vector<MotorAxis> axes{MotorAxis::Vx, MotorAxis::Vy, MotorAxis::Wz};
  double rate = 15;               ///< Hz, velocity-mode control steps
  double velocityGain = 1.2;      ///< 1/s: fraction of the error removed per second
  double waypointGain = 0.6;      ///< fraction of the error removed per waypoint
  double damping = 0.02;          ///< of the largest singular value
  double tolerance = 3.0;         ///< px (weighted units) per row
  int convergedFrames = 4;        ///< consecutive frames under tolerance for Success
  double timeout = 40;            ///< s on the driver's clock
  double divergenceFactor = 3.0;  ///< error norm over this times the best so far ...
  int divergenceFrames = 20;      ///< ... for this many frames is a Failure
  int lostFrames = 8;             ///< steps without every feature before Failure
  double maxLinearSpeed = 0.05;   ///< m/s
  double maxAngularSpeed = 0.5;   ///< rad/s
  /// Velocity mode: the commanded twist changes by at most these per second (scaled as a
  /// whole, so its direction is kept), from rest at the start and after every stop.
  double maxLinearAcceleration = 0.5;   ///< m/s^2
  double maxAngularAcceleration = 4.0;  ///< rad/s^2
  double maxLinearStep = 0.02;          ///< m per waypoint
  double maxAngularStep = 0.15;         ///< rad per waypoint
  double exploreLinear = 0.008;         ///< m per exploratory motion
  double exploreAngular = 0.08;         ///< rad per exploratory motion
  double broydenAlpha = 0.5;
  /// Re-acquisition: when an object of the constraints is not in view before servoing begins
  /// (not segmented, or mostly outside the image: e.g. the container left the view while the
  /// wrist turned for a grasp), the camera sweeps
  /// about the tool axis by `searchAngle` steps (+1, -1, +2, -2, +3, -3 of them), then backs off
  /// by `searchStep` m along the tool axis for a wider view and sweeps again, up to
  /// `maxSearchMoves` blocking moves before the run fails.
  double searchAngle = 0.5;
  double searchStep = 0.06;
  int maxSearchMoves = 13;
  /// Waypoint mode: consecutive incremental moves the arm may fail to complete (reach limit)
  /// before the run fails; a partial move is kept and servoing continues from where it ended.
  int maxBlockedMoves = 12;
  /// A frame whose error departs from the Jacobian's prediction by more than this (px, any
  /// row) plus half the predicted change is skipped as a perception outlier, unless the two
  /// frames before were too.
  double outlierPixels = 40;
  /// Rank-deficient stacks: once the Jacobian is explored, a row whose Jacobian row is this
  /// close to parallel (|cos|) to an earlier kept row, and whose error agrees with that row's
  /// as the Jacobian rows do, carries the same information (the parallel-can task's p2l row
  /// and the p2p's v row) and is left out of the step (row pruning; earlier constraints keep
  /// priority). Its error still counts for convergence.
  double duplicateRowCosine = 0.99;
};

/// What a controller run did, for events and tests.
struct ControlReport {
  StepStatus status = StepStatus::Running;
  std::string reason;
  std::vector<double> error;  ///< last stacked error (weighted)
  double errorNorm = 0;
  double elapsed = 0;  ///< s since start on the driver's clock
  int steps = 0;
  int broydenUpdates = 0;
  int explorationMoves = 0;
  int searchMoves = 0;    ///< back-off moves made to bring a missing object into view
  int blockedMoves = 0;   ///< waypoint moves the arm could not complete
  int outlierFrames = 0;  ///< frames skipped because their error jumped (see outlierPixels)
  /// Rows left out of the step as duplicates of earlier ones (indices into `error`).
  std::vector<int> prunedRows;
  /// Singular values of the explored Jacobian (kept rows, motor units) and its rank; the
  /// condition number is the first over the last.
  std::vector<double> singularValues;
  int rank = 0;
};

/// The controller's latest step for a view (rkgd's GET /robot/servo): operand pixels of each
/// constraint, the stacked error and the Jacobian.
struct ServoSnapshot {
  std::string phase;  ///< "idle", "explore", "servo", "done"
  std::vector<MotorAxis> axes;
  std::vector<ConstraintSpec> constraints;
  /// Per constraint: its first and second operand's pixels in the last evaluated frame.
  std::vector<std::pair<std::vector<Point2>, std::vector<Point2>>> operands;
  std::vector<double> error;
  double errorNorm = 0;
  std::vector<double> jacobian;  ///< rows x cols, row-major, px per m or rad
  int rows = 0, cols = 0;
  std::vector<double> singularValues;
  int rank = 0;
  std::vector<int> prunedRows;
};

/// Drives a set of concurrent constraints to zero. The shape is a stateful action:
/// `start` (on start), `step` (on running, call repeatedly), `halt` (on halted). `step` does
/// nothing until a new camera frame and the next control period arrive, so it may be ticked
/// faster than the control rate. Driver faults and lost features end in Failure, never throw.
class UibvsController {
 public:
  UibvsController(drivers::RobotDriver& robot, drivers::Camera& camera, drivers::Clock& clock,
                  perception::Perception& perception, ControllerOptions options = {});
  ~UibvsController();

  /// Begins servoing `constraints` (stacked in order): resets the run and explores the
  /// Jacobian unless one of matching shape is kept from the previous run.
  void start(std::vector<ConstraintSpec> constraints);
  StepStatus step();
  /// Stops the arm; the run ends in Failure ("halted") unless it had already finished.
  void halt();
  /// Steps until the run ends, sleeping on the clock between velocity-mode steps.
  StepStatus run();

  const ControlReport& report() const;
  const ControllerOptions& options() const;
  /// The stacked error of the current frame, recomputed from perception (weighted rows);
  /// empty when a feature is missing.
  std::vector<double> currentError() const;
  /// Row-major copy of the current Jacobian estimate (rows x axes), in px per m or rad.
  std::vector<double> jacobian() const;
  /// Keep the Jacobian between runs with the same rows and axes (skips exploration).
  void setReuseJacobian(bool reuse);
  ServoSnapshot snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rkg::executor::control
