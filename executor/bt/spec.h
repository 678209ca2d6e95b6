// SPDX-License-Identifier: MIT
// The description of a tree as a value: what the task-graph loader produces from RDF or JSON,
// what NodeRegistry builds from, and what Tree::spec() gives back.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "executor/bt/params.h"

namespace rkg::executor::bt {

/// A node and its subtree.
struct NodeSpec {
  std::string type;
  /// Unique within the tree; when empty the registry names the node "<type>_<id>".
  std::string name;
  NodeParams params;
  std::vector<NodeSpec> children;
  bool operator==(const NodeSpec&) const = default;
};

/// Bounds on a tree description (issue 20), checked by every reader of descriptions (JSON task
/// submissions, task graphs in RDF) while it reads and by NodeRegistry::build, so that nothing
/// recurses deeper than maxDepth: building, ticking, halting, printing, writing as RDF and
/// abstracting a tree all recurse once per level. A description past a limit is refused with
/// TreeLimitExceeded (task readers: TaskGraphError) naming the limit and its value.
struct TreeLimits {
  /// Levels, the root being level 1 (the limit's name: max-tree-depth). 64 is ten times the
  /// deepest tree in ontology/ and keeps every traversal's stack well under 1 MiB.
  std::size_t maxDepth = 64;
  /// Nodes in all (max-tree-nodes). A tick can touch every node: 10,000 keeps a tick's events
  /// and a task graph (about ten triples a node) bounded.
  std::size_t maxNodes = 10000;
  bool operator==(const TreeLimits&) const = default;
};

/// Throws TreeLimitExceeded when `spec` is deeper or larger than `limits`. Iterative, so it is
/// safe on a description of any depth.
void checkLimits(const NodeSpec& spec, const TreeLimits& limits);

/// The message of a limit that was passed, e.g. "the tree is deeper than max-tree-depth 64".
std::string depthLimitMessage(const TreeLimits& limits);
std::string nodeLimitMessage(const TreeLimits& limits);

/// The canonical printed form, e.g. `(Sequence seq (Retry r numAttempts=3 (Grip g)))`; names
/// and values with spaces, parentheses, quotes or '=' are double-quoted.
std::string toString(const NodeSpec& spec);

}  // namespace rkg::executor::bt
