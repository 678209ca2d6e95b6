// SPDX-License-Identifier: MIT
// Leaf nodes: conditions, simple actions, and stateful actions for anything that takes time.
#pragma once

#include <functional>
#include <memory>

#include "executor/bt/node.h"

namespace rkg::executor::bt {

/// Checks something and never runs: Success if the predicate holds, else Failure.
/// An exception from the predicate is a Failure; its message is in lastError().
class ConditionNode final : public Node {
 public:
  using Predicate = std::function<bool(TickContext&, const NodeParams&)>;
  explicit ConditionNode(Predicate predicate);

 private:
  Status onTick(TickContext& ctx) override;
  Predicate predicate_;
};

/// An action given by a function that is called on every tick and may return Running; `halt`
/// (optional) is called when the node is halted while Running. Exceptions are Failures.
class ActionNode final : public Node {
 public:
  using TickFn = std::function<Status(TickContext&, const NodeParams&)>;
  using HaltFn = std::function<void(TickContext&, const NodeParams&)>;
  explicit ActionNode(TickFn tick, HaltFn halt = {});

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override;
  TickFn tick_;
  HaltFn halt_;
};

/// The behaviour of a long-running action (a constraint being servoed, a gripper closing),
/// in the shape of BehaviorTree.CPP's StatefulActionNode.
class StatefulAction {
 public:
  virtual ~StatefulAction() = default;
  /// The first tick of a run (the node was Idle or had completed). Return Running to be
  /// ticked again through onRunning, or the result if the action is already done.
  virtual Status onStart(TickContext& ctx) = 0;
  /// Every later tick of a run while the action returned Running.
  virtual Status onRunning(TickContext& ctx) = 0;
  /// The run was interrupted while Running: stop the motion, release what was acquired.
  /// Called exactly once per interruption, never after the action completed by itself.
  virtual void onHalted(TickContext& ctx) = 0;
};

/// Runs a StatefulAction. An exception from onStart or onRunning ends the run as a Failure
/// (the message in lastError()); onHalted is not called for it.
class StatefulActionNode final : public Node {
 public:
  explicit StatefulActionNode(std::unique_ptr<StatefulAction> action);
  StatefulAction& action() { return *action_; }
  const StatefulAction& action() const { return *action_; }

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override;
  std::unique_ptr<StatefulAction> action_;
};

}  // namespace rkg::executor::bt
