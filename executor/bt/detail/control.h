// SPDX-License-Identifier: MIT
// Built-in control nodes: sequence and fallback (with memory and reactive), parallel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "executor/bt/node.h"

namespace rkg::executor::bt::detail {

/// Sequence and fallback, which are duals: both tick their children left to right and move on
/// while a child returns `continueOn` (Success for a sequence, Failure for a fallback); the
/// first other completed status ends the node with that status; if every child continued the
/// node returns `continueOn`.
///   with memory: a Running child is resumed on the next tick, the children before it are not
///                ticked again until the node completes or is halted;
///   reactive:    every tick starts again from the first child; when a child returns Running,
///                every other child is halted (a later child that was running before is
///                interrupted because an earlier one changed its mind).
/// On completion or halt, running children are halted and the rest reset.
class ChainNode final : public Node {
 public:
  ChainNode(Status continueOn, bool reactive);

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override;
  Status finish(TickContext& ctx, Status result);

  Status continueOn_;
  bool reactive_;
  std::size_t current_ = 0;
};

/// Ticks every child that has not completed in the current run, left to right, and counts
/// results: Success once `successThreshold` children succeeded, Failure once
/// `failureThreshold` failed or success became impossible; otherwise Running. The thresholds
/// are checked after each child, so the remaining children are not ticked once one is met.
/// Completed children keep their result (and are not ticked) until the node completes.
class ParallelNode final : public Node {
 public:
  ParallelNode(std::size_t successThreshold, std::size_t failureThreshold);

 private:
  Status onTick(TickContext& ctx) override;
  void onHalt(TickContext& ctx) override;
  Status finish(TickContext& ctx, Status result);

  std::size_t successThreshold_;
  std::size_t failureThreshold_;
  std::size_t successes_ = 0;
  std::size_t failures_ = 0;
  std::vector<std::uint8_t> completed_;
};

}  // namespace rkg::executor::bt::detail
