// SPDX-License-Identifier: MIT
// Inverter, ForceSuccess/ForceFailure, Retry, Repeat and Timeout.
#include "executor/bt/detail/decorators.h"

namespace rkg::executor::bt::detail {

InverterNode::InverterNode() : Node(NodeKind::Decorator, Routing::Single) {}

Status InverterNode::onTick(TickContext& ctx) {
  const Status s = tickChild(ctx, 0);
  if (s == Status::Running) return s;
  haltChild(ctx, 0);
  return s == Status::Success ? Status::Failure : Status::Success;
}

ForceStatusNode::ForceStatusNode(Status forced)
    : Node(NodeKind::Decorator, Routing::Single), forced_(forced) {}

Status ForceStatusNode::onTick(TickContext& ctx) {
  const Status s = tickChild(ctx, 0);
  if (s == Status::Running) return s;
  haltChild(ctx, 0);
  return forced_;
}

RetryNode::RetryNode(std::int64_t attempts)
    : Node(NodeKind::Decorator, Routing::Single), attempts_(attempts) {}

Status RetryNode::onTick(TickContext& ctx) {
  const Status s = tickChild(ctx, 0);
  if (s == Status::Running) return s;
  haltChild(ctx, 0);
  if (s == Status::Success) {
    failed_ = 0;
    return Status::Success;
  }
  ++failed_;
  if (attempts_ < 0 || failed_ < attempts_) return Status::Running;
  failed_ = 0;
  return Status::Failure;
}

void RetryNode::onHalt(TickContext& ctx) {
  haltChild(ctx, 0);
  failed_ = 0;
}

RepeatNode::RepeatNode(std::int64_t cycles)
    : Node(NodeKind::Decorator, Routing::Single), cycles_(cycles) {}

Status RepeatNode::onTick(TickContext& ctx) {
  const Status s = tickChild(ctx, 0);
  if (s == Status::Running) return s;
  haltChild(ctx, 0);
  if (s == Status::Failure) {
    done_ = 0;
    return Status::Failure;
  }
  ++done_;
  if (cycles_ < 0 || done_ < cycles_) return Status::Running;
  done_ = 0;
  return Status::Success;
}

void RepeatNode::onHalt(TickContext& ctx) {
  haltChild(ctx, 0);
  done_ = 0;
}

TimeoutNode::TimeoutNode(Clock::Duration limit)
    : Node(NodeKind::Decorator, Routing::Single), limit_(limit) {}

Status TimeoutNode::onTick(TickContext& ctx) {
  if (!started_) {
    start_ = ctx.now();
    started_ = true;
  }
  if (ctx.now() - start_ >= limit_) {
    haltChild(ctx, 0);
    started_ = false;
    return Status::Failure;
  }
  const Status s = tickChild(ctx, 0);
  if (s != Status::Running) {
    haltChild(ctx, 0);
    started_ = false;
  }
  return s;
}

void TimeoutNode::onHalt(TickContext& ctx) {
  haltChild(ctx, 0);
  started_ = false;
}

}  // namespace rkg::executor::bt::detail
