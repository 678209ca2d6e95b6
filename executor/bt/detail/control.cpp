// SPDX-License-Identifier: MIT
// Sequence, fallback and parallel.
#include "executor/bt/detail/control.h"

namespace rkg::executor::bt::detail {

ChainNode::ChainNode(Status continueOn, bool reactive)
    : Node(NodeKind::Control, Routing::Sequential), continueOn_(continueOn), reactive_(reactive) {}

Status ChainNode::onTick(TickContext& ctx) {
  const std::size_t n = childCount();
  for (std::size_t i = reactive_ ? 0 : current_; i < n; ++i) {
    const Status s = tickChild(ctx, i);
    if (s == Status::Running) {
      if (reactive_) {
        for (std::size_t j = 0; j < n; ++j) {
          if (j != i) haltChild(ctx, j);
        }
      }
      current_ = i;
      return Status::Running;
    }
    if (s != continueOn_) return finish(ctx, s);
  }
  return finish(ctx, continueOn_);
}

Status ChainNode::finish(TickContext& ctx, Status result) {
  haltChildren(ctx);
  current_ = 0;
  return result;
}

void ChainNode::onHalt(TickContext& ctx) { finish(ctx, Status::Idle); }

ParallelNode::ParallelNode(std::size_t successThreshold, std::size_t failureThreshold)
    : Node(NodeKind::Control, Routing::Concurrent),
      successThreshold_(successThreshold),
      failureThreshold_(failureThreshold) {}

Status ParallelNode::onTick(TickContext& ctx) {
  const std::size_t n = childCount();
  completed_.resize(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (completed_[i] == 0) {
      const Status s = tickChild(ctx, i);
      if (s == Status::Success) {
        completed_[i] = 1;
        ++successes_;
      } else if (s == Status::Failure) {
        completed_[i] = 1;
        ++failures_;
      }
    }
    if (successes_ >= successThreshold_) return finish(ctx, Status::Success);
    if (failures_ >= failureThreshold_ || n - failures_ < successThreshold_) {
      return finish(ctx, Status::Failure);
    }
  }
  return Status::Running;
}

Status ParallelNode::finish(TickContext& ctx, Status result) {
  haltChildren(ctx);
  successes_ = 0;
  failures_ = 0;
  completed_.assign(childCount(), 0);
  return result;
}

void ParallelNode::onHalt(TickContext& ctx) { finish(ctx, Status::Idle); }

}  // namespace rkg::executor::bt::detail
