// SPDX-License-Identifier: MIT
// Scenario files as tasks: a control scenario's script becomes a behaviour tree of robot
// action nodes, run through the same Executor, event writer and store as rkgd (`rkg simulate`).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "executor/control/scenario.h"
#include "executor/robot/robot_session.h"
#include "executor/task/task_graph.h"
#include "storage/quad_store.h"

namespace rkg::executor::robot {

/// The tree of a scenario script: sequence -> Sequence, parallel -> Parallel of Servo nodes
/// (all must succeed), constraints -> Servo (constraint, points, tolerance, weight, axes),
/// approach/grasp/release/retreat -> the primitives with the script's parameters. Nodes are
/// named n0, n1, ... in pre-order with their kind (e.g. "n1_servo_par").
bt::NodeSpec scenarioTree(const control::TaskNode& script);

/// The task of a scenario: id `id`, context its name, its scene, the tree, the control mode.
task::TaskDescription scenarioTask(const control::Scenario& scenario, const std::string& id,
                                   const task::Vocabulary& vocabulary,
                                   std::optional<control::ControlMode> mode = std::nullopt,
                                   unsigned seed = 0);

struct SimulateOptions {
  std::optional<control::ControlMode> mode;  ///< overrides the scenario's
  unsigned seed = 0;                         ///< 0: the scene as written
  std::string scenesDir;                     ///< default drivers/scenes
  std::string recordDir;                     ///< camera frames as NNNNN.png
  std::string taskId;                        ///< default sim_<name>_<ms since the epoch>
  std::uint64_t maxTicks = 600;              ///< the task fails after this many ticks
  double tickRate = 1.0;                     ///< Hz
  std::string driver;  ///< the simulator (drivers/factory.h); empty: drivers::defaultDriver()
};

/// What `rkg simulate` prints.
struct SimulateResult {
  bool success = false;   ///< the task Succeeded and the scenario's expectation holds
  std::string simulator;  ///< the driver it ran on ("kinematic", "mujoco")
  std::string state;      ///< Succeeded, Failed, Cancelled
  std::string reason;     ///< the task's message, or the unmet expectation
  std::string taskIri, taskId, historyGraph, knowledgeGraph;
  double virtualSeconds = 0;
  std::uint64_t ticks = 0;  ///< behaviour-tree root ticks
  long simSteps = 0;        ///< 1 kHz simulator steps
  double wallSeconds = 0;
  std::string held;
  std::uint64_t historyQuads = 0;
  std::uint64_t constraintEvents = 0;  ///< kgs:GeometricConstraintEvent-class tick instances
  std::vector<ActionRecord> steps;
  /// One JSON object.
  std::string toJson() const;
};

/// Runs `scenario` as a task: writes its task graph (kgs:Queued) into `store`, runs it with an
/// Executor on a virtual clock, a StoreEventWriter and a RobotSession, and checks the
/// scenario's expectation against the simulator. Throws control::ScenarioError or
/// std::runtime_error for a scenario that cannot be set up.
SimulateResult simulateScenario(const control::Scenario& scenario, storage::QuadStore& store,
                                const SimulateOptions& options = {});

}  // namespace rkg::executor::robot
