// SPDX-License-Identifier: MIT
// The robot behind the executor's action nodes: one workcell (a driver from the factory behind
// the safety layer, camera, perception) whose world advances between behaviour-tree ticks.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/factory.h"
#include "executor/control/actions.h"
#include "executor/executor.h"

namespace rkg::executor::robot {

/// How a session builds its worlds and what Servo nodes default to.
struct SessionOptions {
  /// Where scene names resolve (default: control::defaultScenesDir(), i.e. drivers/scenes).
  std::string scenesDir;
  /// The world of a task that names no scene, when it has every object the task's tree names;
  /// otherwise the first scene of scenesDir (by name) that has them is used.
  std::string defaultScene = "marker_pen.json";
  /// Controller defaults of Servo nodes (gains, rate, tolerance, axes); a task's control mode
  /// overrides `mode`.
  control::ControllerOptions controller;
  /// Appearance models of objects, before what perception::describeObject says about them.
  std::vector<perception::ObjectModel> objects;
  /// When set, every new camera frame is saved there as NNNNN.png.
  std::string recordDir;
  /// The driver of every world (drivers/factory.h: "kinematic", "mujoco", "kortex"); empty:
  /// drivers::defaultDriver().
  std::string driver;
  /// Kortex: the arm's address.
  std::string robotAddress;
  /// The safety envelope of the arm (watchdog, caps, workspace box, joint margins).
  drivers::safety::SafetyLimits safety = drivers::safety::SafetyLimits::gen3();
  /// Keep a copy of the state, the newest camera frame and the servo view for other threads
  /// (robotStatus, cameraJpeg, servoView: rkgd's /robot routes) at every control step.
  bool publish = false;
};

/// The robot's state for other threads (GET /robot), copied at every control step.
struct RobotStatus {
  std::string driver;  ///< the session's driver (also before a world is open)
  /// "closed" (no world open), "idle", "moving" (an action runs), "estop", "fault".
  std::string state = "closed";
  bool estop = false;
  std::string fault = "none";  ///< drivers::faultName
  std::string faultReason;
  double time = 0;  ///< s on the world's clock
  std::string scene;
  std::vector<double> jointPositions, jointVelocities;  ///< rad, rad/s
  std::array<double, 3> toolPosition{0, 0, 0};          ///< m, base frame
  std::array<double, 4> toolOrientation{1, 0, 0, 0};    ///< w, x, y, z
  double gripper = 0;                                   ///< 0 open .. 1 closed
  std::vector<std::string> running;                     ///< nodes of running actions
  long watchdogTrips = 0;
  double watchdogAt = -1, restAt = -1;  ///< the last watchdog expiry, the arm at rest after it
  double estopAt = -1, stoppedAt = -1;  ///< the stop applied, the arm at rest after it
  double stalledAt = -1;                ///< when the test hook last stalled the control loop
};

/// The servo controller's latest step, for the console (GET /robot/servo).
struct ServoView {
  bool active = false;
  std::string phase;  ///< "explore", "servo", "done"
  double time = 0;
  std::vector<std::string> axes;
  struct Constraint {
    std::string type, description;
    std::vector<std::array<double, 2>> first, second;  ///< operand pixels (u, v)
    std::vector<double> error;                         ///< its weighted rows
  };
  std::vector<Constraint> constraints;
  double errorNorm = 0;
  std::vector<double> jacobian;  ///< rows x cols, row-major, px per m or rad
  int rows = 0, cols = 0;
  std::vector<double> singularValues;
  int rank = 0;
  std::vector<int> prunedRows;  ///< rows left out of the step as linearly dependent
};

/// What one action node did (for `rkg simulate` and tests).
struct ActionRecord {
  std::string node;         ///< the behaviour-tree node's name
  std::string description;  ///< e.g. "par(gripper.slot, pen.axis)", "approach(pen)"
  control::StepStatus status = control::StepStatus::Running;
  std::string reason;
  double begin = 0;                ///< virtual seconds of the world when the node started
  double seconds = 0;              ///< virtual seconds until it finished
  std::vector<double> finalError;  ///< servo nodes: this node's rows of the stacked error
};

/// Owns the robot's workcell (from drivers::openWorkcell) and advances its world.
///
/// Tick model (paper §IV): the behaviour tree ticks at the task's rate (default 1 Hz). A tick
/// only starts, polls or halts actions; nothing moves during it. Between two ticks the executor
/// calls advance(period) once, and the session runs the world for one tick period: the running
/// actions perform their control steps (velocity mode: a UIBVS step per camera frame at the
/// controller's rate, 15 Hz by default; waypoint mode: blocking incremental moves) while the
/// simulator integrates at 1 kHz on its virtual clock. Servo nodes running at the same time
/// (the children of a Parallel) are stacked into ONE controller, so parallel constraints move
/// the arm together and the world is stepped once per period, never per node. A blocking move
/// that outlasts the period puts the world ahead of the tree's clock; later periods then run
/// only until the world's time catches up. Finished actions report at the next tick.
class RobotSession final : public executor::TaskEnvironment {
 public:
  using ActionId = std::uint64_t;
  /// Makes a primitive on the session's world; called once when the node starts.
  using PrimitiveFactory =
      std::function<std::unique_ptr<control::Action>(const control::ActionContext&)>;

  explicit RobotSession(SessionOptions options = {});
  ~RobotSession() override;
  RobotSession(const RobotSession&) = delete;
  RobotSession& operator=(const RobotSession&) = delete;

  // ---------------------------------------------------------------- the world

  /// Opens a fresh world: scene `scene` (a file of scenesDir, or a path) randomised by `seed`
  /// (0: as written). Forgets running actions. Throws std::runtime_error naming the scene.
  void openScene(const std::string& scene, unsigned seed = 0);
  bool isOpen() const;
  /// The scene file of the open world ("" when none).
  const std::string& scenePath() const;
  /// The scene `task` runs in: its own, else the default scene when it has every object the
  /// tree names, else the first scene of scenesDir that has them all, else the default.
  std::string chooseScene(const task::TaskDescription& task) const;
  /// Whether `tree` has a robot action node (robotActionTypes()); tasks without one get no
  /// world.
  static bool usesRobot(const bt::NodeSpec& tree);
  /// The names the tree's parameters give to scene objects (points, object), gripper excluded.
  static std::vector<std::string> objectNames(const bt::NodeSpec& tree);
  /// The open world (throws std::runtime_error when none is open).
  drivers::Workcell& workcell();
  /// Seconds of the world's clock, and its simulator steps.
  double now() const;
  long simSteps() const;
  /// Object in the gripper (the simulator's ground truth, for checks and reports; empty on a
  /// real arm).
  std::string heldObject() const;
  /// Whether `object` rests inside `container` (ground truth, for checks and reports).
  bool isInside(const std::string& object, const std::string& container) const;
  /// Controller defaults for Servo nodes (e.g. a scenario's).
  void setControllerDefaults(const control::ControllerOptions& options);
  const control::ControllerOptions& controllerDefaults() const;
  void setObjectModels(std::vector<perception::ObjectModel> models);
  void setRecordDir(std::string dir);
  /// The driver of worlds opened from now on (see SessionOptions::driver).
  void setDriver(std::string driver);
  const std::string& driver() const;

  // ---------------------------------------------------------------- other threads

  /// Latches an emergency stop: the arm stops at the next simulator step (a real arm: at
  /// once), running actions fail with "emergency stop", advance() then throws so the task
  /// fails with that reason, and beginTask refuses tasks until releaseEmergencyStop().
  void requestEmergencyStop();
  void releaseEmergencyStop();
  bool emergencyStopped() const;
  /// The state as of the last control step (needs SessionOptions::publish for the arm's).
  RobotStatus robotStatus() const;
  /// The newest camera frame as JPEG (empty before the first; needs publish).
  std::vector<unsigned char> cameraJpeg(int quality = 85) const;
  ServoView servoView() const;
  /// Test hooks: the control loop makes no step for `seconds` of the world's clock while the
  /// world runs on (a stalled executor, for the watchdog); a driver fault at the next step.
  void stallControl(double seconds);
  void injectFault(drivers::Fault fault, std::string why);

  // ---------------------------------------------------------------- TaskEnvironment

  /// Opens the task's world (chooseScene, its seed), sets the control mode from
  /// kgs:WaypointControl / kgs:VelocityControl, clears the records.
  void beginTask(const task::TaskDescription& task) override;
  /// Runs the world for one tick period (see the class comment).
  void advance(std::chrono::nanoseconds period) override;
  /// Halts whatever still runs and stops the arm; the world stays open for inspection.
  void endTask(const task::TaskDescription& task, bool succeeded) override;
  /// advance() in seconds.
  void advanceSeconds(double seconds);

  // ---------------------------------------------------------------- for action nodes

  /// Servo settings of one node beyond its constraints.
  struct ServoSettings {
    std::vector<control::MotorAxis> axes;  ///< empty: the controller default
    std::optional<double> timeout;         ///< s
  };
  /// Starts servoing `constraints` (stacked with those of every other servo node running at
  /// the same time). Gripper operands become the gripper's fixed pixels while an object is
  /// held (eye-in-hand: the gripper does not move in the image, and the held object hides it).
  ActionId startServo(std::string node, std::vector<control::ConstraintSpec> constraints,
                      ServoSettings settings);
  /// Starts a primitive (grasp, release, approach, retreat) made by `make` on this world.
  ActionId startPrimitive(std::string node, std::string description, const PrimitiveFactory& make);

  struct ActionState {
    control::StepStatus status = control::StepStatus::Running;
    std::string reason;
  };
  /// Running until the world finished the action; then its result (it stays available until
  /// the node is halted or the task ends).
  ActionState state(ActionId id) const;
  /// Interrupts an action: stops the arm if it was moving for it. Idempotent.
  void halt(ActionId id);

  /// One per action started since the task began, in start order.
  const std::vector<ActionRecord>& records() const;

  // ---------------------------------------------------------------- perception facts

  /// Whether the gripper is closed on something (its fingers stopped before closing fully).
  bool holding();
  /// Height (m) of `object` above the surface around it, from the depth image, when seen.
  std::optional<double> objectHeight(const std::string& object);
  /// How far the held object reaches below the finger tips (m), as estimated at its grasp.
  double heldExtent() const;
  void setHeldExtent(double metres);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rkg::executor::robot
