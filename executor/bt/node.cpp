// SPDX-License-Identifier: MIT
// The bookkeeping every node shares: status, trace records and halting.
#include "executor/bt/node.h"

#include "executor/bt/errors.h"

namespace rkg::executor::bt {

Node::Node(NodeKind kind, Routing routing) : kind_(kind), routing_(routing) {}

Node::~Node() = default;

Status Node::tick(TickContext& ctx) {
  TickTrace* trace = ctx.trace_;
  const RecordIndex rec = trace != nullptr ? trace->open(*this) : kNoRecord;
  threw_ = false;
  inTick_ = true;
  const Status s = onTick(ctx);
  inTick_ = false;
  if (s == Status::Idle) {
    throw TickError("node '" + name_ + "' (" + type_ + ") returned Idle from a tick");
  }
  status_ = s;
  if (trace != nullptr) trace->close(rec, s, threw_);
  return s;
}

void Node::halt(TickContext& ctx) {
  // inTick_ is still set on the nodes an exception unwound through (see Tree::tick).
  if (status_ == Status::Running || inTick_) {
    inTick_ = false;
    onHalt(ctx);
    if (ctx.trace_ != nullptr) ctx.trace_->halted(*this);
  }
  status_ = Status::Idle;
}

void Node::haltChildren(TickContext& ctx, std::size_t from) {
  for (std::size_t i = from; i < children_.size(); ++i) children_[i]->halt(ctx);
}

Status Node::failWith(std::string message) {
  lastError_ = std::move(message);
  threw_ = true;
  return Status::Failure;
}

}  // namespace rkg::executor::bt
