// SPDX-License-Identifier: MIT
// The robot behind the executor's action nodes: one simulated workcell (driver, camera,
// perception, scene) whose world advances between behaviour-tree ticks, in one place.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "executor/control/actions.h"
#include "executor/executor.h"

namespace rkg::drivers::sim {
class SimWorld;
}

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
  /// Appearance models that replace the scene's nominal colour for an object.
  std::vector<perception::ObjectModel> objects;
  /// When set, every new camera frame is saved there as NNNNN.png.
  std::string recordDir;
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

/// Owns the simulated robot and advances its world.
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
  drivers::sim::SimWorld& world();
  /// Virtual seconds of the world's clock, and its 1 kHz steps.
  double now() const;
  long simSteps() const;
  /// Object in the gripper (the simulator's ground truth, for checks and reports).
  std::string heldObject() const;
  /// Whether `object` rests inside `container` (ground truth, for checks and reports).
  bool isInside(const std::string& object, const std::string& container) const;
  /// Controller defaults for Servo nodes (e.g. a scenario's).
  void setControllerDefaults(const control::ControllerOptions& options);
  const control::ControllerOptions& controllerDefaults() const;
  void setObjectModels(std::vector<perception::ObjectModel> models);
  void setRecordDir(std::string dir);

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
