// SPDX-License-Identifier: MIT
// Building trees from descriptions: a tree is described by NodeSpec values (from RDF, JSON or
// code) and built by a NodeRegistry that maps each node type name to a constructor.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "executor/bt/leaves.h"
#include "executor/bt/node.h"
#include "executor/bt/params.h"
#include "executor/bt/spec.h"
#include "executor/bt/tree.h"

namespace rkg::executor::bt {

/// Builds one node (without its children, which the registry adds) from its description.
/// Throw BuildError for bad parameters; the registry prefixes the node's name.
using NodeBuilder = std::function<std::unique_ptr<Node>(const NodeSpec& spec)>;

struct NodeType {
  std::string name;
  NodeKind kind = NodeKind::Action;
  /// The parameters the type accepts (others are rejected); nullopt accepts any.
  std::optional<std::vector<std::string>> parameters;
  NodeBuilder build;
  /// One line for listings and error messages.
  std::string summary;
};

/// The node types a tree may use. Built-ins (withBuiltins):
///   control:    Sequence, ReactiveSequence, Fallback, ReactiveFallback,
///               Parallel (successThreshold = -1, i.e. all; failureThreshold = 1; a negative
///               threshold t means childCount + 1 + t)
///   decorators: Inverter, ForceSuccess, ForceFailure, Retry (numAttempts, -1 = unlimited),
///               Repeat (numCycles, -1 = forever), Timeout (timeoutMs)
///   actions:    AlwaysSuccess, AlwaysFailure
/// Robot actions and conditions are added by whoever owns them (the executor, tests).
class NodeRegistry {
 public:
  NodeRegistry() = default;
  static NodeRegistry withBuiltins();

  /// Adds a type; throws BtError if the name is taken or the type has no builder.
  void add(NodeType type);
  void addCondition(std::string name, ConditionNode::Predicate predicate,
                    std::optional<std::vector<std::string>> parameters = std::nullopt);
  void addAction(std::string name, ActionNode::TickFn tick, ActionNode::HaltFn halt = {},
                 std::optional<std::vector<std::string>> parameters = std::nullopt);
  void addStatefulAction(std::string name,
                         std::function<std::unique_ptr<StatefulAction>(const NodeSpec&)> make,
                         std::optional<std::vector<std::string>> parameters = std::nullopt);

  const NodeType* find(std::string_view name) const;
  bool contains(std::string_view name) const { return find(name) != nullptr; }
  std::vector<std::string> typeNames() const;

  /// Builds a tree; throws BuildError naming the first invalid node (unknown type, wrong
  /// number of children, unknown or malformed parameter, duplicate name).
  Tree build(const NodeSpec& root, TreeOptions options = {}) const;

 private:
  std::unique_ptr<Node> buildNode(const NodeSpec& spec, const std::string& path, Node* parent,
                                  std::uint32_t childIndex, std::vector<const Node*>& nodes) const;

  std::map<std::string, NodeType, std::less<>> types_;
};

}  // namespace rkg::executor::bt
