// SPDX-License-Identifier: MIT
// Scenario files: a scene, the objects to perceive, a scripted sequence/parallel of constraints
// and primitives, and the expected outcome; and their run in the simulator on the virtual clock.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "executor/control/actions.h"

namespace rkg::executor::control {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One node of a scenario's script. Parallel nodes hold constraints only (they are stacked
/// into one controller); sequences run their children in order and stop at the first failure.
struct TaskNode {
  enum class Kind { Sequence, Parallel, Constraint, Approach, Grasp, Release, Retreat };
  Kind kind = Kind::Sequence;
  std::vector<TaskNode> children;
  ConstraintSpec constraint;
  ApproachOptions approach;
  double distance = 0.1;
  /// Retreat nodes: the unit direction of the move and its frame (default: back along the tool
  /// axis, i.e. (0, 0, -1) in the tool frame).
  std::array<double, 3> direction{0, 0, -1};
  drivers::ReferenceFrame frame = drivers::ReferenceFrame::Tool;
  std::vector<MotorAxis> axes;  ///< constraint/parallel nodes: motor axes (empty: the scenario's)
  std::string describe() const;
};

struct Expectation {
  std::string held;                           ///< object in the gripper at the end
  std::string insideObject, insideContainer;  ///< object resting inside a container at the end
  /// Further (object, container) pairs that must hold at the end (`"inside": [[o, c], ...]`).
  std::vector<std::pair<std::string, std::string>> moreInside;
};

struct Scenario {
  std::string name;
  std::string scene;  ///< scene file, resolved against the scenario's folder, then scenesDir
  ControllerOptions controller;
  /// Models the scenario describes ("objects": [{"name", "color"}]); the other objectNames are
  /// described by perception::describeObject when run.
  std::vector<perception::ObjectModel> objects;
  std::vector<std::string> objectNames;
  TaskNode task;
  Expectation expect;

  /// Parses a scenario document; `baseDir` resolves a relative scene path. Throws ScenarioError.
  static Scenario fromJson(const std::string& text, const std::string& baseDir = ".");
  static Scenario load(const std::string& path);
};

struct RunOptions {
  std::optional<ControlMode> mode;  ///< overrides the scenario's
  unsigned seed = 0;                ///< 0: the scene as written; else randomised poses and noise
  std::string scenesDir;            ///< where scene names resolve when not beside the scenario
  std::string recordDir;  ///< when set, every new camera frame is saved there as NNNNN.png
  std::string driver;     ///< the simulator (drivers/factory.h); empty: the default
};

struct StepRecord {
  std::string name;
  StepStatus status = StepStatus::Running;
  std::string reason;
  double seconds = 0;  ///< virtual
  std::vector<double> finalError;
  /// Servo steps: the explored Jacobian's singular values and the rows pruned as duplicates,
  /// the rank of the kept rows and the number of motor axes.
  std::vector<double> singularValues;
  std::vector<int> prunedRows;
  int rank = 0;
  int axes = 0;
};

struct ScenarioResult {
  bool success = false;  ///< script succeeded and the expectation holds
  bool scriptSucceeded = false;
  std::string simulator;  ///< the driver it ran on ("kinematic", "mujoco")
  std::string reason;
  double virtualSeconds = 0;
  long ticks = 0;  ///< 1 kHz simulator steps
  double wallSeconds = 0;
  std::string held;
  std::string containerOfExpected;
  std::vector<StepRecord> steps;
  /// One JSON object: success, virtual seconds, ticks, steps with their final errors.
  std::string toJson() const;
};

/// Runs a scenario in a fresh simulated workcell (options.driver, drivers/factory.h).
ScenarioResult runScenario(const Scenario& scenario, const RunOptions& options = {});

/// The folder of the scene files shipped with the simulator (drivers/scenes).
std::string defaultScenesDir();

}  // namespace rkg::executor::control
