// SPDX-License-Identifier: MIT
// The robot action node types of the behaviour tree (Servo, Approach, Grasp, Release,
// Retreat) over a RobotSession, and the parsing of their parameters.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "executor/bt/registry.h"
#include "executor/control/constraints.h"
#include "executor/robot/robot_session.h"

namespace rkg::executor::robot {

/// Registers the robot action types on `registry`; the nodes act through `session` (which must
/// outlive every tree built from the registry). Types and parameters (all optional unless
/// marked; `targets` and `features` are accepted everywhere they occur in task graphs and are
/// informational here):
///   Servo (alias ServoConstraint): `constraint` p2p|p2l|l2l|par (required; a task graph says
///     it with the node's class), `points` (required) two operands "A B", each
///     `object.feature` (perceived; `gripper.grasp_point`, `pen.axis`, ...), `u,v` (a fixed
///     pixel) or `u1,v1,u2,v2` (a fixed line), `tolerance` px, `weight`, `axes` ("vx vy wz"),
///     `timeout` s, `targets`, `features`.
///   Approach: `object` (required), `path` grasp|down (default: down while holding an object,
///     else grasp), `reach` m (default: grasp half the object's perceived height, at least 1 cm;
///     down: 3.5 cm more than the held object reaches below the finger tips, as a negative
///     reach, i.e. above the container's rim), `clearance` m, `speed` m/s, `targets`.
///   Grasp, Release: `object`, `targets` (informational).
///   Retreat: `distance` m (default 0.2 while holding an object, else 0.1), `speed` m/s,
///     `direction` "x y z" (default "0 0 -1": back along the tool axis) in `frame` tool|base
///     (e.g. pulling a drawer along its slide, known in the base frame).
/// Servo nodes running at the same time are stacked into one controller (RobotSession). A
/// failed action's reason (lost features, divergence, time-out, driver fault) is the node's
/// lastError; halting a node stops the arm.
void registerRobotActions(bt::NodeRegistry& registry, RobotSession& session);

/// The type names registerRobotActions adds.
std::vector<std::string> robotActionTypes();

/// Parses a Servo node's `points` for constraint `type` into its two operands. Throws
/// bt::BuildError naming the problem.
control::ConstraintSpec parseConstraint(std::string_view type, std::string_view points);

/// The `points` form of a constraint (inverse of parseConstraint for its operands).
std::string formatPoints(const control::ConstraintSpec& constraint);

}  // namespace rkg::executor::robot
