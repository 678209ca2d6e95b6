// SPDX-License-Identifier: MIT
// The description of a tree as a value: what the task-graph loader produces from RDF or JSON,
// what NodeRegistry builds from, and what Tree::spec() gives back.
#pragma once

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

/// The canonical printed form, e.g. `(Sequence seq (Retry r numAttempts=3 (Grip g)))`; names
/// and values with spaces, parentheses, quotes or '=' are double-quoted.
std::string toString(const NodeSpec& spec);

}  // namespace rkg::executor::bt
