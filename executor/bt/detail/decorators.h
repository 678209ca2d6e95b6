// SPDX-License-Identifier: MIT
// Built-in decorators: Inverter, ForceSuccess/ForceFailure, Retry, Repeat, Timeout. Each ticks
// its one child at most once per root tick, so a retry or a repetition starts on the next tick.
#pragma once

#include <cstdint>

#include "executor/bt/clock.h"
#include "executor/bt/node.h"

namespace rkg::executor::bt::detail {

/// Success ⇄ Failure; Running passes through.
class InverterNode final : public Node {
 public:
  InverterNode();

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override { haltChild(ctx, 0); }
};

/// Returns `forced` whenever the child completes; Running passes through.
class ForceStatusNode final : public Node {
 public:
  explicit ForceStatusNode(Status forced);

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override { haltChild(ctx, 0); }
  Status forced_;
};

/// Gives the child up to `attempts` runs (a negative count: unlimited). A failed run with
/// attempts left returns Running and the child starts afresh on the next tick.
class RetryNode final : public Node {
 public:
  explicit RetryNode(std::int64_t attempts);

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override;
  std::int64_t attempts_;
  std::int64_t failed_ = 0;
};

/// Runs the child `cycles` times (a negative count: forever) while it succeeds; a success with
/// cycles left returns Running and the next cycle starts on the next tick. A failure ends it.
class RepeatNode final : public Node {
 public:
  explicit RepeatNode(std::int64_t cycles);

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override;
  std::int64_t cycles_;
  std::int64_t done_ = 0;
};

/// Fails (halting the child) when the child is still running `limit` after the decorator's
/// first tick of this run, measured on the tree's clock at tick starts. The check happens
/// before the child is ticked, so a tick at or past the deadline does not tick the child.
class TimeoutNode final : public Node {
 public:
  explicit TimeoutNode(Clock::Duration limit);

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override;
  Clock::Duration limit_;
  Clock::TimePoint start_{};
  bool started_ = false;
};

}  // namespace rkg::executor::bt::detail
