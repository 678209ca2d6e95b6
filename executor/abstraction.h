// SPDX-License-Identifier: MIT
// Abstraction and union (paper §III-D, Algorithm 1): a successful task's tick instances are
// collapsed into the abstract view, which is added to the knowledge base as its own graph.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "executor/bt/trace.h"
#include "executor/task/task_graph.h"
#include "storage/quad_store.h"

namespace rkg::executor {

/// The routing pattern of each tick, with runs of identical consecutive ticks collapsed: a tick
/// is identical to the previous one when every node ticked, its status and its links
/// (kgs:nextEvent, kgs:hasConcurrentEvent) and every halt are the same. Memory grows with
/// status changes, not with ticks. Cancellations are not recorded (a cancelled task never
/// enters the knowledge base).
class TickLog {
 public:
  struct NodeTick {
    bt::NodeId node = bt::kNoNode;
    bt::Status status = bt::Status::Running;
    bt::NodeId next = bt::kNoNode;              ///< kgs:nextEvent target node
    bt::NodeId concurrentParent = bt::kNoNode;  ///< kgs:hasConcurrentEvent source node
    /// A halt event (revt:Halted) rather than a tick; `haltedBy` is the node whose tick
    /// halted it.
    bool halted = false;
    bt::NodeId haltedBy = bt::kNoNode;
    bool operator==(const NodeTick&) const = default;
  };
  /// One run of identical ticks, named by its first tick.
  struct Run {
    std::uint64_t firstTick = 0, lastTick = 0;
    std::int64_t firstMillis = 0, lastMillis = 0;
    std::uint64_t ticks = 0;
    std::vector<NodeTick> nodes;
  };

  void record(const bt::TickTrace& trace, std::int64_t epochMillis);
  const std::vector<Run>& runs() const { return runs_; }
  std::uint64_t ticks() const { return ticks_; }

 private:
  std::vector<Run> runs_;
  std::vector<NodeTick> scratch_;
  std::uint64_t ticks_ = 0;
};

/// What the abstraction needs about the tree, indexed by bt::NodeId.
struct TreeNodes {
  std::vector<std::string> iris;     ///< abstract node events
  std::vector<std::string> classes;  ///< node-event classes
};

/// The abstracted experience of a successful task: the task graph (state kgs:Succeeded), and
/// per run of identical ticks, for each node ticked, the run's first tick instance I with
///   <node> sem:hasSubEvent I . I a <class> ; kgs:hasStatus s ; kgs:tickIndex first ;
///   sem:hasTimeStamp t_first ; kgs:repeatCount n ; [sem:hasEndTimeStamp t_last if n > 1] ;
///   sem:hasActor a ; sem:hasPlace p .
/// and the run's kgs:nextEvent / kgs:hasConcurrentEvent links between those instances; a halt
/// in the run's ticks is the halt event <node>_h<first> (revt:Halted, kgs:haltedBy the
/// halting node's instance). Status changes are therefore all kept; a node Running for 500
/// identical ticks is one instance.
task::TripleSet abstractExperience(const task::TaskDescription& task, const TreeNodes& nodes,
                                   const TickLog& log, const task::TaskGraphCodec& codec);

/// Union into the knowledge base: writes `experience` into `graph` in one transaction.
/// Returns the quads added.
std::uint64_t unionIntoKnowledgeBase(storage::WriteTxn& txn, const task::TripleSet& experience,
                                     const std::string& graph);

}  // namespace rkg::executor
