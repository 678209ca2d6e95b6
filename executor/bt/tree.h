// SPDX-License-Identifier: MIT
// A built behaviour tree: the root tick, cancellation, the blackboard and the tick observer.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "executor/bt/blackboard.h"
#include "executor/bt/clock.h"
#include "executor/bt/node.h"
#include "executor/bt/spec.h"
#include "executor/bt/trace.h"

namespace rkg::executor::bt {

struct TreeOptions {
  /// The time source for time-outs and trace times; the steady clock when null. Must outlive
  /// the tree.
  const Clock* clock = nullptr;
  /// Receives every tick's trace; none when null (then no trace is recorded at all).
  TickObserver* observer = nullptr;
};

/// Owns the nodes of one tree. Not synchronised: tick, halt and the blackboard belong to one
/// thread (the executor's); another thread asks that thread to cancel.
class Tree {
 public:
  Tree(Tree&&) noexcept;
  Tree& operator=(Tree&&) noexcept;
  ~Tree();

  /// One root tick; returns the root's status. Ticking again after Success or Failure starts
  /// a new run. If a node throws out of the tick (only engine contract violations do; leaves
  /// turn exceptions into Failure), the tree is halted and the exception passed on.
  Status tick();
  /// Cancels: halts every running node (each onHalt exactly once) and reports the halts to
  /// the observer's onHalt. Afterwards the tree is Idle and may be ticked again from scratch.
  void halt();

  /// The root's status after the last tick (Idle before the first one and after halt()).
  Status status() const { return root_->status(); }
  /// How many root ticks have run; also the index the next tick will carry.
  std::uint64_t tickCount() const { return ticks_; }

  Blackboard& blackboard() { return blackboard_; }
  const Blackboard& blackboard() const { return blackboard_; }
  const Clock& clock() const { return *clock_; }
  void setObserver(TickObserver* observer) { observer_ = observer; }
  TickObserver* observer() const { return observer_; }

  const Node& root() const { return *root_; }
  /// Every node by id (pre-order; nodes()[0] is the root).
  std::span<const Node* const> nodes() const { return nodes_; }
  const Node* find(std::string_view name) const;
  /// The description of this tree (names as assigned), which builds an identical tree.
  NodeSpec spec() const;

 private:
  friend class NodeRegistry;
  Tree(std::unique_ptr<Node> root, std::vector<const Node*> nodes, TreeOptions options);
  TickContext context(Clock::TimePoint now);

  std::unique_ptr<Node> root_;
  std::vector<const Node*> nodes_;
  const Clock* clock_;
  TickObserver* observer_;
  Blackboard blackboard_;
  std::uint64_t ticks_ = 0;
  TickTrace trace_;
};

}  // namespace rkg::executor::bt
