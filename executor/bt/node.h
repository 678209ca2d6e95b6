// SPDX-License-Identifier: MIT
// The one node interface of the engine, and the context a tick carries down the tree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "executor/bt/blackboard.h"
#include "executor/bt/clock.h"
#include "executor/bt/params.h"
#include "executor/bt/status.h"
#include "executor/bt/trace.h"

namespace rkg::executor::bt {

/// What a node sees during a tick: the tree's blackboard, the clock, and the time and index of
/// the current root tick (the same for every node of that tick).
class TickContext {
 public:
  TickContext(Blackboard& blackboard, const Clock& clock, Clock::TimePoint now,
              std::uint64_t tickIndex)
      : blackboard_(&blackboard), clock_(&clock), now_(now), tickIndex_(tickIndex) {}

  Blackboard& blackboard() const { return *blackboard_; }
  const Clock& clock() const { return *clock_; }
  /// The clock reading taken when the root tick began.
  Clock::TimePoint now() const { return now_; }
  std::uint64_t tickIndex() const { return tickIndex_; }

 private:
  friend class Node;
  friend class Tree;

  Blackboard* blackboard_;
  const Clock* clock_;
  Clock::TimePoint now_;
  std::uint64_t tickIndex_;
  TickTrace* trace_ = nullptr;  // set by Tree when an observer listens
};

/// A behaviour-tree node. Concrete nodes implement onTick (and onHalt if they hold state);
/// tick() and halt() wrap them with the bookkeeping every node shares: the stored status, the
/// tick trace, and the guarantee that onHalt runs exactly once per halt of a Running node.
/// Nodes are built by NodeRegistry, which also sets their type, name, parameters and children.
class Node {
 public:
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;
  virtual ~Node();

  NodeId id() const { return id_; }
  /// The instance name, unique within its tree (the conceptualizer derives event IRIs from it).
  const std::string& name() const { return name_; }
  /// The registered type name, e.g. "Sequence", "Retry", "ServoConstraint".
  const std::string& type() const { return type_; }
  NodeKind kind() const { return kind_; }
  Routing routing() const { return routing_; }
  const NodeParams& params() const { return params_; }
  /// What the last tick returned; Idle before the first tick and after a halt or reset.
  Status status() const { return status_; }
  const Node* parent() const { return parent_; }
  std::uint32_t childIndex() const { return childIndex_; }
  std::size_t childCount() const { return children_.size(); }
  const Node& child(std::size_t i) const { return *children_[i]; }
  /// The message of the last exception a leaf turned into Failure (empty if none).
  const std::string& lastError() const { return lastError_; }

  /// Ticks the node once and returns (and stores) its status: Running, Success or Failure.
  Status tick(TickContext& ctx);
  /// If the node is Running, calls onHalt (once) and records the halt; in every case the
  /// node is Idle afterwards. Parents call this to reset finished children as well.
  void halt(TickContext& ctx);

 protected:
  Node(NodeKind kind, Routing routing);

  virtual Status onTick(TickContext& ctx) = 0;
  /// Called by halt() only while the node is Running: stop, release, halt running children.
  virtual void onHalt(TickContext& ctx) { (void)ctx; }

  Node& child(std::size_t i) { return *children_[i]; }
  Status tickChild(TickContext& ctx, std::size_t i) { return children_[i]->tick(ctx); }
  void haltChild(TickContext& ctx, std::size_t i) { children_[i]->halt(ctx); }
  /// Halts (or resets) children `from`, `from + 1`, ... in order.
  void haltChildren(TickContext& ctx, std::size_t from = 0);
  /// For leaves: records `message` as lastError() and marks the trace record; returns Failure.
  Status failWith(std::string message);

 private:
  friend class NodeRegistry;
  friend class Tree;

  NodeId id_ = kNoNode;
  std::uint32_t childIndex_ = 0;
  NodeKind kind_;
  Routing routing_;
  Status status_ = Status::Idle;
  bool threw_ = false;
  bool inTick_ = false;
  Node* parent_ = nullptr;
  std::string type_;
  std::string name_;
  NodeParams params_;
  std::string lastError_;
  std::vector<std::unique_ptr<Node>> children_;
};

}  // namespace rkg::executor::bt
