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

/// How a declared parameter's value is read. The registry checks every given value against
/// its declaration before the builder runs; readers of JSON also check the JSON type.
enum class ParamType {
  String,   ///< any text (JSON: a string, number or boolean, kept as its text)
  Integer,  ///< a base-10 integer (JSON: an integer)
  Number,   ///< a finite decimal or scientific number (JSON: a number)
  Boolean   ///< true/false (JSON: a boolean)
};
std::string_view toString(ParamType type);

/// A parameter a node type declares (a port of BehaviorTree.CPP's manifest).
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::String;
  bool required = false;
  /// Bounds of an Integer or Number value (inclusive unless minExclusive).
  std::optional<double> min, max;
  bool minExclusive = false;
  std::string summary;
  bool operator==(const ParamSpec&) const = default;
};

/// Declared parameters of type String and no bounds, for each name.
std::vector<ParamSpec> stringParams(const std::vector<std::string>& names);

/// A registered node type: its manifest (name, kind, RDF class, parameters) and its builder.
struct NodeType {
  std::string name;
  NodeKind kind = NodeKind::Action;
  /// The local name in the kgs: namespace of the class of this type's node events
  /// (`SequenceNodeEvent`). Empty when registered: the generic class of the kind
  /// (genericClass), which add() fills in, so every registered type has one.
  std::string rdfClass;
  /// The parameters the type accepts (others are rejected); nullopt accepts any.
  std::optional<std::vector<ParamSpec>> parameters;
  NodeBuilder build;
  /// One line for listings and error messages.
  std::string summary;

  /// The declared parameter `name`, or nullptr.
  const ParamSpec* parameter(std::string_view name) const;
};

/// kgs:ActionNodeEvent, ConditionNodeEvent, DecoratorNodeEvent, ControlNodeEvent (local names).
std::string_view genericClass(NodeKind kind);

/// What a registration says besides the name and the builder.
struct NodeManifest {
  std::string rdfClass;  ///< empty: the kind's generic class
  std::optional<std::vector<ParamSpec>> parameters;
  std::string summary;
};

/// The node types a tree may use. Built-ins (withBuiltins):
///   control:    Sequence, ReactiveSequence, Fallback, ReactiveFallback,
///               Parallel (successThreshold = -1, i.e. all; failureThreshold = 1; a negative
///               threshold t means childCount + 1 + t)
///   decorators: Inverter, ForceSuccess, ForceFailure, Retry (numAttempts, -1 = unlimited),
///               Repeat (numCycles, -1 = forever), Timeout (timeoutMs)
///   actions:    AlwaysSuccess, AlwaysFailure, Sleep (sleepMs)
/// Robot actions and conditions are added by whoever owns them (the executor, tests). Each
/// type's manifest (NodeType) is the one place its RDF class and parameters are stated: the
/// task-graph codec derives node classes from it.
class NodeRegistry {
 public:
  NodeRegistry() = default;
  static NodeRegistry withBuiltins();

  /// Adds a type; throws BtError if the name is taken, the type has no builder, or a declared
  /// parameter is named twice. An empty rdfClass becomes the kind's generic class.
  void add(NodeType type);
  void addCondition(std::string name, ConditionNode::Predicate predicate,
                    std::optional<std::vector<std::string>> parameters = std::nullopt);
  void addAction(std::string name, ActionNode::TickFn tick, ActionNode::HaltFn halt = {},
                 std::optional<std::vector<std::string>> parameters = std::nullopt);
  void addStatefulAction(std::string name,
                         std::function<std::unique_ptr<StatefulAction>(const NodeSpec&)> make,
                         std::optional<std::vector<std::string>> parameters = std::nullopt);
  void addStatefulAction(std::string name,
                         std::function<std::unique_ptr<StatefulAction>(const NodeSpec&)> make,
                         NodeManifest manifest);

  const NodeType* find(std::string_view name) const;
  bool contains(std::string_view name) const { return find(name) != nullptr; }
  std::vector<std::string> typeNames() const;
  /// The type a node of class `rdfClass` (a kgs: local name) is when its description names no
  /// type: the first registered type of that class. Generic classes imply no type (nullptr).
  const NodeType* typeOfClass(std::string_view rdfClass) const;

  /// The bounds every tree built here, and every task description read for this registry,
  /// must keep (spec.h).
  const TreeLimits& limits() const { return limits_; }
  void setLimits(TreeLimits limits) { limits_ = limits; }

  /// Checks `value` against `param` (type and bounds); throws BuildError naming the parameter.
  static void checkValue(const ParamSpec& param, const std::string& value);

  /// Builds a tree; throws BuildError naming the first invalid node (unknown type, wrong
  /// number of children, unknown, missing or malformed parameter, a value out of its declared
  /// range, duplicate name), TreeLimitExceeded past limits().
  Tree build(const NodeSpec& root, TreeOptions options = {}) const;

 private:
  std::unique_ptr<Node> buildNode(const NodeSpec& spec, const std::string& path, Node* parent,
                                  std::uint32_t childIndex, std::size_t depth,
                                  std::vector<const Node*>& nodes) const;

  std::map<std::string, NodeType, std::less<>> types_;
  std::vector<std::string> order_;  ///< type names in registration order
  TreeLimits limits_;
};

}  // namespace rkg::executor::bt
