// SPDX-License-Identifier: MIT
// The tick trace: what every node did during one root tick, in the order it happened, for the
// conceptualizer to turn into events (kgs:hasStatus, kgs:nextEvent, kgs:hasConcurrentEvent).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "executor/bt/clock.h"
#include "executor/bt/status.h"

namespace rkg::executor::bt {

class Node;

/// A node's index in its tree: dense, in pre-order, the root is 0.
using NodeId = std::uint32_t;
inline constexpr NodeId kNoNode = std::numeric_limits<NodeId>::max();
/// An index into TickTrace::records().
using RecordIndex = std::uint32_t;
inline constexpr RecordIndex kNoRecord = std::numeric_limits<RecordIndex>::max();

/// One node ticked once. Records appear in the order the ticks entered the nodes (pre-order
/// of the routing), so a parent's record comes before its children's.
struct TickRecord {
  const Node* node = nullptr;  ///< type(), name() and params(); valid while the tree lives
  std::uint64_t tick = 0;      ///< the root tick this record belongs to
  NodeId nodeId = kNoNode;
  NodeId parentId = kNoNode;           ///< kNoNode for the root
  RecordIndex parent = kNoRecord;      ///< the parent's record; kNoRecord for the root
  RecordIndex firstChild = kNoRecord;  ///< the first child this node ticked, if any
  RecordIndex lastChild = kNoRecord;   ///< the last child this node ticked, if any
  /// The record of the child the parent ticked next, after this one, in this tick. Under a
  /// Sequential parent this is where the tick was routed next (kgs:nextEvent); under a
  /// Concurrent parent it is only the next concurrent sibling.
  RecordIndex nextSibling = kNoRecord;
  std::uint32_t childIndex = 0;  ///< position among the parent's children (0 for the root)
  std::uint32_t childCount = 0;  ///< how many children this node ticked in this tick
  Status status = Status::Running;
  NodeKind kind = NodeKind::Action;
  Routing routing = Routing::None;  ///< how this node routes to its children
  bool threw = false;  ///< a leaf turned an exception into Failure (see Node::lastError)
};

/// A running node halted during a tick (its parent finished, or a reactive parent re-ticked an
/// earlier child) or by a cancellation. Halts appear children first.
struct HaltRecord {
  const Node* node = nullptr;
  NodeId nodeId = kNoNode;
  /// The record of the node whose tick caused the halt; kNoRecord for a cancellation.
  RecordIndex by = kNoRecord;
};

/// Everything that happened during one root tick (or one cancellation). The buffers are reused
/// from tick to tick, so a trace is valid only during the observer call that delivers it.
class TickTrace {
 public:
  std::uint64_t tickIndex() const { return tick_; }
  /// The clock reading at the start of the tick; every node saw this time.
  Clock::TimePoint time() const { return time_; }
  /// True when this trace reports a cancellation (Tree::halt) rather than a tick.
  bool isCancellation() const { return cancellation_; }
  std::span<const TickRecord> records() const { return records_; }
  std::span<const HaltRecord> halts() const { return halts_; }
  const TickRecord& operator[](RecordIndex i) const { return records_[i]; }
  /// The record of the child the tick was routed to after `i` by a Sequential parent
  /// (sequence, fallback), or kNoRecord. This is exactly the kgs:nextEvent relation.
  RecordIndex routedNext(RecordIndex i) const;
  /// The parent's record if `i` was ticked by a Concurrent parent (parallel), else kNoRecord.
  /// This is exactly the kgs:hasConcurrentEvent relation, read from the child's side.
  RecordIndex concurrentParent(RecordIndex i) const;

  /// A compact printed form for tests and logs, e.g. `seq=R{a=S > b=R}` (sequential),
  /// `par=R{a=R | b=S}` (concurrent), `inv=F{a=S}`, then `halted[b, seq]` if any.
  std::string toString() const;

 private:
  friend class Node;
  friend class Tree;

  void begin(std::uint64_t tick, Clock::TimePoint time, bool cancellation);
  RecordIndex open(const Node& node);
  void close(RecordIndex rec, Status status, bool threw);
  void halted(const Node& node);

  std::uint64_t tick_ = 0;
  Clock::TimePoint time_{};
  bool cancellation_ = false;
  RecordIndex current_ = kNoRecord;  // the record whose node is being ticked
  std::vector<TickRecord> records_;
  std::vector<HaltRecord> halts_;
};

/// Receives each tick's trace. Called on the ticking thread right after the root returns; keep
/// it short or copy what you need (the conceptualizer copies the records into its write batch).
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void onTick(const TickTrace& trace) = 0;
  /// The tree was halted from outside a tick (the task was cancelled); `trace.halts()` lists
  /// the running nodes that were halted, `trace.records()` is empty.
  virtual void onHalt(const TickTrace& trace) { (void)trace; }
};

}  // namespace rkg::executor::bt
