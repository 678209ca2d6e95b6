// SPDX-License-Identifier: MIT
// Conditions, simple actions and stateful actions.
#include "executor/bt/leaves.h"

#include <exception>

namespace rkg::executor::bt {

ConditionNode::ConditionNode(Predicate predicate)
    : Node(NodeKind::Condition, Routing::None), predicate_(std::move(predicate)) {}

Status ConditionNode::onTick(TickContext& ctx) {
  try {
    return predicate_(ctx, params()) ? Status::Success : Status::Failure;
  } catch (const std::exception& e) {
    return failWith(e.what());
  }
}

ActionNode::ActionNode(TickFn tick, HaltFn halt)
    : Node(NodeKind::Action, Routing::None), tick_(std::move(tick)), halt_(std::move(halt)) {}

Status ActionNode::onTick(TickContext& ctx) {
  try {
    return tick_(ctx, params());
  } catch (const std::exception& e) {
    return failWith(e.what());
  }
}

void ActionNode::onHalt(TickContext& ctx) {
  if (halt_) halt_(ctx, params());
}

StatefulActionNode::StatefulActionNode(std::unique_ptr<StatefulAction> action)
    : Node(NodeKind::Action, Routing::None), action_(std::move(action)) {}

Status StatefulActionNode::onTick(TickContext& ctx) {
  try {
    return status() == Status::Running ? action_->onRunning(ctx) : action_->onStart(ctx);
  } catch (const std::exception& e) {
    return failWith(e.what());
  }
}

void StatefulActionNode::onHalt(TickContext& ctx) { action_->onHalted(ctx); }

}  // namespace rkg::executor::bt
